# The teaching plan, read by scripts/rodrigues_site/hooks/teaching.py (which writes it into
# docs/teaching.md) and by tests/build/test_teaching.py.
#
# objectives: for each chapter, one entry per bullet of its "Gives: after this chapter you can"
#   list. The text stays on the chapter page; `match` is a phrase found in exactly one bullet
#   (white space does not matter), `exercises` the labels of the exercises that practise it,
#   at least one of them in the chapter's own section of exercises.md.
# plans: the two-week module first, then the shorter paths. A lecture is 90 minutes of parts,
#   each a section of a page (its heading, as written) or an activity; `recap: true` marks a
#   section that is revised rather than taught, whose chapter's objectives the lecture does not
#   claim. `in_class` and `assign` are exercise labels; the page shows their numbers.

objectives:
  rotations-as-exponentials.md:
    - match: as a linear differential equation
      exercises: [ex-ode-coordinates, ex-euler-steps]
    - match: prove that the solution is the only one
      exercises: [ex-ode-uniqueness, ex-group-law]
    - match: is a rotation for every skew-symmetric
      exercises: [ex-axis-height]
    - match: rests on
      exercises: [ex-angle-rate]
  cross-product-matrix.md:
    - match: prove that it computes the cross product
      exercises: [ex-hat-vee, ex-hat-commutator]
    - match: go back with vee
      exercises: [ex-hat-vee, ex-conjugate-axis]
    - match: with the convention at
      exercises: [ex-axis-angle-zero]
    - match: the kernel and the rank
      exercises: [ex-hat-kernel-rank]
  exponential-series.md:
    - match: define $e^A$ for a square matrix
      exercises: [ex-series-tail, ex-exp-is-rotation]
    - match: converges absolutely for every matrix
      exercises: [ex-series-tail]
    - match: bound what a partial sum leaves out
      exercises: [ex-series-tail]
    - match: even and odd powers
      exercises: [ex-series-even-odd]
  euler-formula.md:
    - match: sort the powers of $i$ by parity
      exercises: [ex-euler-parity-split]
    - match: into partial sums of $\cos$ and $\sin$
      exercises: [ex-euler-parity-split]
    - match: prove Euler's formula by taking limits
      exercises: [ex-euler-parity-split]
    - match: a path of quarter turns
      exercises: [ex-euler-quarter-turns]
  powers.md:
    - match: expand a double cross product
      exercises: [ex-cube-cayley-hamilton, ex-hat-commutator]
    - match: the pattern of all powers
      exercises: [ex-every-power]
    - match: find the eigenvalues
      exercises: [ex-cube-cayley-hamilton]
  rodrigues-formula.md:
    - match: regroup every partial sum
      exercises: [ex-regrouped-seven]
    - match: derive Rodrigues' formula as the limit
      exercises: [ex-vector-form, ex-regrouped-seven]
    - match: read the angle off the trace
      exercises: [ex-trace, ex-half-turn]
  geometry.md:
    - match: split a vector into its parts
      exercises: [ex-geometry-split]
    - match: identify the plane across the axis
      exercises: [ex-geometry-complex-plane]
    - match: turns that plane by exactly
      exercises: [ex-geometry-complex-plane]
    - match: read each term of the vector form
      exercises: [ex-geometry-split]
  convergence.md:
    - match: compute the exact truncation error
      exercises: [ex-first-two-errors, ex-partial-sums-orthogonality]
    - match: and say how sharp that bound is
      exercises: [ex-terms-from-bound]
    - match: why that number grows like
      exercises: [ex-linear-growth, ex-euler-half-turn]
    - match: reduce the angle
      exercises: [ex-euler-half-turn, ex-first-two-errors]
  floating-point.md:
    - match: fails at large angles
      exercises: [ex-naive-series-limit]
    - match: "compare the three remedies"
      exercises: [ex-scaling-squaring]
    - match: explain the cancellation
      exercises: [ex-coefficient-no-cancellation]
    - match: what a small-angle threshold costs
      exercises: [ex-threshold-cost]
  inverse.md:
    - match: read the angle and the axis off a rotation matrix
      exercises: [ex-principal-log, ex-varying-axis]
    - match: loses digits at both ends
      exercises: [ex-angle-atan2]
    - match: near a half turn from the symmetric part
      exercises: [ex-axis-symmetric-part]
    - match: the rotation nearest to a matrix
      exercises: [ex-nearest-rotation]
  original-derivation.md:
    - match: read a short derivation of Rodrigues' formula critically
      exercises: [ex-original-referee]
    - match: three kinds of fault
      exercises: [ex-original-referee]
    - match: correct each of the post's twenty
      exercises: [ex-original-referee]

plans:
  - id: module
    title: The two-week module
    summary: >-
      Six lectures of 90 minutes, three a week: the derivation in four, the numerics in two
      (the last also reads the original derivation).
      Every exercise of the site is assigned once.
    lectures:
      - title: A rotation is an exponential
        parts:
          - {page: rotations-as-exponentials.md, section: A body spinning at a constant rate, minutes: 15}
          - {page: rotations-as-exponentials.md, section: The same equation with a matrix, minutes: 10}
          - {page: rotations-as-exponentials.md, section: Solving the equation, minutes: 25}
          - {page: rotations-as-exponentials.md, section: Why the solution is a rotation, minutes: 20}
          - {page: rotations-as-exponentials.md, section: A numerical check, minutes: 5}
          - {activity: "the in-class exercise, in pairs", minutes: 15}
        in_class: [ex-ode-coordinates]
        assign: [ex-ode-uniqueness, ex-axis-height, ex-angle-rate, ex-group-law, ex-euler-steps]
      - title: The cross-product matrix and the exponential series
        parts:
          - {page: cross-product-matrix.md, section: The cross product in coordinates, minutes: 5}
          - {page: cross-product-matrix.md, section: The matrix, minutes: 5}
          - {page: cross-product-matrix.md, section: Skew-symmetry and the space so(3), minutes: 10}
          - {page: cross-product-matrix.md, section: The inverse map, minutes: 5}
          - {page: cross-product-matrix.md, section: Axis and angle, minutes: 10}
          - {page: cross-product-matrix.md, section: The axis is the kernel, minutes: 10}
          - {page: exponential-series.md, section: The exponential of a matrix, minutes: 5}
          - {page: exponential-series.md, section: "Partial sums and the meaning of `terms`", minutes: 5}
          - {page: exponential-series.md, section: Why the series converges for every matrix, minutes: 15}
          - {page: exponential-series.md, section: Absolute convergence lets us regroup, minutes: 10}
          - {page: exponential-series.md, section: The series of a rotation, minutes: 5}
          - {activity: the in-class exercise, minutes: 5}
        in_class: [ex-hat-vee]
        assign: [ex-hat-commutator, ex-conjugate-axis, ex-axis-angle-zero, ex-hat-kernel-rank,
                 ex-exp-is-rotation, ex-series-tail, ex-series-even-odd]
      - title: Euler's formula and the powers of the matrix
        parts:
          - {page: euler-formula.md, section: The powers of i, minutes: 5}
          - {page: euler-formula.md, section: "The series, sorted by parity", minutes: 5}
          - {page: euler-formula.md, section: Partial sums, minutes: 10}
          - {page: euler-formula.md, section: Euler's formula, minutes: 10}
          - {page: euler-formula.md, section: "The picture: a path of quarter turns", minutes: 10}
          - {page: euler-formula.md, section: What the matrix will have to imitate, minutes: 5}
          - {page: powers.md, section: A vector identity, minutes: 5}
          - {page: powers.md, section: The square, minutes: 10}
          - {page: powers.md, section: The cube, minutes: 5}
          - {page: powers.md, section: The pattern for every power, minutes: 10}
          - {page: powers.md, section: "A second proof: Cayley-Hamilton", minutes: 5}
          - {activity: the in-class exercise, minutes: 10}
        in_class: [ex-euler-parity-split]
        assign: [ex-euler-quarter-turns, ex-cube-cayley-hamilton, ex-every-power]
      - title: Rodrigues' formula and its geometry
        parts:
          - {page: rodrigues-formula.md, section: The two coefficient series, minutes: 10}
          - {page: rodrigues-formula.md, section: Regrouping the partial sums, minutes: 10}
          - {page: rodrigues-formula.md, section: "The limit: Rodrigues' formula", minutes: 10}
          - {page: rodrigues-formula.md, section: Equivalent forms, minutes: 10}
          - {page: rodrigues-formula.md, section: Checks from the formula alone, minutes: 10}
          - {page: geometry.md, section: Along the axis and across it, minutes: 5}
          - {page: geometry.md, section: What the cross-product matrix does, minutes: 5}
          - {page: geometry.md, section: The plane across the axis is a complex plane, minutes: 10}
          - {page: geometry.md, section: Which way is counter-clockwise, minutes: 5}
          - {page: geometry.md, section: "The three terms, one at a time", minutes: 5}
          - {activity: the in-class exercise, minutes: 10}
        in_class: [ex-trace]
        assign: [ex-vector-form, ex-half-turn, ex-regrouped-seven, ex-chordal-distance,
                 ex-geometry-split, ex-geometry-complex-plane]
      - title: How many terms, and what floating point does to them
        parts:
          - {page: convergence.md, section: The remainder, minutes: 5}
          - {page: convergence.md, section: The eigenvalues of the cross-product matrix, minutes: 5}
          - {page: convergence.md, section: The exact error, minutes: 10}
          - {page: convergence.md, section: "A bound, and why it is sharp", minutes: 10}
          - {page: convergence.md, section: How many terms an angle needs, minutes: 10}
          - {page: convergence.md, section: "The easy remedy: reduce the angle", minutes: 5}
          - {page: floating-point.md, section: "The hump: the series at large angles", minutes: 10}
          - {page: floating-point.md, section: Three remedies, minutes: 10}
          - {page: floating-point.md, section: "Cancellation: the coefficients at small angles", minutes: 10}
          - {page: floating-point.md, section: How the library evaluates the coefficients, minutes: 5}
          - {page: floating-point.md, section: Thresholds in other libraries, minutes: 5}
          - {activity: the in-class exercise, minutes: 5}
        in_class: [ex-terms-from-bound]
        assign: [ex-first-two-errors, ex-linear-growth, ex-partial-sums-orthogonality,
                 ex-euler-half-turn, ex-naive-series-limit, ex-coefficient-no-cancellation,
                 ex-scaling-squaring, ex-threshold-cost]
      - title: The way back, and reading a derivation critically
        parts:
          - {page: inverse.md, section: What is to be found, minutes: 5}
          - {page: inverse.md, section: "The angle: arccos loses digits, atan2 does not", minutes: 10}
          - {page: inverse.md, section: The axis from the skew part, minutes: 5}
          - {page: inverse.md, section: "Near a half turn: the axis from the symmetric part", minutes: 10}
          - {page: inverse.md, section: Exactly a half turn, minutes: 5}
          - {page: inverse.md, section: What the library does, minutes: 5}
          - {page: inverse.md, section: Matrices that are not quite rotations, minutes: 10}
          - {page: original-derivation.md, section: Summary, minutes: 10}
          - {page: original-derivation.md, section: The corrections in detail, minutes: 15}
          - {activity: "the in-class exercise, in pairs", minutes: 15}
        in_class: [ex-angle-atan2]
        assign: [ex-principal-log, ex-axis-symmetric-part, ex-varying-axis,
                 ex-nearest-rotation, ex-original-referee]
  - id: derivation
    title: The derivation alone
    summary: >-
      Three lectures of 90 minutes from the equation of motion to Rodrigues' formula and its
      geometry, for a course that has no time for the numerics.
    lectures:
      - title: A rotation is the exponential of a cross-product matrix
        parts:
          - {page: rotations-as-exponentials.md, section: A body spinning at a constant rate, minutes: 10}
          - {page: rotations-as-exponentials.md, section: Solving the equation, minutes: 20}
          - {page: rotations-as-exponentials.md, section: Why the solution is a rotation, minutes: 15}
          - {page: cross-product-matrix.md, section: The matrix, minutes: 10}
          - {page: cross-product-matrix.md, section: Skew-symmetry and the space so(3), minutes: 10}
          - {page: cross-product-matrix.md, section: Axis and angle, minutes: 10}
          - {page: cross-product-matrix.md, section: The axis is the kernel, minutes: 10}
          - {activity: the in-class exercise, minutes: 5}
        in_class: [ex-hat-vee]
        assign: [ex-ode-coordinates, ex-axis-height, ex-angle-rate, ex-group-law,
                 ex-axis-angle-zero, ex-hat-kernel-rank]
      - title: The series, Euler's formula and the powers
        parts:
          - {page: exponential-series.md, section: "Partial sums and the meaning of `terms`", minutes: 5}
          - {page: exponential-series.md, section: Why the series converges for every matrix, minutes: 15}
          - {page: exponential-series.md, section: Absolute convergence lets us regroup, minutes: 10}
          - {page: euler-formula.md, section: "The series, sorted by parity", minutes: 10}
          - {page: euler-formula.md, section: Euler's formula, minutes: 10}
          - {page: euler-formula.md, section: "The picture: a path of quarter turns", minutes: 5}
          - {page: powers.md, section: The square, minutes: 10}
          - {page: powers.md, section: The cube, minutes: 5}
          - {page: powers.md, section: The pattern for every power, minutes: 10}
          - {activity: the in-class exercise, minutes: 10}
        in_class: [ex-euler-parity-split]
        assign: [ex-series-tail, ex-series-even-odd, ex-euler-quarter-turns,
                 ex-cube-cayley-hamilton, ex-every-power]
      - title: Rodrigues' formula, and what it does to a vector
        parts:
          - {page: rodrigues-formula.md, section: Regrouping the partial sums, minutes: 15}
          - {page: rodrigues-formula.md, section: "The limit: Rodrigues' formula", minutes: 15}
          - {page: rodrigues-formula.md, section: Equivalent forms, minutes: 10}
          - {page: rodrigues-formula.md, section: Checks from the formula alone, minutes: 15}
          - {page: geometry.md, section: The plane across the axis is a complex plane, minutes: 15}
          - {page: geometry.md, section: "The three terms, one at a time", minutes: 10}
          - {activity: the in-class exercise, minutes: 10}
        in_class: [ex-trace]
        assign: [ex-regrouped-seven, ex-vector-form, ex-half-turn, ex-geometry-split,
                 ex-geometry-complex-plane]
  - id: numerics
    title: The numerics
    summary: >-
      Three lectures of 90 minutes for students who know Rodrigues' formula: how many terms the
      series needs, what floating point does to it and to the formula, and the inverse.
    lectures:
      - title: The exact truncation error
        parts:
          - {page: rodrigues-formula.md, section: "The limit: Rodrigues' formula", minutes: 10, recap: true}
          - {page: convergence.md, section: The remainder, minutes: 10}
          - {page: convergence.md, section: The eigenvalues of the cross-product matrix, minutes: 10}
          - {page: convergence.md, section: The exact error, minutes: 15}
          - {page: convergence.md, section: "A bound, and why it is sharp", minutes: 15}
          - {page: convergence.md, section: How many terms an angle needs, minutes: 15}
          - {page: convergence.md, section: "The easy remedy: reduce the angle", minutes: 5}
          - {activity: the in-class exercise, minutes: 10}
        in_class: [ex-terms-from-bound]
        assign: [ex-first-two-errors, ex-linear-growth, ex-euler-half-turn]
      - title: Floating point
        parts:
          - {page: floating-point.md, section: "The hump: the series at large angles", minutes: 20}
          - {page: floating-point.md, section: Three remedies, minutes: 15}
          - {page: floating-point.md, section: "Cancellation: the coefficients at small angles", minutes: 15}
          - {page: floating-point.md, section: How the library evaluates the coefficients, minutes: 15}
          - {page: floating-point.md, section: Thresholds in other libraries, minutes: 10}
          - {activity: the in-class exercise, minutes: 15}
        in_class: [ex-threshold-cost]
        assign: [ex-naive-series-limit, ex-coefficient-no-cancellation, ex-scaling-squaring]
      - title: The inverse, and what the library guarantees
        parts:
          - {page: inverse.md, section: What is to be found, minutes: 5}
          - {page: inverse.md, section: "The angle: arccos loses digits, atan2 does not", minutes: 15}
          - {page: inverse.md, section: The axis from the skew part, minutes: 5}
          - {page: inverse.md, section: "Near a half turn: the axis from the symmetric part", minutes: 10}
          - {page: inverse.md, section: Exactly a half turn, minutes: 5}
          - {page: inverse.md, section: What the library does, minutes: 10}
          - {page: inverse.md, section: Matrices that are not quite rotations, minutes: 15}
          - {page: performance.md, section: What is guaranteed, minutes: 15}
          - {activity: the in-class exercise, minutes: 10}
        in_class: [ex-angle-atan2]
        assign: [ex-principal-log, ex-axis-symmetric-part, ex-nearest-rotation]
