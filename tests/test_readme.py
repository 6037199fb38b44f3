"""The README's examples are ones the tests run.

Every ``$ hatch-kinmodels ...`` line of the README's console blocks runs (through
``hatch_kinmodels.cli.main``, in this process; tests/cli/test_cli.py starts the real
console script) in a copy of the example project, and the output lines shown under it
must appear, in order, in what it prints (``...`` stands for lines left out). An
``error:`` line shown means the command must exit with status 1. The quick-start
commands must be the scripts that CI runs.
"""

from __future__ import annotations

import re
import shlex
import shutil
import sys
from pathlib import Path

import pytest

from tests.helpers import REPO
from tests.helpers.cli import RunCli

ROOT = REPO
README = (ROOT / "README.md").read_text(encoding="utf-8")


def console_blocks(text: str) -> list[list[str]]:
    return [block.splitlines() for block in re.findall(r"```console\n(.*?)```", text, re.S)]


def examples() -> list[tuple[str, list[str]]]:
    """(command, expected output lines) for every ``$ hatch-kinmodels`` line."""
    out: list[tuple[str, list[str]]] = []
    for block in console_blocks(README):
        current: list[str] | None = None  # a command's output ends with its block
        for line in block:
            if line.startswith("$ "):
                out.append((line[2:], []))
                current = out[-1][1]
            elif current is not None:
                current.append(line)
    return [(cmd, lines) for cmd, lines in out if cmd.startswith("hatch-kinmodels ")]


def test_readme_has_examples() -> None:
    commands = [cmd.split()[1] for cmd, _ in examples()]
    for verb in ("show", "tree", "generate", "check"):
        assert verb in commands


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("readme")
    shutil.copytree(
        ROOT / "example_project",
        folder / "example_project",
        ignore=shutil.ignore_patterns("build", "dist", "*.egg-info", "__pycache__", "models"),
    )
    return folder


@pytest.mark.parametrize(("command", "expected"), examples(), ids=lambda v: str(v)[:60])
def test_readme_example(
    command: str, expected: list[str], workspace: Path, run_cli: RunCli
) -> None:
    result = run_cli(*shlex.split(command)[1:], cwd=workspace)
    failing = any(line.startswith("error:") for line in expected)
    assert result.status == (1 if failing else 0), result.stderr
    if failing:
        assert result.error_line() in expected
    printed = result.lines
    position = 0
    for line in expected:
        if line == "...":
            continue
        assert line in printed[position:], (line, printed)
        position = printed.index(line, position) + 1


def test_quick_start_is_what_ci_runs() -> None:
    quick = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    commands = [line for block in console_blocks(quick) for line in block if line.strip()]
    assert commands == ["bash scripts/example.sh", "bash scripts/test.sh"]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "bash scripts/example.sh" in ci and "bash scripts/test.sh" in ci
    test_script = (ROOT / "scripts" / "test.sh").read_text(encoding="utf-8").strip()
    assert test_script.splitlines()[-1] == 'python -m pytest "$@"'


def _section(title: str) -> str:
    return README.split(f"## {title}", 1)[1].split("\n## ", 1)[0]


def test_toml_examples_are_the_example_projects_files() -> None:
    """Each TOML block of "Using the build hook" stands, line for line, in an example file."""
    blocks = re.findall(r"```toml\n(.*?)```", _section("Using the build hook"), re.S)
    assert len(blocks) >= 3
    project = ROOT / "example_project"
    files = [project / "pyproject.toml", *sorted((project / "robot_specs").glob("*.toml"))]
    texts = [f.read_text(encoding="utf-8") for f in files]
    for block in blocks:
        assert any(block in text for text in texts), block


def test_python_example_runs(
    tmp_path: Path, run_cli: RunCli, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The README's Python example, on the example project's ur5_like model."""
    block = re.findall(r"```python\n(.*?)```", _section("Using the build hook"), re.S)[0]
    package = tmp_path / "kinmodels_example" / "models"
    spec = ROOT / "example_project" / "robot_specs" / "ur5_like.toml"
    result = run_cli("generate", "--output", package, spec)
    assert result.status == 0, result.stderr
    (package.parent / "__init__.py").write_text("")
    (package / "__init__.py").write_text("")
    check = (
        "import numpy as np\n"
        "q = np.random.default_rng(3).uniform(-1, 1, 6)\n"
        f"{block}"
        "assert T.shape == (4, 4) and J.shape == (6, 6) and tau_g.shape == (6,)\n"
        # a payload at the tool origin adds -load * Jv^T g to the holding torques
        "extra = tau_g - ur5_like.gravity(q)\n"
        "want = -1.5 * J[:3].T @ np.array(ur5_like.GRAVITY)\n"
        "assert np.allclose(extra, want, atol=1e-12), (extra, want)\n"
        "assert min(np.abs(s - q).max() for s in solutions) < 1e-8, solutions\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        namespace: dict[str, object] = {}
        exec(compile(check, "README.md", "exec"), namespace)
        assert namespace["ur5_like"].__file__ == str(package / "ur5_like.py")
    finally:  # the package is this test's own: forget it
        for name in [m for m in sys.modules if m.split(".")[0] == "kinmodels_example"]:
            del sys.modules[name]
