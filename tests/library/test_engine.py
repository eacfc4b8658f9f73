"""The engine's scopes: a call skips its error-state scope only when the caller's state is
numpy's default, and takes it otherwise, so the caller's errstate never changes a result."""

from __future__ import annotations

import numpy as np
import pytest

from rodrigues import _engine, exp, log


def test_the_probe_tells_the_default_state_from_any_other() -> None:
    probe = _engine._error_state_probe()
    assert probe()
    with np.errstate(under="raise"):
        assert not probe()
    with np.errstate(all="ignore"):
        assert not probe()
    assert probe()


def test_a_probe_made_under_another_state_never_skips_the_scope() -> None:
    with np.errstate(all="raise"):
        probe = _engine._error_state_probe()
        assert not probe()
    assert not probe()


@pytest.mark.parametrize("n", [1, 10, 300, 5000])
@pytest.mark.parametrize("state", ["raise", "warn", "call"])
def test_tiny_angles_under_any_error_state_give_the_default_bits(n: int, state: str) -> None:
    # squares of these components underflow: harmless under numpy's defaults, an error or a
    # call of the handler under the caller's state unless the engine scopes it
    w = np.full((n, 3), 1e-200)
    w[::2] = 5e-324
    want_exp, want_log = exp(w), log(exp(w))
    calls: list[str] = []
    with np.errstate(all=state, call=lambda kind, flag: calls.append(kind)):  # type: ignore[call-overload]
        got_exp, got_log = exp(w), log(exp(w))
    assert not calls
    assert np.array_equal(got_exp.view(np.uint64), want_exp.view(np.uint64))
    assert np.array_equal(got_log.view(np.uint64), want_log.view(np.uint64))
