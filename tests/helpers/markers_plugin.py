"""A pytest plugin for ``tests/test_suite.py``: prints each collected test with its markers
(``-p tests.helpers.markers_plugin``), after tests/conftest.py has added its own."""

from __future__ import annotations

import pytest


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        markers = sorted({m.name for m in item.iter_markers()})
        print(f"KM-MARKERS {item.nodeid} {' '.join(markers)}")
