"""Test-suite settings shared by every test module."""

from hypothesis import settings

# Property tests are seeded (the same examples on every run and on CI) and carry no per-example
# deadline: a busy 2-core machine must not turn a slow example into a failure.
settings.register_profile("pipescan", derandomize=True, deadline=None)
settings.load_profile("pipescan")
