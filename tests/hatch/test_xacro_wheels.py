"""A real pip build of a downstream package with xacro robots and a ``packages`` table.

The project holds the UR-style package (mapped in the hook table) and the published KUKA
KR6 R700 (copied from tests/data/xacro at test time; one package mapped in its spec, one in
the hook table). pip builds it in an isolated environment, which has xacro only through the
hook's ``dependencies()`` (the plugin does not depend on it); the sdist of the project
builds the same models byte for byte (with ``--no-build-isolation``: the sdist's contents
are what it checks); the models equal Pinocchio's on the ``xacro``
command line's expansion of the same files.
"""

from __future__ import annotations

import os
import tarfile
import zipfile
from pathlib import Path

import pytest

from tests.helpers.robots import import_source
from tests.helpers.wheels import (
    PY,
    finish,
    kinmodels_lines,
    pip_wheel_cmd,
    run,
    start,
)
from tests.helpers.xacro_files import (
    UR_PACKAGE,
    assert_matches_pinocchio,
    write_xacro_project,
    xacro_command,
)

pytestmark = pytest.mark.wheel

MODELS = "xacro_robots/models/"


@pytest.fixture(scope="session")
def xacro_build_env(wheelhouse: Path, build_env: dict[str, str]) -> dict[str, str]:
    """The offline build environment, its wheelhouse also holding xacro and PyYAML."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run([PY, "-m", "pip", "download", "-q", "-d", wheelhouse, "xacro>=2.1,<2.2", "PyYAML"], env)
    return build_env


@pytest.fixture(scope="session")
def xacro_built(xacro_build_env: dict[str, str], tmp_path_factory) -> dict:
    root = tmp_path_factory.mktemp("xacro-built")
    project = write_xacro_project(root / "proj", kuka=True)
    sdist_cmd = [PY, "-m", "build", "--sdist", "--no-isolation", "--outdir", root / "sdist"]
    jobs = [
        start(pip_wheel_cmd(project, root / "wheel"), xacro_build_env),
        start([*sdist_cmd, project], xacro_build_env),
    ]
    log, _ = (finish(job) for job in jobs)
    (sdist,) = (root / "sdist").glob("*.tar.gz")
    # the sdist's wheel checks what the sdist holds, not pip's build environment (the
    # first wheel showed that one gets xacro): this test environment builds it
    from_sdist = pip_wheel_cmd(sdist, root / "from-sdist", "--no-build-isolation")
    log_sdist = finish(start(from_sdist, xacro_build_env))
    (wheel,) = (root / "wheel").glob("*.whl")
    (from_sdist,) = (root / "from-sdist").glob("*.whl")
    return {
        "project": project,
        "log": log,
        "log_sdist": log_sdist,
        "wheel": wheel,
        "sdist": sdist,
        "from_sdist": from_sdist,
    }


def models(wheel: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(wheel) as archive:
        return {
            n[len(MODELS) :]: archive.read(n) for n in archive.namelist() if n.startswith(MODELS)
        }


def test_the_wheel_holds_the_models_and_they_match_pinocchio(xacro_built, tmp_path):
    files = models(xacro_built["wheel"])
    assert sorted(files) == ["__init__.py", "_kinmodels.json", "kr6.py", "ur5e.py"]
    lines = kinmodels_lines(xacro_built["log"])
    assert any(
        line.startswith("kinmodels: ur5e (vendor/ur_style_description/urdf/ur.urdf.xacro)")
        and line.endswith("generated")
        for line in lines
    ), lines
    project = xacro_built["project"]
    kuka = project / "vendor" / "kuka_description"
    references = {
        "ur5e": xacro_command(
            UR_PACKAGE / "urdf/ur.urdf.xacro",
            tmp_path,
            args={"name": "ur5e", "ur_type": "ur5e"},
            packages={"ur_style_description": UR_PACKAGE},
        ),
        "kr6": xacro_command(
            kuka / "kuka_kr6/urdf/kr6r700sixx.xacro",
            tmp_path,
            packages={
                "kuka_kr6_support": kuka / "kuka_kr6",
                "kuka_resources": kuka / "kuka_resources",
            },
        ),
    }
    for name, urdf in references.items():
        text = files[f"{name}.py"].decode()
        assert str(project) not in text and "/tmp/" not in text
        module = import_source(text, tmp_path / f"{name}.py", name=f"xw_{name}")
        assert assert_matches_pinocchio(module, urdf, tmp_path) < 1e-12


def test_the_sdist_ships_what_xacro_read_and_builds_the_same_models(xacro_built):
    with tarfile.open(xacro_built["sdist"]) as archive:
        names = {n.split("/", 1)[1] for n in archive.getnames() if "/" in n}
    ur = "vendor/ur_style_description"
    for needed in (
        "robot_specs/ur5e.toml",
        "robot_specs/kr6.toml",
        f"{ur}/urdf/ur.urdf.xacro",
        f"{ur}/urdf/ur_macro.xacro",
        f"{ur}/urdf/inc/ur_common.xacro",
        f"{ur}/config/ur5e/default_kinematics.yaml",
        f"{ur}/config/ur5e/physical_parameters.yaml",
        f"{ur}/config/ur5e/joint_limits.yaml",
        "vendor/kuka_description/kuka_resources/urdf/common_colours.xacro",
    ):
        assert needed in names, needed
    assert f"{ur}/config/ur10e/default_kinematics.yaml" not in names  # never read
    assert models(xacro_built["from_sdist"]) == models(xacro_built["wheel"])
