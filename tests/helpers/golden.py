"""Golden module hashes: the sha256 of every generated module of this repository's robots.

The robots are those of ``robot_specs/*.toml`` (generated with the repository as the
project root, as ``hatch-kinmodels generate robot_specs/<robot>.toml`` does) and the
example project's (its spec files and its inline DH robot, as its wheel build reads
them). ``tests/golden_modules.json`` records the hash of each module and the sympy
version it was made with; ``python -m tests.update_golden`` writes it again.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from hatch_kinmodels.pipeline.cache import sympy_version
from tests.helpers import REPO

GOLDEN = REPO / "tests" / "golden_modules.json"
UPDATE = "python -m tests.update_golden"
EXAMPLE = REPO / "example_project"


def golden_robots() -> dict[str, Any]:
    """Golden key -> RobotSpec: ``robot_specs/ur5.toml``, ``example_project/robot_specs/
    ur5_like.toml``, ``example_project/pyproject.toml:puma560`` (an inline robot)."""
    from hatch_kinmodels.options import read_toml
    from hatch_kinmodels.spec import load_hook_config, load_spec_file

    robots: dict[str, Any] = {}
    for path in sorted((REPO / "robot_specs").glob("*.toml")):
        robots[path.relative_to(REPO).as_posix()] = load_spec_file(path, root=REPO)
    pyproject = read_toml(EXAMPLE / "pyproject.toml", "pyproject.toml")
    table = pyproject["tool"]["hatch"]["build"]["hooks"]["kinmodels"]
    for spec in load_hook_config(table, EXAMPLE).robots:
        inline = spec.origin == "pyproject.toml"
        where = f"pyproject.toml:{spec.name}" if inline else spec.origin
        robots[f"{EXAMPLE.name}/{where}"] = spec
    return dict(sorted(robots.items()))


def generate_golden(jobs: int = 2) -> dict[str, str]:
    """Golden key -> sha256 of the module generated now (no cache)."""
    from hatch_kinmodels.pipeline.generate import generate_all

    robots = golden_robots()
    results = generate_all(list(robots.values()), cache=None, jobs=jobs)
    return {key: result.sha256 for key, result in zip(robots, results, strict=True)}


def mujoco_version() -> str:
    """The installed MuJoCo's version: an MJCF robot's module is what its compiler makes of
    the file, so the golden hashes of MJCF robots hold for this version."""
    from hatch_kinmodels.describe.base import distribution_version

    return distribution_version("mujoco")


def read_golden(path: Path = GOLDEN) -> dict[str, Any]:
    return json.loads(path.read_text(encoding="utf-8"))


def write_golden(modules: dict[str, str], path: Path = GOLDEN) -> None:
    from hatch_kinmodels import __version__

    data = {
        "comment": f"sha256 of each generated module; regenerate with `{UPDATE}`",
        "generator_version": __version__,
        "modules": dict(sorted(modules.items())),
        "sympy": sympy_version(),
        "mujoco": mujoco_version(),
    }
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")
