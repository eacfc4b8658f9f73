# The published labels of the site: the one list of them, read by the figure hook
# (scripts/rodrigues_site/hooks/figures.py), the tests (tests/build/test_labels.py, tests/build/test_figures.py) and
# described in CONTRIBUTING.md.
#
# Each label is a citation anchor (page.html#eq-NAME, #fig-NAME, #ex-NAME) that someone may
# have linked to: once published it is never renamed, removed or moved to another page. A new
# equation, figure or exercise adds its label here, under its page; tests/build/test_labels.py
# fails when this file and the pages disagree.

# The built figures, sorted: figure NAME is drawn by scripts/rodrigues_site/figures/NAME_WITH_UNDERSCORES.py
# (registered there as @register("NAME")), published as figures/NAME.svg, NAME-dark.svg and
# NAME.csv, and shown on a page as <figure id="fig-NAME">.
figures:
  - angle-recovery
  - bench-cost
  - cancellation
  - coefficient-partial-sums
  - error-vs-angle
  - euler-partial-sums
  - float64-hump
  - geometry-3d
  - power-cycle
  - terms-heatmap
  - truncation-vs-terms

# The labels of each page, in nav order: display equations (\label{eq:NAME}), figures
# (id="fig-NAME", built or interactive) and exercises ({#ex-NAME}).
pages:
  index.md:
    figures:
      - fig-geometry-3d
  rotations-as-exponentials.md:
    equations:
      - eq:rotation-claim
      - eq:ode
      - eq:rotation-length
      - eq:ode-matrix
      - eq:rotation-series
      - eq:rotation-derivative
      - eq:rotation-solution
      - eq:rotation-inverse
      - eq:rotation-unique
      - eq:rotation-exp
      - eq:rotation-orthogonal
      - eq:rotation-det
      - eq:rotation-axis
  cross-product-matrix.md:
    equations:
      - eq:hat-cross-components
      - eq:hat-def
      - eq:hat-cross
      - eq:hat-cross-proof
      - eq:hat-linear
      - eq:skew
      - eq:hat-so3
      - eq:vee
      - eq:axis-angle
      - eq:hat-scale
      - eq:hat-kernel
      - eq:hat-perpendicular
  exponential-series.md:
    equations:
      - eq:exp-scalar
      - eq:expm-series
      - eq:expm-partial
      - eq:expm-frobenius
      - eq:expm-submult
      - eq:expm-cauchy-schwarz
      - eq:expm-power-bound
      - eq:expm-comparison
      - eq:expm-tail
      - eq:expm-regroup
      - eq:exp-axis-angle
  euler-formula.md:
    equations:
      - eq:euler-cycle
      - eq:euler-parity
      - eq:euler-series
      - eq:euler-partial
      - eq:euler-partial-parts
      - eq:euler-cos-sin
      - eq:euler
      - eq:euler-term-ratio
    figures:
      - fig-euler-partial-sums
  powers.md:
    equations:
      - eq:n-bac-cab
      - eq:n-bac-cab-proof
      - eq:n-squared
      - eq:n-squared-general
      - eq:n-squared-entries
      - eq:n-cubed
      - eq:power-step
      - eq:power-pattern
      - eq:power-induction
      - eq:power-period
      - eq:n-charpoly
      - eq:cayley-hamilton
    figures:
      - fig-power-cycle
  rodrigues-formula.md:
    equations:
      - eq:sin-partial
      - eq:cos-partial
      - eq:rodrigues-one-minus-cos
      - eq:rodrigues-limits
      - eq:regrouped
      - eq:rodrigues-split
      - eq:rodrigues-example
      - eq:rodrigues
      - eq:rodrigues-omega
      - eq:rodrigues-coefficients
      - eq:rodrigues-half-angle
      - eq:rodrigues-outer
      - eq:rodrigues-entries
      - eq:rodrigues-vector
      - eq:rodrigues-orthogonal
      - eq:rodrigues-det
      - eq:rodrigues-axis
      - eq:trace
      - eq:rodrigues-reverse
      - eq:rodrigues-period
    figures:
      - fig-coefficient-partial-sums
  geometry.md:
    equations:
      - eq:decompose
      - eq:geometry-quarter-turn
      - eq:geometry-minus-perp
      - eq:geometry-as-i
      - eq:rotate-plane
      - eq:geometry-rotation
      - eq:geometry-length
    figures:
      - fig-geometry-3d
      - fig-geometry-explorer
  convergence.md:
    equations:
      - eq:convergence-remainder
      - eq:convergence-scalar-remainder
      - eq:convergence-eigenvectors
      - eq:convergence-diagonal
      - eq:truncation-error
      - eq:frobenius-error
      - eq:convergence-error-diagonal
      - eq:convergence-naive-bound
      - eq:lagrange-bound
      - eq:convergence-integral
      - eq:convergence-integral-bound
      - eq:convergence-tightness
      - eq:convergence-tail-factor
      - eq:terms-needed
      - eq:convergence-stirling
      - eq:convergence-excess
    figures:
      - fig-truncation-vs-terms
      - fig-partial-sum-explorer
      - fig-error-vs-angle
      - fig-terms-heatmap
  floating-point.md:
    equations:
      - eq:largest-term
      - eq:rounding-model
      - eq:half-angle
      - eq:stable-coefficients
    figures:
      - fig-float64-hump
      - fig-cancellation
  inverse.md:
    equations:
      - eq:log-parts
      - eq:log-arccos-slope
      - eq:log-angle
      - eq:log-atan2-error
      - eq:log-axis
      - eq:log-near-pi
      - eq:log-projection
      - eq:log-projection-proof
    figures:
      - fig-angle-recovery
  exercises.md:
    equations:
      - eq:exercise-commutator
      - eq:exercise-characteristic
    exercises:
      - ex-ode-coordinates
      - ex-ode-uniqueness
      - ex-axis-height
      - ex-angle-rate
      - ex-group-law
      - ex-euler-steps
      - ex-varying-axis
      - ex-hat-commutator
      - ex-conjugate-axis
      - ex-exp-is-rotation
      - ex-partial-sums-orthogonality
      - ex-euler-half-turn
      - ex-cube-cayley-hamilton
      - ex-every-power
      - ex-trace
      - ex-vector-form
      - ex-half-turn
      - ex-chordal-distance
      - ex-first-two-errors
      - ex-terms-from-bound
      - ex-linear-growth
      - ex-naive-series-limit
      - ex-coefficient-no-cancellation
      - ex-principal-log
      - ex-axis-symmetric-part
      - ex-hat-vee
      - ex-axis-angle-zero
      - ex-hat-kernel-rank
      - ex-series-tail
      - ex-series-even-odd
      - ex-euler-parity-split
      - ex-euler-quarter-turns
      - ex-regrouped-seven
      - ex-geometry-split
      - ex-geometry-complex-plane
      - ex-scaling-squaring
      - ex-threshold-cost
      - ex-angle-atan2
      - ex-nearest-rotation
      - ex-original-referee
  original-derivation.md:
    equations:
      - eq:original-start
      - eq:original-exp-series
      - eq:original-omega
      - eq:original-orientation
      - eq:original-zero
      - eq:original-notation
      - eq:original-euler
      - eq:original-powers
      - eq:original-absolute
      - eq:original-signs
      - eq:original-typo
      - eq:original-outer
      - eq:original-fifth
      - eq:original-sixth
      - eq:original-pattern
      - eq:original-reduced
      - eq:original-one-minus-cos
      - eq:original-convergence
      - eq:original-checks
  appendix.md:
    equations:
      - eq:unitary-diagonal
      - eq:spectral-norm
      - eq:svd
      - eq:procrustes
      - eq:taylor-integral
      - eq:fl-model
  performance.md:
    figures:
      - fig-bench-cost
