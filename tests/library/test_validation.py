"""Tests of rodrigues._validation: the dtype policy, shapes and messages."""

from __future__ import annotations

import re

import numpy as np
import pytest

import rodrigues
from rodrigues._validation import as_real_array, as_terms, describe, result_dtype


def test_float64_and_float32_pass_through_without_copy() -> None:
    for dtype in (np.float64, np.float32):
        x = np.ones((2, 3), dtype)
        out = as_real_array(x, "x", trailing=(3,))
        assert out is x
        assert out.dtype == dtype


def test_integers_are_promoted_to_float64() -> None:
    for dtype in (np.int8, np.int64, np.uint16):
        out = as_real_array(np.arange(3, dtype=dtype), "x", trailing=(3,))
        assert out.dtype == np.float64
        assert np.array_equal(out, [0.0, 1.0, 2.0])
    assert as_real_array([1, 2, 3], "x").dtype == np.float64
    assert as_real_array(2.5, "x").dtype == np.float64


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (np.ones(3, np.complex128), r"x must be real; got complex dtype complex128"),
        (np.ones(3, bool), r"x must be numeric; got boolean dtype"),
        (np.ones(3, np.float16), r"x must have dtype float64 or float32 .*; got dtype float16"),
        (np.ones(3, np.longdouble), r"x must have dtype float64 or float32"),
        (np.array(["a"]), r"x must be an array of real numbers; got an array of dtype <U1"),
        (np.array([None]), r"x must be an array of real numbers"),
        ([[1.0], [1.0, 2.0]], r"x must be an array of real numbers; got a ragged list"),
        ("abc", r"x must be an array of real numbers; got str 'abc'"),
    ],
)
def test_refused_kinds_of_data(value: object, text: str) -> None:
    with pytest.raises(TypeError, match=text):
        as_real_array(value, "x")  # type: ignore[arg-type]


def test_trailing_shapes() -> None:
    as_real_array(np.zeros((5, 3)), "w", trailing=(3,))
    as_real_array(np.zeros((2, 4, 4)), "A", trailing=(-2, -2))
    as_real_array(np.zeros((2, 7)), "p", trailing=(-1,))
    with pytest.raises(ValueError, match=r"w must have shape \(\.\.\., 3\); got shape \(5, 2\)"):
        as_real_array(np.zeros((5, 2)), "w", trailing=(3,))
    with pytest.raises(
        ValueError, match=r"A must have shape \(\.\.\., n, n\); got shape \(4, 3\)"
    ):
        as_real_array(np.zeros((4, 3)), "A", trailing=(-2, -2))
    with pytest.raises(ValueError, match=r"R must have shape \(\.\.\., 3, 3\); got shape \(3,\)"):
        as_real_array(np.zeros(3), "R", trailing=(3, 3))


def test_finiteness() -> None:
    with pytest.raises(ValueError, match=r"w must be finite; got inf at index \(1, 0\)"):
        as_real_array(np.array([[0.0, 1.0], [np.inf, 0.0]]), "w")
    out = as_real_array([np.nan], "w", finite=False)
    assert np.isnan(out[0])


def test_as_terms() -> None:
    assert as_terms(0) == 0
    assert as_terms(np.int32(7)) == 7
    with pytest.raises(ValueError, match=r"terms must be a non-negative integer; got -1"):
        as_terms(-1)
    with pytest.raises(TypeError, match=r"terms must be a non-negative integer; got float 2.0"):
        as_terms(2.0)
    with pytest.raises(TypeError, match=r"N must be a non-negative integer; got True"):
        as_terms(True, "N")


def test_describe_and_result_dtype() -> None:
    assert describe(np.zeros((2, 3))) == "an array of dtype float64 and shape (2, 3)"
    assert describe([1, 2]) == "a list of shape (2,)"
    assert describe((1, [1, 2])) == "a ragged tuple"
    assert describe(None) == "NoneType"
    assert result_dtype(np.zeros(1, np.float32), np.zeros(1)) == np.float64


def test_masked_entries_in_lists_are_refused_without_a_warning() -> None:
    # np.asarray reads numpy.ma.masked in a list as NaN with a UserWarning (an error here:
    # filterwarnings = error), and a partly masked array in a list as its hidden data.
    cases = [
        ([np.ma.masked, 1.0, 2.0], r"a list with 1 masked entry \(the first at index \(0,\)\)"),
        (
            [[0.0, 1.0, 2.0], (1.0, np.ma.masked, np.ma.masked)],
            r"a list with 2 masked entries \(the first at index \(1, 1\)\)",
        ),
        (
            (np.ma.array([1.0, 2.0, 3.0], mask=[0, 1, 0]), [1.0, 2.0, 3.0]),
            r"a tuple with 1 masked entry \(the first at index \(0, 1\)\)",
        ),
        ([[[np.ma.masked] * 3] * 2] * 2, r"a list with 12 masked entries"),
    ]
    for value, text in cases:
        with pytest.raises(ValueError, match=rf"^w must have a value in every entry; got {text}"):
            as_real_array(value, "w")
    with pytest.raises(ValueError, match=r"^omega must have a value in every entry; got a list"):
        rodrigues.hat([np.ma.masked, 1.0, 2.0])


def test_lists_of_unmasked_entries_are_their_values() -> None:
    # A masked array with nothing masked is its data, in a list as on its own.
    got = as_real_array(
        [np.ma.array([0.5, 1.0, 2.0]), [np.float32(3.0), 4, np.ma.array(5.0)]], "w"
    )
    assert type(got) is np.ndarray
    assert np.array_equal(got, [[0.5, 1.0, 2.0], [3.0, 4.0, 5.0]])
    # A list that holds itself is no array: refused as before, at once.
    loop: list[object] = [1.0]
    loop.append(loop)
    with pytest.raises(TypeError, match=r"w must be an array of real numbers; got a ragged list"):
        as_real_array(loop, "w")  # type: ignore[arg-type]
    # One whose first entry is itself nests without end: said so.
    itself: list[object] = []
    itself.append(itself)
    with pytest.raises(
        TypeError, match=r"^w must be an array of real numbers; got a list that contains itself$"
    ):
        as_real_array(itself, "w")  # type: ignore[arg-type]


def test_a_list_nested_deeper_than_numpy_allows_is_refused() -> None:
    # numpy takes at most 64 dimensions: 64 levels of lists are an array, 70 are refused by
    # the argument's name (the walk looking for masked entries stops at 64 levels).
    deep: list[object] = [1.0]
    for _ in range(63):
        deep = [deep]
    assert as_real_array(deep, "w").shape == (1,) * 64
    for _ in range(6):
        deep = [deep]
    message = (
        "w must be an array of real numbers; got a list nested deeper than numpy's 64 dimensions"
    )
    with pytest.raises(TypeError, match="^" + re.escape(message) + "$"):
        as_real_array(deep, "w")  # type: ignore[arg-type]
    # One level over the limit is too deep; a ragged list 64 levels deep is ragged.
    over: list[object] = [1.0]
    for _ in range(64):
        over = [over]
    with pytest.raises(TypeError, match="^" + re.escape(message) + "$"):
        as_real_array(over, "w")  # type: ignore[arg-type]
    ragged: list[object] = [[1.0], [1.0, 2.0]]
    for _ in range(62):
        ragged = [ragged]
    with pytest.raises(
        TypeError, match=r"^w must be an array of real numbers; got a ragged list$"
    ):
        as_real_array(ragged, "w")  # type: ignore[arg-type]


def test_a_masked_entry_is_refused_with_the_whole_message() -> None:
    import re

    masked = np.ma.masked_array([1.0, 2.0, 3.0], mask=[False, True, False])
    msg = (
        "x must have a value in every entry; got a masked array with 1 masked entry (the "
        "first at index (1,)); fill them (numpy.ma.filled) or drop them before the call"
    )
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        as_real_array(masked, "x", trailing=(3,))
