"""The second outside audit's reproducers: each is answered right or refused by name.

One test (or one parametrised family) per finding of the audit, each failing on the code the
audit read: the caller's ``numpy.errstate`` never breaks a valid call, a large ``atol`` never
gives NaN, ``project_to_rotation`` refuses exactly the matrices whose nearest rotation is not
unique, integers beyond ``float64``'s exact range are promoted (or refused by name, the value
shortened), a tolerance too large for a float is refused by name, the truncation error of a
subnormal angle is rounded correctly, a list with a string entry is described as such, and
``axis_angle`` returns arrays.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import mpmath
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rodrigues as R
from rodrigues import inverse

SUB = float(np.finfo(np.float64).smallest_subnormal)
TINY_W = np.array([1e-300, -2e-310, 0.0])

# Valid calls whose intermediates underflow (squares of tiny entries, tiny terms of a series)
# or that sit at the edges of the float range: numpy's default error state ignores underflow,
# and the library must not depend on that default.
VALID_CALLS: dict[str, Callable[[], Any]] = {
    "exp zero": lambda: R.exp([0.0, 0.0, 0.0]),
    "exp tiny": lambda: R.exp([1e-300, 0.0, 0.0]),
    "exp subnormal": lambda: R.exp([SUB, -SUB, 0.0]),
    "exp tiny batch": lambda: R.exp(np.tile(TINY_W, (300, 1))),
    "exp huge": lambda: R.exp([1e300, 1e300, 0.0]),
    "exp float32 tiny": lambda: R.exp(np.array([1e-30, 0.0, 0.0], dtype=np.float32)),
    "rotate tiny": lambda: R.rotate([1e-300, 0.0, 0.0], [1.0, 2.0, 3.0]),
    "rotate tiny v": lambda: R.rotate([0.3, 0.2, 0.1], [1e-310, 0.0, 1e-300]),
    "rotate huge v": lambda: R.rotate([0.3, 0.2, 0.1], [1e308, 1e308, 0.0]),
    "hat tiny": lambda: R.hat([1e-310, 0.0, 0.0]),
    "vee tiny": lambda: R.vee(R.hat([1e-310, 0.0, 0.0])),
    "axis_angle tiny": lambda: R.axis_angle([1e-310, 0.0, 1e-320]),
    "log identity": lambda: R.log(np.eye(3)),
    "log tiny": lambda: R.log(R.exp(TINY_W)),
    "log tiny batch": lambda: R.log(R.exp(np.tile(TINY_W, (300, 1)))),
    "log tiny skew": lambda: R.log([[1.0, -1e-300, 0.0], [1e-300, 1.0, -SUB], [0.0, SUB, 1.0]]),
    "log half turn": lambda: R.log(np.diag([-1.0, -1.0, 1.0])),
    "log near half turn": lambda: R.log(Rotation.from_quat([1, 1e-15, 1e-15, 1e-35]).as_matrix()),
    "project tiny": lambda: R.project_to_rotation(1e-300 * np.eye(3)),
    "project subnormal": lambda: R.project_to_rotation(SUB * np.eye(3)),
    "expm_series tiny": lambda: R.expm_series(R.hat([1e-300, 0.0, 0.0]), 6),
    "regrouped tiny": lambda: R.regrouped_series([1e-300, 0.0, 0.0], 6),
    "sin_series tiny": lambda: R.sin_series(1e-300, 7),
    "one_minus_cos tiny": lambda: R.one_minus_cos_series(1e-300, 7),
    "euler_series tiny": lambda: R.euler_series(1e-300, 6),
    "euler_partial_sums tiny": lambda: R.euler_partial_sums(1e-300, 6),
    "truncation_error tiny": lambda: R.truncation_error(1e-300, 5, "fro"),
    "truncation_error every": lambda: R.truncation_error(1e-300, 5, every=True),
    "truncation_error large": lambda: R.truncation_error(700.0, 40),
    "lagrange_bound tiny": lambda: R.lagrange_bound(1e-300, 5),
    "terms_needed tiny": lambda: R.terms_needed(1e-300, 1e-300),
    "rounding_error_model tiny": lambda: R.rounding_error_model(1e-300, 5),
    "power_coefficients": lambda: R.power_coefficients(7),
}


@pytest.mark.parametrize("mode", ["raise", "warn"])
@pytest.mark.parametrize("name", sorted(VALID_CALLS))
def test_the_callers_errstate_never_breaks_a_valid_call(name: str, mode: str) -> None:
    call = VALID_CALLS[name]
    want = call()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all=mode):
            got = call()
    for g, w in zip(got, want, strict=True) if isinstance(want, tuple) else [(got, want)]:
        np.testing.assert_array_equal(g, w)


@pytest.mark.parametrize(
    ("matrix", "atol"),
    [
        ([[1.4, -1.01, 0.0], [1.01, 1.4, 0.0], [0.0, 0.0, 1.7]], 2),
        ([[6.0, -3.0, 0.0], [3.0, 6.0, 0.0], [0.0, 0.0, 1.0]], 50),
    ],
)
def test_a_large_atol_is_refused_by_name(matrix: list[list[float]], atol: float) -> None:
    with pytest.raises(ValueError, match=r"^atol must be at most 0\.5"):
        R.log(matrix, atol=atol)


def test_log_is_finite_for_every_matrix_the_largest_atol_accepts() -> None:
    # Rotations spoiled by random perturbations up to the accepted limit of non-orthogonality,
    # at every angle (small angles, where arcsin would see a sine above 1, included).
    rng = np.random.default_rng(7)
    w = rng.normal(size=(20000, 3))
    w *= (rng.uniform(0, np.pi, 20000) ** 3 / np.pi**2 / np.linalg.norm(w, axis=1))[:, None]
    m = R.exp(w) + rng.uniform(-0.3, 0.3, size=(20000, 3, 3)) * rng.uniform(0, 1, (20000, 1, 1))
    gram = np.abs(np.swapaxes(m, -1, -2) @ m - np.eye(3)).max(axis=(-2, -1))
    m = m[(gram <= inverse.MAX_ATOL) & (np.linalg.det(m) > 0.5)]
    assert len(m) > 2000
    assert np.isfinite(R.log(m, atol=inverse.MAX_ATOL)).all()


def _nearest_is_unique(sigma: np.ndarray, det_sign: float) -> bool:
    # Special orthogonal Procrustes: max tr(W S) over W in SO(3) (det M > 0) is reached at
    # W = I alone iff s2 + s3 > 0; over det W = -1 (det M < 0) at diag(1, 1, -1) alone iff
    # s2 > s3.
    return bool(sigma[1] + det_sign * sigma[2] > 0)


PROJECTION_CASES = [
    ((1.0, 1.0, 1.0), -1.0),  # -I
    ((1.0, 1.0, 1.0), 1.0),  # I
    ((2.0, 1.0, 1.0), -1.0),  # diag(2, 1, -1)
    ((1.0, 1.0, 1.0), -1.0),  # diag(1, 1, -1)
    ((1.0, 1e-15, 1e-15), 1.0),  # nearly rank 1, det > 0: the answer, I, is unique
    ((1.0, 1e-15, 1e-15), -1.0),  # the same with det < 0: not unique
    ((3.0, 2.0, 1.0), -1.0),
    ((3.0, 2.0, 0.0), 1.0),  # rank 2: unique
    ((1.0, 0.0, 0.0), 1.0),  # rank 1: not unique
    ((1.0, 0.5, 0.5), -1.0),
    ((1.0, 0.5, 0.25), -1.0),
]


@pytest.mark.parametrize(("sigma", "det_sign"), PROJECTION_CASES)
@pytest.mark.parametrize("frame", ["axes", "rotated"])
def test_project_to_rotation_refuses_exactly_the_non_unique(
    sigma: tuple[float, float, float], det_sign: float, frame: str
) -> None:
    s = np.diag(sigma) @ np.diag([1.0, 1.0, det_sign])
    if frame == "axes":
        u = v = np.eye(3)
    else:
        u, v = Rotation.from_rotvec([[0.3, -0.2, 0.5], [-1.1, 0.4, 0.2]]).as_matrix()
    m = u @ s @ v.T
    if _nearest_is_unique(np.array(sigma), det_sign):
        q = R.project_to_rotation(m)
        np.testing.assert_allclose(q.T @ q, np.eye(3), rtol=0, atol=1e-15)
        assert np.linalg.det(q) > 0
        # the nearest rotation is U diag(1, 1, sign det M) V^T, here u v^T; where the gap
        # sigma_2 + sign(det M) sigma_3 is tiny the rounding of m moves it, but no rotation is
        # nearer to m than the one returned
        best = u @ v.T
        if sigma[1] + det_sign * sigma[2] > 1e-3:
            np.testing.assert_allclose(q, best, rtol=0, atol=1e-13)
        assert np.linalg.norm(m - q) <= np.linalg.norm(m - best) + 1e-15
    else:
        with pytest.raises(ValueError, match=r"^M must .* not unique"):
            R.project_to_rotation(m)


def test_project_to_rotation_states_its_criterion_once() -> None:
    doc = R.project_to_rotation.__doc__ or ""
    assert doc.count(r"\sigma_2 + \operatorname{sign}(\det M)\,\sigma_3") == 1


@pytest.mark.parametrize(
    ("given", "float_twin"),
    [
        (lambda: R.exp([10**20, 0, 0]), lambda: R.exp([1e20, 0.0, 0.0])),
        (lambda: R.exp([-(2**63) - 1, 0, 0]), lambda: R.exp([-(2.0**63), 0.0, 0.0])),
        (lambda: R.exp([[2**64, 1, 0]]), lambda: R.exp([[2.0**64, 1.0, 0.0]])),
        (lambda: R.sin_series(10**20, 3), lambda: R.sin_series(1e20, 3)),
        (lambda: R.axis_angle([3, 4, 10**30])[1], lambda: R.axis_angle([3.0, 4.0, 1e30])[1]),
    ],
)
def test_integers_beyond_int64_are_promoted(
    given: Callable[[], Any], float_twin: Callable[[], Any]
) -> None:
    np.testing.assert_array_equal(given(), float_twin())


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: R.exp([10**400, 0, 0]), "omega"),
        (lambda: R.sin_series(-(10**400), 3), "phi"),
        (lambda: R.exp([[0, 0, 0], [1, 10**5000, 2]]), "omega"),
    ],
)
def test_integers_beyond_float64_are_refused_by_name_with_the_value_shortened(
    call: Callable[[], Any], name: str
) -> None:
    with pytest.raises(ValueError, match=rf"^{name} must ") as info:
        call()
    assert len(str(info.value)) < 300
    assert "float64" in str(info.value)


@pytest.mark.parametrize(
    "call",
    [
        lambda: R.log(np.eye(3), atol=10**400),
        lambda: R.vee(np.zeros((3, 3)), atol=10**400),
        lambda: R.vee(np.zeros((3, 3)), atol=-(10**400)),
    ],
)
def test_a_tolerance_beyond_float64_is_refused_by_name(call: Callable[[], Any]) -> None:
    with pytest.raises(ValueError, match=r"^atol must ") as info:
        call()
    assert len(str(info.value)) < 300


def test_the_truncation_error_of_subnormal_angles_is_rounded_correctly() -> None:
    # |r_1(i x)| = |e^{ix} - 1| = 2 sin(x/2), and |r_2(ix)| = |e^{ix} - 1 - ix|, exactly.
    xs = [SUB, 3 * SUB, 2.0**-1060, 2.0**-1022, 1e-300, 1e-20]
    with mpmath.workdps(60):
        for x in xs:
            want1 = float(2 * mpmath.sin(mpmath.mpf(x) / 2))
            want2 = float(abs(mpmath.expjpi(mpmath.mpf(x) / mpmath.pi) - 1 - 1j * mpmath.mpf(x)))
            assert float(R.truncation_error(x, 1)) == want1, x
            every = R.truncation_error(x, 2, every=True)
            assert float(every[1]) == want1, x
            assert float(every[2]) == float(R.truncation_error(x, 2)) == want2, x


def test_a_list_with_a_string_entry_is_described() -> None:
    with pytest.raises(TypeError, match=r"got a list of shape \(3,\) holding str 'a'"):
        R.exp([1.0, "a", 0.0])
    with pytest.raises(TypeError, match=r"holding str 'x'"):
        R.log([[1, 0, 0], [0, 1, 0], [0, 0, "x"]])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_axis_angle_returns_arrays(dtype: Any) -> None:
    for w in ([0.0, 3.0, 4.0], [[0.0, 3.0, 4.0]], [0.0, 0.0, 0.0]):
        axis, angle = R.axis_angle(np.array(w, dtype=dtype))
        assert type(axis) is np.ndarray
        assert type(angle) is np.ndarray
        assert angle.shape == np.shape(w)[:-1]
        assert angle.dtype == dtype


@pytest.mark.parametrize(("phi", "terms"), [(1e19, 10**20), (1e300, 2**70), (1e10, 10**11)])
def test_rounding_error_model_beyond_float64_is_inf_as_documented(phi: float, terms: int) -> None:
    # log(phi^k / k!) at k = floor(phi) is about phi (log(phi) - log(phi) + 1) = phi > 710
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert float(R.rounding_error_model(phi, terms)) == np.inf
    assert "inf" in (R.rounding_error_model.__doc__ or "").split("Raises")[0]


def test_rounding_error_model_takes_any_number_of_terms() -> None:
    # Past N > phi the largest term is at k = floor(phi) however many terms are summed.
    assert float(R.rounding_error_model(30.0, 10**20)) == float(R.rounding_error_model(30.0, 31))
    assert float(R.rounding_error_model(30.0, 2**70)) == float(R.rounding_error_model(30.0, 100))


def test_exp_of_huge_norms_reads_its_input_once(monkeypatch: pytest.MonkeyPatch) -> None:
    # Work linear in the batch: the input is validated once, not again in every block whose
    # squares overflow (which made the work grow with the square of the batch).
    from rodrigues import closed_form

    calls = 0
    validate = closed_form.as_real_array

    def counted(*args: Any, **kwargs: Any) -> Any:
        nonlocal calls
        calls += 1
        return validate(*args, **kwargs)

    monkeypatch.setattr(closed_form, "as_real_array", counted)
    w = np.random.default_rng(3).normal(size=(5 * closed_form._BLOCK, 3)) * 1e200
    r = R.exp(w)
    assert calls == 1
    assert np.isfinite(r).all()
