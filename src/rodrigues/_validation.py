r"""Input validation shared by every public function.

Every public function passes its arguments through the checks of this module before it
computes anything, so that bad input is refused in one place, with one style of message:
the argument's name, what was expected, what came, and what to do where there is a remedy.
A bad entry, vector or matrix is located the same way in every message: `` at index (i, j)``,
the index into the argument as it was given (an entry's full index for a per-entry fault,
the batch index of the vector or matrix for a fault of a whole vector or matrix).

Input classes
-------------
* ``float64`` is computed in ``float64``.
* ``float32`` is accepted and returned as ``float32``. Functions whose subject is the
  rounding itself (the series of `rodrigues.series`) compute in ``float32``; functions whose
  subject is a value (`rodrigues.exp`, `rodrigues.rotate`, `rodrigues.log`,
  `rodrigues.project_to_rotation`, `rodrigues.axis_angle`) evaluate in ``float64`` and round
  once to ``float32``, so their ``float32`` results are correct to about half a ``float32``
  rounding error. `rodrigues.hat` and `rodrigues.vee` only move entries and are exact in
  either. Each module's docstring says which it does.
* Integer input is promoted to ``float64``.
* Non-native byte order (``'>f8'`` on a little-endian machine, for example data read from a
  big-endian file) is accepted: the values are the same, and they are converted to the
  native order of the same dtype.
* Subclasses of ``numpy.ndarray`` are converted to plain arrays first: their values are used,
  their semantics are not. A ``numpy.matrix`` is read as the 2-D array of its entries (so
  ``np.matrix([[1., 2, 3]])`` is one vector of shape ``(1, 3)``), and results are always
  plain ``numpy.ndarray``.
* A masked array (``numpy.ma.MaskedArray``) with no entry masked is its data. One with a
  masked entry is refused with a `ValueError` that says where: a masked entry has no value
  to compute with, and neither filling it nor dropping it has a meaning this library could
  choose (fill it with ``numpy.ma.filled`` or drop it first). The same holds inside a list
  or tuple: ``numpy.ma.masked`` among plain numbers, or a masked array among rows, is refused
  in the same words, with the entry's index in the list.
* Booleans, complex numbers, ``float16``, extended precision, strings and objects are refused
  with a `TypeError`; NaN and infinities with a `ValueError`.
* Flags (``every``, ``as_mpmath``) take ``True`` or ``False`` only (Python or numpy
  booleans); anything else, a string such as ``'no'`` or an array, is a `TypeError`.
* Integer arguments (``terms``, ``k``, ``dps``) take Python or numpy integers, not booleans
  or floats; tolerances take real scalars.

Floating-point range
--------------------
No public function lets a numpy ``RuntimeWarning`` escape. An intermediate that does not fit
in ``float64`` is either avoided (by scaling with a power of two, which is exact) when the
answer itself is representable, or refused with a `ValueError` that says which value is not
representable. `rodrigues.exp`, `rodrigues.rotate` and `rodrigues.axis_angle` refuse in the
same words a rotation vector whose norm overflows ``float64`` (its angle is not
representable); the series raise `rodrigues.SeriesOverflowError`, a `ValueError`, for the
same vectors and for terms that overflow.

Bounded work
------------
Functions whose cost grows with an argument either stop as soon as the rest cannot change
the result (the series: once every term has underflowed to zero), or refuse beyond a
documented limit with a `ValueError` that names it: ``MAX_OUTPUT_SIZE`` ($2^{26}$)
entries for a result that grows with ``terms``, and the limits of `rodrigues.error` and
`rodrigues.reference`.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterator, Sequence
from itertools import chain
from typing import Any, SupportsIndex

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "MAX_OUTPUT_SIZE",
    "as_choice",
    "as_flag",
    "as_integer",
    "as_positive",
    "as_real_array",
    "as_terms",
    "as_tolerance",
    "at_index",
    "broadcast_batch",
    "check_output_size",
    "describe",
    "first_false",
    "norm_overflow_message",
    "result_dtype",
    "short",
]

_SUPPORTED_FLOATS = (np.dtype(np.float32), np.dtype(np.float64))

#: The most entries a result that grows with ``terms`` may have (64 Mi: 1 GiB of
#: ``complex128``); a larger request is refused before anything is allocated.
MAX_OUTPUT_SIZE = 2**26

#: The entry types of the common nested lists, which hold no masked entry.
_NUMBERS = frozenset({float, int, np.float64, np.float32, np.int64, np.int32})
_SEQUENCES = frozenset({list, tuple})
#: numpy's most dimensions (64 since numpy 2; 32 before): no array nests deeper.
_MAX_DEPTH = 64


def describe(x: Any) -> str:
    """A short description of what came, for error messages: type, dtype and shape."""
    if isinstance(x, np.ndarray):
        kind = "an array" if type(x) is np.ndarray else f"a {type(x).__name__}"
        return f"{kind} of dtype {x.dtype} and shape {x.shape}"
    if isinstance(x, (list, tuple)):
        try:
            arr = np.asarray(x)
        except (ValueError, TypeError):
            return _unconvertible(x)
        if arr.dtype == object:
            return f"a ragged or mixed {type(x).__name__}"
        text = _first_text(x, ())
        held = f" holding {describe(text[0])}{at_index(text[1])}" if text else ""
        return f"a {type(x).__name__} of shape {arr.shape}{held}"
    return f"{type(x).__name__} {x!r}" if np.isscalar(x) else type(x).__name__


def _first_text(x: Any, index: tuple[int, ...]) -> tuple[Any, tuple[int, ...]] | None:
    """The first string (or bytes) entry of a nested list or tuple and its index, if any."""
    if isinstance(x, (str, bytes)):
        return x, index
    if isinstance(x, (list, tuple)):
        for i, item in enumerate(x):
            found = _first_text(item, (*index, i))
            if found:
                return found
    return None


def short(value: Any) -> str:
    """A value for an error message: an integer too long to quote as its order of magnitude."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**20:
        # math.log10 takes integers of any size, where str() refuses past 4300 digits.
        sign = "-" if value < 0 else ""
        return f"an integer of about {sign}1e{math.log10(abs(value)):.0f}"
    return repr(value)


def _unconvertible(x: list[Any] | tuple[Any, ...]) -> str:
    """A nested list or tuple numpy could not convert, for `describe`: one whose first entries
    nest too deep or lead back to itself, or else a ragged one."""
    kind = type(x).__name__
    level: Any = x
    seen: set[int] = set()
    for _ in range(_MAX_DEPTH + 1):
        if not isinstance(level, (list, tuple)) or not level:
            return f"a ragged {kind}"
        if id(level) in seen:
            return f"a {kind} that contains itself"
        seen.add(id(level))
        level = level[0]
    return f"a {kind} nested deeper than numpy's {_MAX_DEPTH} dimensions"


def at_index(index: Sequence[SupportsIndex]) -> str:
    """`` at index (i, j)`` for an index into an argument, or ``''`` for a scalar argument."""
    return f" at index {tuple(operator.index(i) for i in index)}" if len(index) else ""


def first_false(ok: NDArray[np.bool_]) -> tuple[int, ...]:
    """The index of the first ``False`` in ``ok`` (``()`` for a 0-d array)."""
    return tuple(int(i) for i in np.argwhere(~np.asarray(ok))[0])


def result_dtype(*arrays: NDArray[Any]) -> np.dtype[Any]:
    """The floating dtype a computation on already validated arrays is carried out in."""
    return np.result_type(*arrays)


def _masked_message(name: str, kind: str, count: int, first: tuple[int, ...]) -> str:
    entries = "entry" if count == 1 else "entries"
    return (
        f"{name} must have a value in every entry; got {kind} with {count} masked {entries} "
        f"(the first{at_index(first)}); fill them (numpy.ma.filled) or drop them before the call"
    )


def _holds_masked(x: list[Any] | tuple[Any, ...]) -> bool:
    """Whether a nested list or tuple holds a masked array with a masked entry.

    ``np.asarray`` would read ``numpy.ma.masked`` there as NaN with a `UserWarning`, and a
    partly masked array as its hidden data. One pass a nesting level, in C loops (cheaper
    than numpy's conversion of the same list), at most ``_MAX_DEPTH`` levels; a list that
    holds itself ends the walk (it is no array: numpy runs out of memory on it).
    """
    level: list[Any] | tuple[Any, ...] = x
    seen: set[int] = set()
    for _ in range(_MAX_DEPTH):
        kinds = set(map(type, level))
        if not kinds <= _SEQUENCES:
            if kinds <= _NUMBERS:
                return False
            if any(issubclass(k, np.ma.MaskedArray) for k in kinds) and any(
                isinstance(e, np.ma.MaskedArray) and np.ma.getmaskarray(e).any() for e in level
            ):
                return True
            level = [e for e in level if isinstance(e, (list, tuple))]
        if not level or id(level[0]) in seen:
            return False
        seen.add(id(level[0]))
        # the last level (numbers) is only looked at, never copied
        if set(map(type, chain.from_iterable(level))) <= _NUMBERS:
            return False
        level = list(chain.from_iterable(level))
    return False


def _masked_entries(x: Any, index: tuple[int, ...], path: set[int]) -> Iterator[tuple[int, ...]]:
    """The index of every masked entry of a nested list or tuple, in order (error path)."""
    if isinstance(x, np.ma.MaskedArray):
        for where in np.argwhere(np.ma.getmaskarray(x)):
            yield index + tuple(int(i) for i in where)
    elif isinstance(x, (list, tuple)) and id(x) not in path:
        for i, item in enumerate(x):
            yield from _masked_entries(item, (*index, i), path | {id(x)})


def _as_plain_array(x: Any, name: str) -> NDArray[Any]:
    """``x`` as a base-class ndarray of native byte order (see the module docstring)."""
    if isinstance(x, np.ma.MaskedArray):
        mask = np.ma.getmaskarray(x)
        if mask.any():
            count = int(mask.sum())
            raise ValueError(_masked_message(name, "a masked array", count, first_false(~mask)))
        arr = np.asarray(x.data)
    else:
        if isinstance(x, (list, tuple)) and _holds_masked(x):
            found = list(_masked_entries(x, (), set()))
            kind = f"a {type(x).__name__}"
            raise ValueError(_masked_message(name, kind, len(found), found[0]))
        try:
            # asarray drops ndarray subclasses (np.matrix keeps no 2-D semantics here).
            arr = np.asarray(x)
        except (ValueError, TypeError) as exc:
            msg = f"{name} must be an array of real numbers; got {describe(x)}"
            raise TypeError(msg) from exc
    if not arr.dtype.isnative:
        arr = arr.astype(arr.dtype.newbyteorder("="))
    return arr


def as_real_array(
    x: ArrayLike,
    name: str,
    *,
    trailing: tuple[int, ...] = (),
    finite: bool = True,
) -> NDArray[np.floating[Any]]:
    r"""Convert ``x`` to a real floating array and check its trailing shape.

    Parameters
    ----------
    x
        The argument as the caller gave it: an array (of any ndarray subclass, any byte
        order, masked with nothing masked), a nested sequence or a scalar.
    name
        The argument's name, used in error messages.
    trailing
        The required trailing shape, for example ``(3,)`` for vectors or ``(3, 3)`` for
        matrices; any leading batch shape is accepted. A ``-1`` entry matches any size, and
        two ``-2`` entries must match each other (square matrices of any size).
    finite
        Refuse NaN and infinities.

    Returns
    -------
    numpy.ndarray
        A plain ``float64`` or ``float32`` array in native byte order (never a copy when
        none is needed).

    Raises
    ------
    TypeError
        If ``x`` is not real numeric data of a supported dtype.
    ValueError
        If the trailing shape is wrong, an entry is masked, or (with ``finite``) a value is
        not finite.
    """
    arr = x if type(x) is np.ndarray and x.dtype.isnative else _as_plain_array(x, name)
    kind = arr.dtype.kind
    if kind == "O" and not isinstance(x, np.ndarray):
        # numpy keeps integers beyond int64 in a list as Python objects: promote them as any
        # integer (an array of dtype object stays refused).
        arr = _promoted_numbers(arr, name)
        kind = arr.dtype.kind
    if kind in "iu":
        arr = arr.astype(np.float64)
    elif kind == "f":
        if arr.dtype not in _SUPPORTED_FLOATS:
            msg = (
                f"{name} must have dtype float64 or float32 (or an integer dtype); "
                f"got dtype {arr.dtype}"
            )
            raise TypeError(msg)
    elif kind == "c":
        msg = f"{name} must be real; got complex dtype {arr.dtype}"
        raise TypeError(msg)
    elif kind == "b":
        msg = f"{name} must be numeric; got boolean dtype"
        raise TypeError(msg)
    else:
        msg = f"{name} must be an array of real numbers; got {describe(x)}"
        raise TypeError(msg)

    _check_trailing(arr.shape, trailing, name)
    if finite and not np.isfinite(arr).all():
        where = first_false(np.isfinite(arr))
        msg = f"{name} must be finite; got {arr[where]}{at_index(where)}"
        raise ValueError(msg)
    return arr


def _promoted_numbers(arr: NDArray[Any], name: str) -> NDArray[Any]:
    """An object array of plain numbers (integers beyond int64 among them) as float64; any
    other object array unchanged (refused by the caller). An integer beyond float64's range
    is refused, by its order of magnitude."""
    entries = arr.ravel().tolist()
    if not entries or not set(map(type, entries)) <= _NUMBERS:
        return arr
    try:
        return np.array(entries, dtype=np.float64).reshape(arr.shape)
    except OverflowError:
        i = next(i for i, e in enumerate(entries) if isinstance(e, int) and abs(e) > 2**1024)
        where = np.unravel_index(i, arr.shape)
        msg = (
            f"{name} must have entries representable in float64 (up to about 1.8e308); got "
            f"{short(entries[i])}{at_index(where)}"
        )
        raise ValueError(msg) from None


def _check_trailing(shape: tuple[int, ...], trailing: tuple[int, ...], name: str) -> None:
    # The common case first, before any message is built: it is a fixed cost of every call.
    if not trailing or shape[len(shape) - len(trailing) :] == trailing:
        return
    want = "(..., " + ", ".join(_dim_name(d) for d in trailing) + ")"
    ok = len(shape) >= len(trailing)
    if ok:
        tail = shape[len(shape) - len(trailing) :]
        square: list[int] = []
        for got, need in zip(tail, trailing, strict=True):
            if need == -2:
                square.append(got)
            elif need not in (-1, got):
                ok = False
        if len(set(square)) > 1:
            ok = False
    if not ok:
        msg = f"{name} must have shape {want}; got shape {shape}"
        raise ValueError(msg)


def _dim_name(d: int) -> str:
    return {-1: "k", -2: "n"}.get(d, str(d))


def broadcast_batch(
    a: NDArray[Any], a_name: str, b: NDArray[Any], b_name: str, *, trailing: int
) -> tuple[int, ...]:
    """The broadcast of the leading (batch) shapes of two arrays with ``trailing`` core axes."""
    lead_a, lead_b = a.shape[: a.ndim - trailing], b.shape[: b.ndim - trailing]
    try:
        return np.broadcast_shapes(lead_a, lead_b)
    except ValueError:
        msg = (
            f"the leading shapes of {a_name} {a.shape} and {b_name} {b.shape} do not "
            f"broadcast against each other ({lead_a} against {lead_b}); pass one rotation "
            "for many vectors, many for one, or as many of each"
        )
        raise ValueError(msg) from None


def as_integer(
    value: Any,
    name: str,
    *,
    minimum: int,
    maximum: int | None = None,
    why: str = "",
) -> int:
    """Check an integer argument: a Python or numpy integer (not a bool) in range.

    ``why`` follows the message of a value above ``maximum``: the reason for the limit and
    what to do instead.
    """
    want = "a non-negative integer" if minimum == 0 else f"an integer >= {minimum}"
    if isinstance(value, (bool, np.bool_)):
        msg = f"{name} must be {want}; got {value!r}"
        raise TypeError(msg)
    try:
        number = operator.index(value)
    except TypeError as exc:
        msg = f"{name} must be {want}; got {describe(value)}"
        raise TypeError(msg) from exc
    if number < minimum:
        msg = f"{name} must be {want}; got {short(number)}"
        raise ValueError(msg)
    if maximum is not None and number > maximum:
        msg = f"{name} must be at most {maximum}; got {short(number)}{why}"
        raise ValueError(msg)
    return number


def as_terms(terms: Any, name: str = "terms", *, maximum: int | None = None, why: str = "") -> int:
    """Check a number of series terms: a non-negative Python or numpy integer."""
    return as_integer(terms, name, minimum=0, maximum=maximum, why=why)


def as_flag(value: Any, name: str) -> bool:
    """Check a flag: ``True`` or ``False`` (a Python or numpy boolean), nothing else."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    msg = f"{name} must be True or False; got {describe(value)}"
    raise TypeError(msg)


def as_choice(value: Any, name: str, choices: tuple[str, ...]) -> str:
    """Check a string argument that names one of ``choices``."""
    if not isinstance(value, str) or value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        msg = f"{name} must be one of {listed}; got {describe(value)}"
        raise ValueError(msg)
    return value


def as_tolerance(value: Any, name: str, *, maximum: float | None = None, why: str = "") -> float:
    """A tolerance that may be 0: a finite, non-negative real scalar (at most ``maximum``,
    if given; ``why`` follows the message of a larger one)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(
        value, (int, float, np.integer, np.floating)
    ):
        msg = f"{name} must be a non-negative real number; got {describe(value)}"
        raise TypeError(msg)
    try:
        tol = float(value)
    except OverflowError:
        msg = f"{name} must be a finite non-negative number; got {short(value)}"
        raise ValueError(msg) from None
    if not (np.isfinite(tol) and tol >= 0):
        msg = f"{name} must be a finite non-negative number; got {tol!r}"
        raise ValueError(msg)
    if maximum is not None and tol > maximum:
        msg = f"{name} must be at most {maximum}; got {tol!r}{why}"
        raise ValueError(msg)
    return tol


def as_positive(value: Any, name: str) -> float:
    """A real scalar > 0 (a 0-d array too): a tolerance or a unit of rounding that is not 0."""
    arr = as_real_array(value, name)
    if arr.ndim != 0:
        msg = f"{name} must be a scalar; got {describe(value)}"
        raise ValueError(msg)
    number = float(arr)
    if not number > 0:
        msg = f"{name} must be > 0; got {number!r}"
        raise ValueError(msg)
    return number


def check_output_size(size: int, what: str, remedy: str) -> None:
    """Refuse a result of more than ``MAX_OUTPUT_SIZE`` entries before it is allocated."""
    if size > MAX_OUTPUT_SIZE:
        msg = (
            f"{what} would have {size} entries, more than the limit of {MAX_OUTPUT_SIZE} "
            f"(2^26); {remedy}"
        )
        raise ValueError(msg)


def norm_overflow_message(
    name: str, index: Sequence[SupportsIndex] = (), *, where: str | None = None
) -> str:
    """The message for a rotation vector whose norm is above the largest ``float64``, at
    ``index`` (or at the location text ``where``)."""
    where = at_index(index) if where is None else where
    return (
        f"{name}'s norm overflows float64{where} (|{name}| > 1.8e308, the largest "
        "float64): its rotation angle is not representable"
    )
