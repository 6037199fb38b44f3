"""Fixtures every test shares.

- ``kinmodels_env`` (autouse): no ``HATCH_KINMODELS_*`` variable of the caller's shell
  reaches a test (``HATCH_KINMODELS_DEBUG=1`` would turn one-line errors into
  tracebacks); every test, and every subprocess it starts, uses one module cache for
  the whole session in a temporary folder (never the user's cache; a robot generated
  by one test is served to the next) and one worker process
  (``HATCH_KINMODELS_JOBS=1``): a test of the parallel path asks for more itself.
- ``fresh_cache``: an empty cache folder of the test's own, set as
  ``HATCH_KINMODELS_CACHE_DIR``, for tests that check what is generated or stored.
- ``run_cli``: ``hatch_kinmodels.cli.main(argv)`` in this process, in a working folder
  and environment of the test's choosing (see ``tests.helpers.cli``).

The suite runs on every core (pytest-xdist, ``-n auto --dist loadgroup`` in pyproject.toml):
the workers share the module cache (its entries are written by atomic renames), and every
real build (marker ``wheel``) runs first, in one group on one worker, so their session fixtures
(the wheelhouse, the numpy-only venv, the builds of the demo projects) are made once while
the other worker runs the rest; the tests of any other file also go to one worker together,
so that the file's module fixtures are made once. Every test of the markers ``wheel``,
``compiler`` and ``seeds`` is also marked ``slow``: the inner loop is ``-m "not slow"``.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.helpers.cli import CliResult, RunCli

SLOW_MARKERS = ("wheel", "compiler", "seeds")
"""Every test of these markers is also ``slow``, the inner loop's one deselection."""
BUILD_GROUP = "wheel"
"""The xdist group of the real builds: one worker runs them all, making their fixtures once."""
ENV_PREFIX = "HATCH_KINMODELS_"
CACHE_ENV = "HATCH_KINMODELS_CACHE_DIR"
JOBS_ENV = "HATCH_KINMODELS_JOBS"


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if any(item.get_closest_marker(name) for name in SLOW_MARKERS):
            item.add_marker(pytest.mark.slow)
        if item.get_closest_marker("wheel"):
            item.add_marker(pytest.mark.xdist_group(BUILD_GROUP))
        elif not item.get_closest_marker("xdist_group"):
            # a test file's tests on one worker: its module fixtures (compiled modules,
            # derivations) are made once, not once per worker (inner loop 167 -> 122 s)
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
    # the real builds first: xdist hands out groups in this order, so their worker starts
    # at once and the other runs everything else meanwhile (last, they ran alone at the end)
    items.sort(key=lambda item: item.get_closest_marker("wheel") is None)


@pytest.fixture(scope="session")
def session_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The module cache folder shared by the whole session, its xdist workers too."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        folder = tmp_path_factory.getbasetemp().parent / "kinmodels-cache"
        folder.mkdir(exist_ok=True)
        return folder
    return tmp_path_factory.mktemp("kinmodels-cache")


@pytest.fixture(autouse=True)
def kinmodels_env(monkeypatch: pytest.MonkeyPatch, session_cache: Path) -> None:
    for name in list(os.environ):
        if name.startswith(ENV_PREFIX):
            monkeypatch.delenv(name)
    monkeypatch.setenv(CACHE_ENV, str(session_cache))
    monkeypatch.setenv(JOBS_ENV, "1")


@pytest.fixture
def fresh_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty cache folder of this test's own (``HATCH_KINMODELS_CACHE_DIR``)."""
    folder = tmp_path / "fresh-cache"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    return folder


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> RunCli:
    """``run_cli(*argv, cwd=None, env=None)``: the command line in this process.

    ``cwd`` is the working folder and ``env`` extra environment variables, both for
    this call only. argparse's own exits (``--help``, ``--version``) count as the exit
    status they carry.
    """
    from hatch_kinmodels.cli import main

    def run(*argv: str, cwd: Path | None = None, env: dict[str, str] | None = None) -> CliResult:
        capsys.readouterr()  # what the test printed before is not this command's
        with monkeypatch.context() as patch:
            if cwd is not None:
                patch.chdir(cwd)
            for name, value in (env or {}).items():
                patch.setenv(name, value)
            try:
                status = main([str(a) for a in argv])
            except SystemExit as exc:
                status = 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 1
            out, err = capsys.readouterr()
        return CliResult(status, out, err)

    return run
