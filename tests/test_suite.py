"""The test suite itself: every test file is collected; the README says how to run it."""

from __future__ import annotations

from fnmatch import fnmatch

import pytest

from tests.helpers import REPO

TESTS = REPO / "tests"
INNER = "not slow"
"""The README's inner loop: every test but real builds, extra compiles and extra seeds."""
SLOW = "wheel or compiler or seeds"
"""What ``slow`` stands for (tests/conftest.py marks them)."""


def test_every_test_folder_is_collected(request: pytest.FixtureRequest) -> None:
    """No folder of a test file matches ``norecursedirs``: pytest's default, which holds
    ``build`` and ``dist`` (a tests/build/ folder was once skipped without a word)."""
    patterns = request.config.getini("norecursedirs")
    assert "build" in patterns  # the default list: pyproject.toml does not work around it
    folders = sorted({path.parent for path in TESTS.rglob("test_*.py")})
    assert TESTS / "hatch" in folders
    for folder in folders:
        for part in folder.relative_to(REPO).parts:
            matched = [p for p in patterns if fnmatch(part, p)]
            assert not matched, f"{folder.relative_to(REPO)} is not collected: {matched}"


def test_no_source_folder_is_named_like_build_output() -> None:
    """No folder of the package or the tests is named ``build`` or ``dist``: tools (pytest,
    the standard .gitignore, linters) treat such folders as output."""
    for top in (REPO / "hatch_kinmodels", TESTS):
        named = [p for p in top.rglob("*") if p.is_dir() and p.name in {"build", "dist"}]
        assert not named, named


def _readme_tests_section() -> str:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    return text.split("\n## Tests\n", 1)[1].split("\n## ", 1)[0]


def test_readme_inner_loop_is_a_marker_pytest_knows(request: pytest.FixtureRequest) -> None:
    """The README's inner loop deselects a declared marker; CI deselects nothing."""
    section = _readme_tests_section()
    assert f'bash scripts/test.sh -m "{INNER}"' in section
    assert f'.venv/bin/python -m pytest -m "{INNER}"' in section
    markers = [line.split(":")[0] for line in request.config.getini("markers")]
    assert {"wheel", "compiler", "seeds", "slow"} <= set(markers)
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    runs = [line.split("#")[0].strip() for line in ci if line.startswith("bash scripts/test.sh")]
    assert runs == ['bash scripts/test.sh --junitxml "$report"']  # every test, all markers


def _markers(*files: str) -> dict[str, set[str]]:
    """Test id -> its markers, as one ``--collect-only`` of ``files`` sees them (after
    tests/conftest.py marks the slow ones)."""
    import subprocess
    import sys

    plugin = "tests.helpers.markers_plugin"
    command = [sys.executable, "-m", "pytest", "--collect-only", "-q", "-n", "0", "-p", plugin]
    out = subprocess.run([*command, *files], cwd=REPO, capture_output=True, text=True, check=True)
    tests = [line.split(" ", 2)[1:] for line in out.stdout.splitlines() if line.startswith("KM-")]
    return {test[0]: set(test[1].split()) if len(test) > 1 else set() for test in tests}


def test_slow_is_every_test_of_the_three_markers() -> None:
    """``-m "not slow"`` deselects exactly the real builds, extra compiles and extra seeds."""
    files = ["tests/hatch/test_wheels.py", "tests/emit/test_c.py", "tests/test_same_bytes.py"]
    markers = _markers(*files)
    slow = {test for test, names in markers.items() if "slow" in names}
    assert slow == {test for test, names in markers.items() if names & set(SLOW.split(" or "))}
    assert any("test_wheels" in n for n in slow) and any("test_c.py" in n for n in slow)
    assert len(markers) > len(slow) > 0  # the inner loop keeps the rest


def test_the_real_builds_run_in_one_xdist_group() -> None:
    """Their session fixtures (wheelhouse, venv, builds) are made once, on one worker."""
    options = _read_pyproject()["tool"]["pytest"]["ini_options"]["addopts"]
    assert options[-4:] == ["-n", "auto", "--dist", "loadgroup"]


def _read_pyproject() -> dict:
    from hatch_kinmodels.options import read_toml

    return read_toml(REPO / "pyproject.toml", "pyproject.toml")


def test_readme_names_the_golden_update_command() -> None:
    from tests.helpers.golden import UPDATE

    assert f"`{UPDATE}`" in _readme_tests_section()


@pytest.mark.parametrize("name", ["sympy", "mujoco"])
def test_the_test_extra_pins_the_versions_of_the_golden_modules(name: str) -> None:
    """The golden test skips under another sympy or MuJoCo: the test extra pins the
    recorded ones, so CI (which installs the test extra) always runs it."""
    from hatch_kinmodels.options import read_toml
    from tests.helpers.golden import read_golden

    extra = read_toml(REPO / "pyproject.toml", "pyproject.toml")["project"]
    pins = [r for r in extra["optional-dependencies"]["test"] if r.startswith(name)]
    assert pins == [f"{name}=={read_golden()[name]}"]


def test_no_test_module_imports_another() -> None:
    """Shared fixtures live in conftest.py and helpers in tests/helpers: a test module is
    never a library of another (its fixtures would run twice, its tests be re-collected).
    Lines of scripts run in subprocesses are read too."""
    import re

    pattern = re.compile(r"\b(?:from|import) tests(?:\.\w+)*\.test_\w+")
    for path in sorted(TESTS.rglob("*.py")):
        found = pattern.findall(path.read_text(encoding="utf-8"))
        assert not found, f"{path.relative_to(REPO)}: {found}"


def test_a_missing_reference_fails_under_ci_and_skips_elsewhere(monkeypatch) -> None:
    from tests.helpers import require

    monkeypatch.setenv("CI", "1")
    with pytest.raises(ModuleNotFoundError):
        require("no_such_reference_module")
    monkeypatch.delenv("CI")
    with pytest.raises(pytest.skip.Exception):
        require("no_such_reference_module")
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert 'export CI="${CI:-1}"' in ci  # .ci/run sets it
    assert ".venv/bin/ruff check ." in ci and ".venv/bin/ruff format --check ." in ci


def test_references_are_imported_through_require() -> None:
    """A reference is imported with tests.helpers.require (strict under CI), never with
    pytest.importorskip, which would skip a suite in CI without a word."""
    for path in sorted(TESTS.rglob("*.py")):
        if path == TESTS / "helpers" / "__init__.py":
            continue
        text = path.read_text(encoding="utf-8")
        needle = "pytest.importor" + "skip("  # not this file's own text
        assert needle not in text, f"{path.relative_to(REPO)} uses importorskip"
