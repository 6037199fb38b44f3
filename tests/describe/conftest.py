"""Fixtures of the description loaders' tests."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from tests import helpers


@pytest.fixture
def write(tmp_path: Path) -> Callable[..., Path]:
    """``write(data, name="robot.urdf")``: a file in the test's folder (text or bytes)."""
    return lambda data, name="robot.urdf": helpers.write(tmp_path / name, data)
