"""Test-wide settings: under CI (the CI environment variable is set) the property tests draw their
examples deterministically unless a --hypothesis-seed is given (the fuzz job gives one), so that
whether a submission lands does not depend on a random draw; developers' runs keep exploring."""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)


def pytest_configure(config) -> None:
    if os.environ.get("CI") and config.getoption("hypothesis_seed", default=None) is None:
        settings.load_profile("ci")
