"""Shared test settings: one hypothesis profile for the whole suite.

Modest example counts and no per-example deadline (the machine is shared, and timing is
measured by the benchmark scripts, never by the tests).
"""

from __future__ import annotations

from hypothesis import HealthCheck, settings

settings.register_profile(
    "rodrigues",
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("rodrigues")
