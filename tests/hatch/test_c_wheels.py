"""Real pip builds of a downstream project whose robots have ``backend = "c"``.

The demo project with ``backend = "c"`` in its hook table (every robot compiled): an
isolated ``pip wheel`` and an isolated editable install (the compiler and numpy found
from pip's build environment); two more wheels (fresh caches: byte-identical) and a
wheel from the sdist (sources only: the same models) built with
``--no-build-isolation``, since what they check is the build's output; and a build
with no compiler. The wheel is a platform wheel (``cp311-abi3-<platform>`` on Python >= 3.11,
checked through its name and WHEEL file); its models, imported in a numpy-only venv,
match Pinocchio, MuJoCo and the closed-form DH product as the Python backend's do.
"""

from __future__ import annotations

import json
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from hatch_kinmodels.pipeline.toolchain import find_toolchain, wheel_tag
from tests.helpers.projects import write_project
from tests.helpers.wheels import (
    PY,
    check_against_references,
    finish,
    kinmodels_lines,
    pip_wheel,
    pip_wheel_cmd,
    probe,
    run,
    start,
)

pytestmark = pytest.mark.wheel

EXTRA = 'backend = "c"\n'
NO_ISOLATION = "--no-build-isolation"
"""The rebuilds (byte-identity, sdist -> wheel) test what is built, not the environment:
they run in this test environment, whose sympy and numpy the wheelhouse pins."""
ROBOTS = ("arm", "mj", "rp")


@pytest.fixture(scope="session")
def c_built(build_env, tmp_path_factory) -> dict:
    """Two wheels (fresh caches), the sdist and a wheel from it, an editable install."""
    root = tmp_path_factory.mktemp("c-built")
    project = write_project(root / "demo", extra=EXTRA)
    editable = write_project(root / "editable-demo", extra=EXTRA)
    venv_dir = root / "venv"
    python = venv_dir / "bin" / "python"

    def env(name: str) -> dict[str, str]:
        return {**build_env, "HATCH_KINMODELS_CACHE_DIR": str(root / f"cache-{name}")}

    jobs = [
        start(pip_wheel_cmd(project, root / "out1"), env("1")),
        start(
            [PY, "-m", "build", "--sdist", "--no-isolation", "--outdir", root / "sdist", project],
            env("sdist"),
        ),
        start([PY, "-m", "venv", venv_dir], build_env),
    ]
    log1, _, _ = (finish(job) for job in jobs)
    (sdist,) = (root / "sdist").glob("*.tar.gz")
    numpy = start([python, "-m", "pip", "install", "-q", "numpy"], build_env)
    finish(numpy)
    install = [python, "-m", "pip", "install", "-v", "--no-deps", "-e", editable]
    jobs = [start(install, env("editable"))]
    for name, source in (("out2", project), ("out3", project), ("from-sdist", sdist)):
        jobs.append(start(pip_wheel_cmd(source, root / name, NO_ISOLATION), env(name)))
    log_editable, *_ = (finish(job) for job in jobs)
    (wheel1,) = (root / "out1").glob("*.whl")
    (wheel2,) = (root / "out2").glob("*.whl")
    (wheel3,) = (root / "out3").glob("*.whl")
    (from_sdist,) = (root / "from-sdist").glob("*.whl")
    return {
        "project": project,
        "wheel": wheel1,
        "wheel2": wheel2,
        "wheel3": wheel3,
        "sdist": sdist,
        "from_sdist": from_sdist,
        "log1": log1,
        "editable": editable,
        "editable_python": python,
        "log_editable": log_editable,
    }


def members(wheel: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(wheel) as archive:
        return {n: archive.read(n) for n in archive.namelist()}


def test_platform_wheel_with_the_extensions(c_built):
    toolchain = find_toolchain()
    tag = wheel_tag(toolchain)
    wheel = c_built["wheel"]
    assert wheel.name == f"demo_robots-1.0.0-{tag}.whl"
    if sys.version_info >= (3, 11):
        assert tag.startswith("cp311-abi3-")
    files = members(wheel)
    info = files["demo_robots-1.0.0.dist-info/WHEEL"].decode()
    assert "Root-Is-Purelib: false" in info and f"Tag: {tag}" in info
    for name in ROBOTS:
        assert f"demo_robots/models/{name}.py" in files
        assert f"demo_robots/models/_kinmodels_{name}{toolchain.suffix}" in files
    assert not any(n.endswith(".c") for n in files)
    manifest = json.loads(files["demo_robots/models/_kinmodels.json"])
    for name in ROBOTS:
        entry = manifest["robots"][name]
        assert entry["backend"] == "c"
        assert entry["extension"]["compiler"] == toolchain.version
        assert entry["extension"]["flags"] == list(toolchain.flags)
    lines = kinmodels_lines(c_built["log1"])
    assert len([x for x in lines if ", generated, C compiler " in x]) == 3
    assert f"kinmodels: platform wheel {tag}" in lines


def test_two_builds_give_byte_identical_extensions(c_built):
    first, second = members(c_built["wheel2"]), members(c_built["wheel3"])
    models = [n for n in first if n.startswith("demo_robots/models/")]
    assert len(models) == 8  # 3 modules, 3 extensions, manifest, __init__
    for name in models:
        assert first[name] == second[name], name
    for name, data in first.items():
        if name.endswith(".so"):
            assert str(c_built["project"]).encode() not in data and b"/tmp/" not in data


def test_sdist_carries_sources_only_and_rebuilds_the_same_models(c_built):
    with tarfile.open(c_built["sdist"]) as archive:
        names = archive.getnames()
    assert not any(n.endswith((".so", ".c")) or "/models/" in n for n in names)
    assert any(n.endswith("descriptions/arm.urdf") for n in names)
    first, again = members(c_built["wheel2"]), members(c_built["from_sdist"])
    for name in (n for n in first if n.startswith("demo_robots/models/")):
        assert first[name] == again[name], name


def test_installed_compiled_models_match_references(c_built, runtime_python, build_env, tmp_path):
    run(
        [runtime_python, "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall",
         c_built["wheel"]],
        build_env,
    )  # fmt: skip
    result = probe(runtime_python, build_env, cwd=tmp_path)
    assert result["warnings"] == [] and result["heavy"] == []
    check_against_references(result, c_built["project"])
    backends = run(
        [runtime_python, "-c", "from demo_robots.models import arm, mj, rp; "
         "print(arm.BACKEND, mj.BACKEND, rp.BACKEND)"],
        build_env, cwd=tmp_path,
    )  # fmt: skip
    assert backends.stdout.split() == ["c", "c", "c"]


def test_editable_install_serves_compiled_models_and_warns_when_stale(c_built, build_env, tmp_path):
    project, python = c_built["editable"], c_built["editable_python"]
    result = probe(python, build_env, cwd=tmp_path)
    assert result["warnings"] == [] and result["robots"] == list(ROBOTS)
    check_against_references(result, project)
    urdf = project / "descriptions" / "arm.urdf"
    urdf.write_text(urdf.read_text().replace('value="2.0"', 'value="3.5"'))
    stale = probe(python, build_env, cwd=tmp_path)
    (warning,) = stale["warnings"]
    assert warning.startswith("kinmodels: model demo_robots.models.arm is stale: ")
    assert not (project / "demo_robots" / "models").exists()


def test_no_compiler_ends_with_one_clear_line(build_env, tmp_path):
    project = write_project(tmp_path / "nocc", extra=EXTRA)
    env = {**build_env, "CC": "/nonexistent/bin/cc"}
    done = pip_wheel(project, tmp_path / "out", env, "--no-build-isolation", ok=False)
    output = done.stdout + done.stderr
    assert done.returncode != 0 and "Traceback" not in output
    (line,) = [x for x in kinmodels_lines(output) if " s, " not in x]
    assert line.startswith(
        "kinmodels: robot_specs/arm.toml: robot 'arm': backend = \"c\" needs a C compiler, and "
        "none was found (CC='/nonexistent/bin/cc': no such program); install one"
    ), line
    assert not list((tmp_path / "out").glob("*.whl")) if (tmp_path / "out").exists() else True
