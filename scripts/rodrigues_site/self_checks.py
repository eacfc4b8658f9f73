r"""The self-checks of the exercises notebook: for an exercise with a computable answer, what
the student assigns to ``answer``, the library's value it is compared with, and how closely.

:func:`rodrigues_site.notebooks.notebook` puts, after the exercise's statement and hint, a
text saying what to assign and within which tolerance, and a code cell::

    answer = ...  # the smallest N
    check(answer, int(terms_needed(np.pi, 1e-10)), atol=0.0)

``check`` (:data:`CHECK_SOURCE`, defined once in the notebook before the first self-check)
prints "right" when the answer is within ``atol + rtol * |value|`` of the library's value,
entry by entry, and "not yet" otherwise: never the value. Each ``expected`` is an expression
in the names of the exercises page's first session (``np``, ``exp``, ``log``, ``hat``,
``vee``, ``power_coefficients``, ``euler_series``, ``expm_series``, ``truncation_error``,
``lagrange_bound``, ``terms_needed``, ``rounding_error_model``). The suite runs every check
with answers worked out independently of the library, and with wrong ones.
"""

from __future__ import annotations

from dataclasses import dataclass

#: The tag of the notebook's self-check cells (the helper and each check).
TAG = "self-check"


@dataclass(frozen=True)
class SelfCheck:
    label: str  # the exercise, ``ex-...``
    ask: str  # Markdown: what ``answer`` is to hold
    expected: str  # a Python expression: the library's value
    rtol: float = 0.0
    atol: float = 0.0

    def tolerance(self) -> str:
        """The tolerance in words, as the notebook states it."""
        if self.rtol == 0.0 and self.atol == 0.0:
            return "exactly"
        parts = []
        if self.atol:
            parts.append(f"an absolute {self.atol:g}")
        if self.rtol:
            parts.append(f"a relative {self.rtol:g}")
        return "within " + " plus ".join(parts) + " (entry by entry)"


CHECK_SOURCE = '''\
def check(answer, expected, *, rtol=0.0, atol=0.0):
    """Print "right" if answer is within atol + rtol * |expected| of expected, entry by
    entry, else "not yet". The expected value is the library's; it is never printed."""
    if answer is ...:
        print("not yet: assign your answer to `answer` first")
        return
    try:
        got = np.asarray(answer, dtype=float)
        want = np.asarray(expected, dtype=float)
        close = got.shape == want.shape and bool(
            np.all(np.abs(got - want) <= atol + rtol * np.abs(want))
        )
    except (TypeError, ValueError):
        close = False
    print("right" if close else "not yet")'''

N_AXIS = "np.array([2.0, -1.0, 2.0]) / 3"

CHECKS = (
    SelfCheck(
        "ex-ode-coordinates",
        r"the point $\mathbf r(t) = (x, y, z)$ from your formulas, for $w = 0.7$, $t = 1.9$ and "
        r"$\mathbf r_0 = (1, -2, 0.5)$",
        "exp([0.0, 0.0, 0.7 * 1.9]) @ np.array([1.0, -2.0, 0.5])",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-angle-rate",
        r"the pair $(a(t), b(t))$ for $\mathbf n = \mathbf e_3$, $\mathbf v = \mathbf e_1$ (so "
        r"$\mathbf w = \mathbf e_2$), $\phi = 0.8$ and $t = 2$",
        "exp([0.0, 0.0, 0.8 * 2.0])[:2, 0]",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-euler-steps",
        r"$\|(I + \cross{\boldsymbol\omega}/N)^N - e^{\cross{\boldsymbol\omega}}\|_2$ for "
        r"$\boldsymbol\omega = (0.3, -0.4, 1.2)$ and $N = 100$, to three digits",
        "np.linalg.norm(np.linalg.matrix_power(np.eye(3) + hat([0.3, -0.4, 1.2]) / 100, 100)"
        " - exp([0.3, -0.4, 1.2]), 2)",
        rtol=5e-3,
    ),
    SelfCheck(
        "ex-varying-axis",
        r"the limit, as $\varepsilon \to 0$, of the third component of "
        r"$\bigl(\log(e^{\varepsilon\cross{\mathbf e_2}}e^{\varepsilon\cross{\mathbf e_1}})"
        r" - \varepsilon(\mathbf e_1 + \mathbf e_2)\bigr)/\varepsilon^2$",
        "log(exp([0.0, 1e-4, 0.0]) @ exp([1e-4, 0.0, 0.0]))[2] / 1e-8",
        atol=1e-3,
    ),
    SelfCheck(
        "ex-hat-commutator",
        r"the vector $\mathbf c$ with $\cross{\mathbf a}\cross{\mathbf b} - \cross{\mathbf b}"
        r"\cross{\mathbf a} = \cross{\mathbf c}$, for $\mathbf a = (1, 2, -0.5)$ and "
        r"$\mathbf b = (0.3, -1, 2)$",
        "vee(hat([1.0, 2.0, -0.5]) @ hat([0.3, -1.0, 2.0])"
        " - hat([0.3, -1.0, 2.0]) @ hat([1.0, 2.0, -0.5]))",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-partial-sums-orthogonality",
        r"$\|S_N^TS_N - I\|_2$ for $\boldsymbol\omega = (0, 0, 2)$ and $N = 8$, to three digits",
        "np.linalg.norm(expm_series(hat([0.0, 0.0, 2.0]), 8).T"
        " @ expm_series(hat([0.0, 0.0, 2.0]), 8) - np.eye(3), 2)",
        rtol=5e-3,
    ),
    SelfCheck(
        "ex-euler-half-turn",
        r"the smallest $N$ with $|\sum_{k < N}(i\pi)^k/k! + 1| < 10^{-10}$",
        "int(terms_needed(np.pi, 1e-10))",
    ),
    SelfCheck(
        "ex-cube-cayley-hamilton",
        r"the four coefficients of $\det(\lambda I - K)$, the highest power first",
        f"np.poly(hat({N_AXIS}))",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-every-power",
        r"the pair $(a_k, b_k)$ for $k = 2027$",
        "power_coefficients(2027)",
    ),
    SelfCheck(
        "ex-trace",
        r"$\operatorname{tr} R$ for $\phi = 1.3$ (about any axis)",
        f"np.trace(exp(1.3 * {N_AXIS}))",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-vector-form",
        r"$R\mathbf v$ from the vector form, for $\mathbf n = (2, -1, 2)/3$, $\phi = 1.3$ and "
        r"$\mathbf v = (0.5, 0.1, -0.7)$",
        f"exp(1.3 * {N_AXIS}) @ np.array([0.5, 0.1, -0.7])",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-half-turn",
        r"the matrix $e^{\pi\cross{\mathbf n}}$ for $\mathbf n = (2, -1, 2)/3$, as a "
        r"$3 \times 3$ array",
        f"exp(np.pi * {N_AXIS})",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-chordal-distance",
        r"$\|R - I\|_F$ for $\phi = 0.5$ (about any axis)",
        "np.linalg.norm(exp([0.5, 0.0, 0.0]) - np.eye(3))",
        rtol=1e-12,
    ),
    SelfCheck(
        "ex-first-two-errors",
        r"the error of the two-term partial sum at $\phi = 2.5$",
        "float(truncation_error(2.5, 2))",
        rtol=1e-12,
    ),
    SelfCheck(
        "ex-terms-from-bound",
        r"the number of terms $N$ that guarantees an error below $10^{-12}$ at $\phi = 1$",
        "int(terms_needed(1.0, 1e-12))",
    ),
    SelfCheck(
        "ex-linear-growth",
        r"the slope $(N(40) - N(20))/20$ of `terms_needed` at $\tau = 2^{-52}$",
        "(int(terms_needed(40.0, 2.0**-52)) - int(terms_needed(20.0, 2.0**-52))) / 20",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-naive-series-limit",
        r"the largest whole number $\phi$ at which the model with 200 terms is at most "
        r"$10^{-8}$",
        "max(p for p in range(1, 41) if float(rounding_error_model(float(p), 200)) <= 1e-8)",
    ),
    SelfCheck(
        "ex-coefficient-no-cancellation",
        r"$(1 - \cos\phi)/\phi^2$ at $\phi = 10^{-5}$, computed in float64 to twelve digits",
        # An off-diagonal entry of exp is (1 - cos phi) n_x n_z, which the library computes
        # without cancellation.
        "2 * exp(1e-5 * np.array([1.0, 0.0, 1.0]) / np.sqrt(2))[0, 2] / 1e-10",
        rtol=1e-12,
    ),
    SelfCheck(
        "ex-principal-log",
        r"the principal logarithm of $e^{\cross{\boldsymbol\omega}}$ for "
        r"$\boldsymbol\omega = (3, -4, 1)$, as a vector",
        "log(exp([3.0, -4.0, 1.0]))",
        atol=1e-12,
    ),
    SelfCheck(
        "ex-axis-symmetric-part",
        r"the axis $\mathbf n$ as you recover it from the symmetric part, at "
        r"$\phi = \pi - 10^{-12}$",
        f"log(exp((np.pi - 1e-12) * {N_AXIS})) / (np.pi - 1e-12)",
        atol=1e-14,
    ),
)
