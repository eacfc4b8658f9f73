r"""How the library's batched functions run, apart from what they compute (private).

The public functions read as the mathematics of their chapters; what they share as programs
lives here:

- [`batched`][]: the one block loop of `exp` and `log`. A batch is cut into blocks of one
  size, the last block ending at the batch's end and overlapping the one before rather than
  being shorter, so every block fills the same scratch; a row gets the same operations,
  hence the same bits, in any block and alone. ``float32`` blocks are
  widened to ``float64`` one at a time (the result is rounded once, on the way into the
  output).
- The scopes a kernel runs in: numpy's floating-point error state (the library is written
  for numpy's defaults, whatever the caller's ``errstate``) and, optionally, numpy's buffer
  size.
- Scratch: a kernel names its buffers in a small class (attributes, not positions). The
  scratch of the last call is kept on the thread for the next call with blocks of the same
  size, taken out of its slot for the length of a call, so that a call re-entering meanwhile
  (a signal handler, a trace hook, a ``__del__``) builds its own. (Kept because a fresh
  scratch costs more than it should: building its views costs about as much as a third of
  a small batch's arithmetic, and a large one freed with the output can make the allocator
  hand its pages back to the system, so that the next call pays a page fault for each. A
  scratch has at most 4096 rows: at most about 1.3 MB kept per function and thread.)
- Branches: [`Rows`][] are the rows of a block that a branch of a kernel needs, so that
  the branch is written once whether it runs on those rows gathered or, in small blocks
  where a ufunc call costs more than its arithmetic, on every row with the rest discarded.
- Messages: a kernel raises [`RowError`][] with the row of its block and the message;
  the loop turns that row into `` at index (i, j)`` of the argument as given, so the input
  never travels down into kernels to word an error.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from typing import Any, ParamSpec, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from rodrigues._validation import at_index

__all__ = ["RowError", "Rows", "Scratch", "batched", "defaults_scope", "numpy_defaults"]

_A = TypeVar("_A", bound=np.generic)
_P = ParamSpec("_P")
_T = TypeVar("_T")

# numpy's default floating-point error handling, which the library is written for.
_DEFAULTS = {"over": "warn", "divide": "warn", "invalid": "warn", "under": "ignore"}


def _error_state_probe() -> Callable[[], bool]:
    """A cheap test that the caller's error state is the one numpy starts with.

    numpy 2 keeps its error state in a context variable whose value at start-up is one
    object: while the caller has not changed it, that object is still there, and a call can
    skip entering (and leaving) a scope of its own, which costs as much as a tenth of a small
    batch's arithmetic. Where that variable is not found, or the state at import is not the
    default, the probe says no and every call takes the scope.
    """
    try:
        from numpy._core import _ufunc_config  # noqa: PLC0415

        state = getattr(_ufunc_config, "_extobj_contextvar")  # noqa: B009
    except (ImportError, AttributeError):  # pragma: no cover - other numpy versions
        return lambda: False
    at_import = state.get()
    if {k: v for k, v in np.geterr().items() if k in _DEFAULTS} != _DEFAULTS:
        return lambda: False
    return lambda: state.get() is at_import


caller_has_defaults = _error_state_probe()


def defaults_scope() -> AbstractContextManager[object]:
    """numpy's default error handling for the length of a ``with``: nothing if the caller
    already has it (see `_error_state_probe`), else an ``errstate``."""
    if caller_has_defaults():
        return nullcontext()
    return np.errstate(**_DEFAULTS)  # type: ignore[arg-type]


def numpy_defaults(function: Callable[_P, _T]) -> Callable[_P, _T]:
    """Run ``function`` under numpy's default floating-point error handling, whatever the
    caller's ``numpy.errstate``.

    The library is written for the defaults (underflow ignored, the rest warned of, and every
    warning it could meet scoped where it arises): a caller's ``errstate(all="raise")`` must
    not turn the harmless underflow of a tiny angle's square into an error.
    """

    @functools.wraps(function)
    def under_defaults(*args: _P.args, **kwargs: _P.kwargs) -> _T:
        with defaults_scope():
            return function(*args, **kwargs)

    return under_defaults


class RowError(Exception):
    """Raised by a kernel for a bad row of its block; [`batched`][] turns it into a
    ``ValueError`` whose message locates the row in the argument as given.

    ``message`` holds ``{where}`` where the location goes; ``within`` is the index inside the
    row (a component), if the location should name one.
    """

    def __init__(self, row: int, message: str, within: tuple[int, ...] = ()) -> None:
        super().__init__(message)
        self.row, self.message, self.within = row, message, within


class Rows:
    """The rows of a block (its last axis) where ``mask`` holds, for a branch of a kernel.

    ``dense``: the branch runs on every row and only the masked rows of its results are
    kept (`take` is the array itself, `put` a masked copy); else the rows are gathered
    (`take` copies them, `put` scatters the results back). ``rows`` and ``valid`` tell the
    branch which of its columns are which rows: the gathered row numbers (None when dense),
    and the mask when dense (None when gathered).
    """

    __slots__ = ("mask", "rows", "valid")

    def __init__(self, mask: NDArray[np.bool_], *, dense: bool) -> None:
        self.mask = mask
        self.rows = None if dense else mask.nonzero()[0]
        self.valid = mask if dense else None

    def take(self, x: NDArray[_A]) -> NDArray[_A]:
        """The branch's columns of ``x``, an array whose last axis is the block's rows."""
        return x if self.rows is None else x.take(self.rows, axis=-1)

    def put(self, out: NDArray[Any], values: NDArray[Any]) -> None:
        """Write the branch's results ``values`` (columns as `take` gave them) into ``out``."""
        if self.rows is None:
            np.copyto(out, values, where=self.mask, casting="same_kind")
        else:
            out[..., self.rows] = values


class Scratch(Protocol):
    """A kernel's buffers for blocks of ``m`` rows, as named attributes."""

    m: int

    def fits(self, m: int) -> bool:
        """Whether this scratch serves blocks of m rows (as the kernel runs now)."""


_S = TypeVar("_S", bound=Scratch)
_kept = threading.local()


def _scratch(kind: type[_S], m: int, staged: int) -> tuple[_S, NDArray[np.float64] | None]:
    """A scratch of ``kind`` for blocks of m rows, and (if ``staged``) ``staged`` rows of m
    for the results: the ones kept on this thread if they fit, taken out of their slot, or
    new ones."""
    # One dict.pop: no signal handler or hook can run between the look and the taking, so a
    # call that re-enters while this one runs finds the slot empty and builds its own.
    scratch, rows = _kept.__dict__.pop(kind.__qualname__, (None, None))
    if scratch is None or not scratch.fits(m):
        scratch = kind(m)  # type: ignore[call-arg]
    if not staged:
        rows = None
    elif rows is None or rows.shape != (staged, m):
        rows = np.empty((staged, m))
    return scratch, rows


def _give_back(kind: type[_S], scratch: _S, rows: NDArray[np.float64] | None) -> None:
    """Keep the scratch for the next call on this thread, once its call is done."""
    setattr(_kept, kind.__qualname__, (scratch, rows))


_Kernel = Callable[[NDArray[np.float64], _S, NDArray[Any]], None]


def batched(
    kernel: _Kernel[_S],
    x: NDArray[np.floating[Any]],
    *,
    name: str,
    trailing: int,
    width: int,
    scratch: type[_S],
    block: int,
    stage_above: int | None = None,
    bufsize: int | None = None,
    quiet: bool = False,
) -> NDArray[np.floating[Any]]:
    r"""Apply ``kernel`` to the rows of ``x`` (validated, shape ``(..., *trailing_shape)``,
    ``trailing`` trailing axes), block by block; the result has ``width`` numbers a row.

    ``kernel(rows, s, dest)`` gets an (m, ...) ``float64`` block, its scratch ``s`` and the
    (width, m) destination of its results: a transposed view of the output, or, for a batch
    of more than ``stage_above`` rows, contiguous rows copied over after the kernel (strided
    writes in each of a kernel's last ufuncs cost more than one copy in large blocks). It
    raises [`RowError`][] for a bad row, turned here into a ``ValueError`` that locates it in
    the argument. Blocks have at most ``block`` rows; the scratch is kept on the thread for
    the next call with blocks of that size. With ``bufsize``, numpy's buffer size is set to
    it for blocks of at least that many rows (ufuncs that widen their operands buffer them,
    up to the buffer size in elements each: smaller buffers keep those copies small beside a
    large block's scratch). The kernels run under numpy's default error handling, or with every
    floating-point error ignored if ``quiet``.
    """
    lead = x.shape[: x.ndim - trailing]
    flat = x.reshape(-1, *x.shape[x.ndim - trailing :])
    n = flat.shape[0]
    out = np.empty((n, width), dtype=x.dtype)
    # As many blocks as blocks of `block` rows take, all of one size: the last one then
    # overlaps the one before by fewer rows than there are blocks.
    count = max(1, -(-n // block))
    m = max(1, -(-n // count))
    stage = stage_above is not None and n > stage_above
    s, staged = _scratch(scratch, m, width if stage else 0)
    with np.errstate(all="ignore") if quiet else defaults_scope():
        # (Set inside the error-state scope, which since numpy 2 also scopes the buffer size.)
        previous = np.setbufsize(bufsize) if bufsize is not None and m >= bufsize else None
        try:
            for first in range(0, n, m):
                # The last block ends at n, overlapping the one before rather than being
                # shorter: every block fills the scratch.
                start = min(first, n - m)
                part = flat[start : start + m]
                # A no-op for float64 (no copy); float32 blocks are widened one at a time.
                rows = part.astype(np.float64, copy=False)
                dest = out[start : start + m].T
                try:
                    kernel(rows, s, dest if staged is None else staged)
                except RowError as error:
                    index = (*np.unravel_index(start + error.row, lead), *error.within)
                    where = at_index(index) if lead or error.within else ""
                    raise ValueError(error.message.format(where=where)) from None
                if staged is not None:
                    np.copyto(dest, staged)
        finally:
            if previous is not None:
                np.setbufsize(previous)
    _give_back(scratch, s, staged)
    return out.reshape((*lead, width))
