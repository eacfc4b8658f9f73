"""A call of exp or log made while another runs on the same thread gets its own right answer.

A signal handler, a trace or profile hook, a gc callback or a ``__del__`` can run library code
in the middle of a batched call, on the same thread. Each call must then compute with buffers
no other live call writes: every result, the outer call's and the nested calls', is held bit
for bit to the same call made alone. The nested calls use inputs of the outer call's batch
size, so that a scratch kept for that size would be shared if it were handed to both.
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from collections.abc import Callable
from types import FrameType
from typing import Any

import numpy as np
import pytest

from rodrigues import exp, log

Array = np.ndarray[Any, Any]


def same_bits(a: Array, b: Array) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a.view(np.uint64), b.view(np.uint64)))


def vectors(n: int, seed: int) -> Array:
    rng = np.random.default_rng(seed)
    w = rng.normal(size=(n, 3))
    # angles over (0, pi], half turns and small angles included, so that log's branches run
    w *= (rng.uniform(0.0, np.pi, size=n) / np.linalg.norm(w, axis=1))[:, None]
    w[::7] *= np.pi / np.linalg.norm(w[::7], axis=1)[:, None]
    w[3::7] *= 1e-9
    return w


# (function, outer input, nested input): the same batch size, small enough for any per-size
# scratch a function might keep, and large enough for log's branches to gather rows.
CASES: dict[str, tuple[Callable[[Array], Array], Array, Array]] = {
    "exp": (exp, vectors(200, 1), vectors(200, 2)),
    "log": (log, exp(vectors(200, 3)), exp(vectors(200, 4))),
    "log-large": (log, exp(vectors(1500, 5)), exp(vectors(1500, 6))),
}


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("hook", ["settrace", "setprofile"])
def test_a_hook_calling_the_function_mid_call(case: str, hook: str) -> None:
    function, outer, inner = CASES[case]
    want_outer, want_inner = function(outer), function(inner)
    nested: list[Array] = []

    seen = 0
    # a profile hook sees only calls and returns, a trace hook every line
    every = 3 if hook == "settrace" else 1

    def reenter(frame: FrameType) -> None:
        nonlocal seen
        if frame.f_globals.get("__name__", "").startswith("rodrigues") and len(nested) < 60:
            seen += 1
            if seen % every == 0:
                nested.append(function(inner))

    def tracer(frame: FrameType, event: str, arg: object) -> Any:
        # Every line of library code is a point where the outer call is interrupted.
        if event == "line":
            reenter(frame)
        return tracer

    def profiler(frame: FrameType, event: str, arg: object) -> None:
        if event in ("call", "return"):
            reenter(frame)

    install = sys.settrace if hook == "settrace" else sys.setprofile
    # The hook in place before (a coverage tracer, a debugger) is put back afterwards.
    previous = sys.gettrace() if hook == "settrace" else sys.getprofile()
    install(tracer if hook == "settrace" else profiler)  # type: ignore[operator]
    try:
        got = function(outer)
    finally:
        install(previous)
    assert len(nested) >= 5, "the hook never re-entered the library"
    assert same_bits(got, want_outer)
    assert all(same_bits(v, want_inner) for v in nested)


def timed(function: Callable[[Any], Any], argument: Any) -> float:
    """The wall time of one call, in seconds."""
    start = time.perf_counter()
    function(argument)
    return time.perf_counter() - start


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs signal.setitimer")
@pytest.mark.parametrize("case", sorted(CASES))
def test_a_signal_handler_calling_the_function_mid_call(case: str) -> None:
    function, outer, inner = CASES[case]
    want_outer, want_inner = function(outer), function(inner)
    # The span of a warm call (the first call of a size also makes its scratch, several times
    # slower, and alarms timed by it would fire too rarely).
    span = min(timed(function, outer) for _ in range(3))
    # One-shot alarms at random moments within a call, re-armed by the handler once it is
    # done, so that the handler never starves the calls it interrupts.
    rng = np.random.default_rng(0)
    wrong_inner = handled = 0
    running = True

    def arm() -> None:
        # (not once the loop is over: a handler run late must not re-arm a timer that would
        # then fire under the default action, which ends the process)
        if running:
            signal.setitimer(signal.ITIMER_REAL, float(rng.uniform(1e-5, 1e-5 + span)))

    def handler(signum: int, frame: FrameType | None) -> None:
        nonlocal wrong_inner, handled
        handled += 1
        try:
            wrong_inner += not same_bits(function(inner), want_inner)
        except ValueError:
            wrong_inner += 1
        arm()

    previous = signal.signal(signal.SIGALRM, handler)
    arm()
    wrong_outer = 0
    try:
        for _ in range(400 if case != "log-large" else 60):
            try:
                wrong_outer += not same_bits(function(outer), want_outer)
            except ValueError:
                wrong_outer += 1
    finally:
        running = False
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
    assert handled >= 20, f"the timer hardly fired ({handled} times)"
    assert (wrong_outer, wrong_inner) == (0, 0)


@pytest.mark.parametrize("case", sorted(CASES))
def test_first_calls_on_new_threads_have_the_main_threads_bits(case: str) -> None:
    # Scratch and constants are kept per thread: a thread's first call builds its own, and
    # threads running at once never share them. Each thread's results (its first call
    # included, and a single matrix or vector) are held to the main thread's, bit for bit.
    function, outer, inner = CASES[case]
    inputs = [outer, inner, outer[0], *[outer] * 5]
    want = [function(x) for x in inputs]
    results: list[list[Array] | BaseException] = []

    def work() -> None:
        try:
            results.append([function(x) for x in inputs])
        except BaseException as error:  # noqa: BLE001 - handed to the main thread
            results.append(error)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(results) == 4
    for got in results:
        assert not isinstance(got, BaseException), repr(got)
        assert all(same_bits(g, w) for g, w in zip(got, want, strict=True))
