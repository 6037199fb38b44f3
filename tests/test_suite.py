"""The test suite itself: every test file is collected."""

from __future__ import annotations

from fnmatch import fnmatch

import pytest

from tests.helpers import REPO

TESTS = REPO / "tests"


def test_every_test_folder_is_collected(request: pytest.FixtureRequest) -> None:
    """No folder of a test file matches ``norecursedirs`` (pytest's default holds
    ``build``, which once skipped tests/build/ without a word)."""
    patterns = request.config.getini("norecursedirs")
    folders = sorted({path.parent for path in TESTS.rglob("test_*.py")})
    assert TESTS / "build" in folders
    for folder in folders:
        for part in folder.relative_to(REPO).parts:
            matched = [p for p in patterns if fnmatch(part, p)]
            assert not matched, f"{folder.relative_to(REPO)} is not collected: {matched}"
