"""The test arms (:mod:`tests.controller.robots.arms`), each derived once per session."""

from __future__ import annotations

import pytest

from tests.controller.robots.arms import CASES, Derived, derived


@pytest.fixture(params=sorted(CASES), scope="session")
def arm(request) -> Derived:
    return derived(request.param)
