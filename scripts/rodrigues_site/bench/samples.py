"""The inputs the bench measures on: unit axes, the angle regimes of the accuracy tables, and
the near-half-turn matrices that scipy and rounding produce (the tests use the same classes)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def unit(rng: np.random.Generator, n: int) -> np.ndarray:
    """n unit vectors, uniform on the sphere."""
    d = rng.normal(size=(n, 3))
    norm: np.ndarray = np.linalg.norm(d, axis=1)
    units: np.ndarray = d / norm[:, None]
    return units


#: The regimes beyond a half turn, where exp's error is relative to |omega| and log is not
#: measured (its principal value is another vector).
BEYOND_PI = ("pi..10 (beyond pi)", "10..1e6")


def regimes(n: int) -> dict[str, np.ndarray]:
    """n rotation vectors per angle regime (4 zero vectors for "0"), the same on every run."""
    rng = np.random.default_rng(2026)
    u = unit(rng, n)
    nearest_pi = np.pi  # the float nearest pi
    return {
        "0": np.zeros((4, 3)),
        "1e-300..1e-12": u * 10.0 ** rng.uniform(-300, -12, n)[:, None],
        "1e-12..1e-3": u * 10.0 ** rng.uniform(-12, -3, n)[:, None],
        "1e-3..3 (moderate)": u * rng.uniform(1e-3, 3.0, n)[:, None],
        "pi - 1e-12..pi": u * (nearest_pi - 10.0 ** rng.uniform(-16, -12, n))[:, None],
        "float nearest pi": u * nearest_pi,
        BEYOND_PI[0]: u * rng.uniform(np.pi, 10.0, n)[:, None],
        BEYOND_PI[1]: u * 10.0 ** rng.uniform(1, 6, n)[:, None],
    }


def near_half_turns(n: int, seed: int = 5) -> dict[str, np.ndarray]:
    """Rotation matrices a few units in the last place off an exact half turn, as scipy and
    rounding make them: from quaternions (1, ~1e-15, ~1e-15, ~1e-35), and diag(-1, -1, 1) with
    entries of about 1e-15 off the diagonal."""
    rng = np.random.default_rng(seed)
    tiny = rng.normal(size=(n, 3)) * [1e-15, 1e-15, 1e-35]
    quaternions = np.column_stack([np.ones(n), tiny])
    off = rng.normal(size=(n, 3, 3)) * 1e-15 * (1.0 - np.eye(3))
    return {
        "from_quat([1, ~1e-15, ~1e-15, ~1e-35])": Rotation.from_quat(quaternions).as_matrix(),
        "diag(-1, -1, 1) + ~1e-15 off the diagonal": np.diag([-1.0, -1.0, 1.0]) + off,
    }
