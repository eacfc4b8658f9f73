r"""The accuracy and speed that the library promises, in one place.

The docstrings of `rodrigues.exp` and `rodrigues.log`, the README and the site's "Performance
and accuracy" page state these bounds; ``tests/library/test_accuracy_screened.py`` asserts
them over $2 \times 10^4$ samples per regime and the package ``scripts/rodrigues_site/bench/``
measures them over $10^5$ (its results are in ``docs/data/bench.json``).
Errors are in units of ``float64``'s machine epsilon $\varepsilon = 2^{-52}$.
"""

from __future__ import annotations

__all__ = [
    "BATCH_SIZES",
    "EXP_EPS_BEYOND_PI",
    "EXP_EPS_UP_TO_PI",
    "LOG_EPS",
    "LOG_EPS_FLOAT64",
    "ROUND_TRIP_EPS",
]

#: exp: largest entrywise error, absolute, for angles up to pi.
EXP_EPS_UP_TO_PI = 3.0
#: exp: largest entrywise error beyond pi, relative to the angle |omega| (the rounding of the
#: angle itself moves the rotation by eps |omega|).
EXP_EPS_BEYOND_PI = 1.5
#: log: largest componentwise error relative to |omega|, in every regime, pi included.
LOG_EPS = 1.0
#: log where numpy's longdouble is float64 itself (Windows, macOS on arm64): the same formulas
#: evaluated in float64.
LOG_EPS_FLOAT64 = 2.0
#: exp(log R) - R: largest entrywise error of the round trip, for rotations computed by exp.
ROUND_TRIP_EPS = 5.0
#: The batch sizes of the speed comparison with scipy's Rotation (1 is one vector or one
#: matrix, without a batch dimension).
BATCH_SIZES = (1, 10, 100, 1_000, 10_000, 100_000, 1_000_000)
