r"""How the library's functions run, apart from what they compute (private).

The public functions read as the mathematics of their chapters; what they share as programs
lives here: the floating-point error state they run under.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import ParamSpec, TypeVar

import numpy as np

__all__ = ["numpy_defaults"]

_P = ParamSpec("_P")
_T = TypeVar("_T")


def numpy_defaults(function: Callable[_P, _T]) -> Callable[_P, _T]:
    """Run ``function`` under numpy's default floating-point error handling, whatever the
    caller's ``numpy.errstate``.

    The library is written for the defaults (underflow ignored, the rest warned of, and every
    warning it could meet scoped where it arises): a caller's ``errstate(all="raise")`` must
    not turn the harmless underflow of a tiny angle's square into an error.
    """

    @functools.wraps(function)
    def under_defaults(*args: _P.args, **kwargs: _P.kwargs) -> _T:
        with np.errstate(over="warn", divide="warn", invalid="warn", under="ignore"):
            return function(*args, **kwargs)

    return under_defaults
