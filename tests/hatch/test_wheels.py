"""Real builds of a throwaway project with pip: wheel, sdist -> wheel, editable, bad configs.

The plugin's own wheel is built once per session and reached through ``--find-links``
together with a wheelhouse of its build dependencies (``pip download`` once per session;
this machine's own find-links are kept), so every build after that runs with
``--no-index``. The wheel, sdist -> wheel and editable flows build in pip's isolated
mode; the bad-configuration builds (which only need to fail with one clear line) use
``--no-build-isolation`` with this test environment, to keep the suite fast. Generated
models are imported in a fresh venv that holds numpy only and compared with Pinocchio
(URDF), MuJoCo (MJCF) and the closed-form DH product.
"""

from __future__ import annotations

import re
import shutil
import tarfile
import venv
import zipfile
from pathlib import Path

import pytest

from tests.helpers import REPO
from tests.helpers.bad_configurations import bad_project
from tests.helpers.projects import MODEL_FILES, write_project
from tests.helpers.wheels import (
    PY,
    check_against_references,
    finish,
    kinmodels_lines,
    model_bytes,
    pip_wheel,
    pip_wheel_cmd,
    probe,
    run,
    start,
)

pytestmark = pytest.mark.wheel


@pytest.fixture(scope="session")
def built(build_env, tmp_path_factory) -> dict:
    """Every isolated build of the demo project, run side by side where they can.

    First a wheel with a fresh cache (and meanwhile the sdist and a numpy-only venv);
    then, together, the same wheel again, a wheel from the sdist and an editable
    install of a second copy of the project into the venv.
    """
    root = tmp_path_factory.mktemp("built")
    project = write_project(root / "demo")
    editable = write_project(root / "editable-demo")
    venv_dir = root / "venv"
    python = venv_dir / "bin" / "python"
    jobs = [
        start(pip_wheel_cmd(project, root / "out1"), build_env),
        start(
            [PY, "-m", "build", "--sdist", "--no-isolation", "--outdir", root / "sdist", project],
            build_env,
        ),
        start([PY, "-m", "venv", venv_dir], build_env),
    ]
    log1, _, _ = (finish(job) for job in jobs)
    (sdist,) = (root / "sdist").glob("*.tar.gz")
    numpy = start([python, "-m", "pip", "install", "-q", "numpy"], build_env)
    jobs = [
        start(pip_wheel_cmd(project, root / "out2"), build_env),
        start(pip_wheel_cmd(sdist, root / "from-sdist"), build_env),
    ]
    finish(numpy)
    install = [python, "-m", "pip", "install", "-v", "--no-deps", "-e", editable]
    jobs.append(start(install, build_env))
    log2, _, log_editable = (finish(job) for job in jobs)
    (wheel1,) = (root / "out1").glob("*.whl")
    (wheel2,) = (root / "out2").glob("*.whl")
    (from_sdist,) = (root / "from-sdist").glob("*.whl")
    return {
        "project": project,
        "wheel": wheel1,
        "wheel2": wheel2,
        "sdist": sdist,
        "from_sdist": from_sdist,
        "log1": log1,
        "log2": log2,
        "editable": editable,
        "editable_python": python,
        "editable_install": install,
        "log_editable": log_editable,
    }


# -- references -----------------------------------------------------------------------------


# -- wheel ----------------------------------------------------------------------------------


def test_wheel_holds_exactly_the_models(built):
    with zipfile.ZipFile(built["wheel"]) as archive:
        names = sorted(archive.namelist())
    assert names == sorted(
        ["demo_robots/__init__.py"]
        + [f"demo_robots/models/{f}" for f in MODEL_FILES]
        + [f"demo_robots-1.0.0.dist-info/{f}" for f in ("METADATA", "WHEEL", "RECORD")]
    )
    for name, data in model_bytes(built["wheel"]).items():
        assert str(built["project"]) not in data.decode(), name
        assert b"/tmp/" not in data, name


def test_progress_lines_and_cache(built):
    first = kinmodels_lines(built["log1"])
    second = kinmodels_lines(built["log2"])
    for lines, state in ((first, "generated"), (second, "cached")):
        robots = sorted(line for line in lines if line.endswith(f" s, {state}"))
        assert [line.split()[1] for line in robots] == ["arm", "mj", "rp"], lines
    assert "kinmodels: arm (descriptions/arm.urdf) " in "\n".join(first)


def test_two_builds_are_byte_identical(built):
    assert built["wheel"].read_bytes() == built["wheel2"].read_bytes()


def test_models_import_with_numpy_only_and_match_references(built, runtime_python, build_env):
    run([runtime_python, "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall",
         built["wheel"]], build_env)  # fmt: skip
    result = probe(runtime_python, build_env, cwd=runtime_python.parent)
    assert result["robots"] == ["arm", "mj", "rp"]
    assert result["warnings"] == [] and result["heavy"] == []
    check_against_references(result, built["project"])


# -- sdist -> wheel -------------------------------------------------------------------------


def test_sdist_holds_specs_and_inputs_and_rebuilds_identical_models(built):
    with tarfile.open(built["sdist"]) as archive:
        names = sorted(n.split("/", 1)[1] for n in archive.getnames() if "/" in n)
    for needed in (
        "robot_specs/arm.toml",
        "robot_specs/mj.toml",
        "descriptions/arm.urdf",
        "descriptions/mj.xml",
        "descriptions/mj_assets.xml",
        "descriptions/meshes/tet.obj",
        "pyproject.toml",
        "demo_robots/__init__.py",
    ):
        assert needed in names
    assert not any(n.startswith("demo_robots/models") for n in names)
    assert model_bytes(built["from_sdist"]) == model_bytes(built["wheel"])


# -- editable -------------------------------------------------------------------------------


def test_editable_install_is_current_and_warns_when_stale(built, build_env, tmp_path_factory):
    project, python = built["editable"], built["editable_python"]
    lines = kinmodels_lines(built["log_editable"])
    assert len([line for line in lines if " s, " in line]) == 3
    elsewhere = tmp_path_factory.mktemp("cwd")
    result = probe(python, build_env, cwd=elsewhere)
    assert result["warnings"] == [] and result["robots"] == ["arm", "mj", "rp"]
    check_against_references(result, project)
    # the description changes after the install: the model warns once, and is the old one
    urdf = project / "descriptions" / "arm.urdf"
    urdf.write_text(urdf.read_text().replace('value="2.0"', 'value="3.5"'))
    stale = probe(python, build_env, cwd=elsewhere)
    (warning,) = stale["warnings"]
    assert warning.startswith("kinmodels: model demo_robots.models.arm is stale: ")
    assert f"regenerate with `pip install -e {project}`" in warning
    assert stale["arm"]["values"] == result["arm"]["values"]
    # rebuilding changes the model (only the edited robot is generated again)
    done = run(built["editable_install"], build_env)
    lines = kinmodels_lines(done.stdout + done.stderr)
    assert sorted(line.split()[1] for line in lines if line.endswith(", generated")) == ["arm"]
    assert sorted(line.split()[1] for line in lines if line.endswith(", cached")) == ["mj", "rp"]
    fresh = probe(python, build_env, cwd=elsewhere)
    assert fresh["warnings"] == []
    assert fresh["arm"]["values"] != result["arm"]["values"]
    check_against_references(fresh, project)
    assert not (project / "demo_robots" / "models").exists()


# -- bad configurations ---------------------------------------------------------------------

PIP_CASES = ("unknown_key", "wrong_type", "bad_xml", "outside_root", "non_finite_origin")
"""A few of tests/hatch/test_bad_configurations.py's cases (all run there, in process),
through a real pip build: non-zero exit, one line, no traceback, no wheel."""


@pytest.mark.parametrize("kind", PIP_CASES)
def test_bad_configuration_ends_with_one_clear_line(kind, build_env, tmp_path):
    project, expected = bad_project(tmp_path, kind)
    out = tmp_path / "out"
    done = pip_wheel(project, out, build_env, "--no-build-isolation", ok=False)
    output = done.stdout + done.stderr
    assert done.returncode != 0
    (line,) = [x for x in kinmodels_lines(output) if " s, " not in x]
    assert line.startswith(expected), line
    assert "Traceback" not in output
    assert str(project) not in line
    assert not out.exists() or not list(out.glob("*.whl"))
    assert not (project / "demo_robots" / "models").exists()


# -- the plugin's own install -------------------------------------------------------------

HEAVY = {"yourdfpy", "lxml", "trimesh", "scipy", "shapely", "networkx", "embreex", "manifold3d"}


def test_plugin_installs_only_what_generation_needs(wheelhouse, build_env, tmp_path):
    """A fresh venv's ``pip install`` of the plugin's wheel: no URDF, XML or mesh library,
    no MuJoCo, and ``generate`` of a URDF robot there gives the test environment's bytes."""
    folder = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True, clear=True).create(folder)
    python = folder / "bin" / "python"
    (plugin,) = wheelhouse.glob("hatch_kinmodels-*.whl")
    run([python, "-m", "pip", "install", "-q", plugin], build_env)
    listed = run([python, "-m", "pip", "list", "--format=freeze"], build_env).stdout.split()
    names = {line.split("==")[0].lower().replace("_", "-") for line in listed}
    assert not names & (HEAVY | {"mujoco"}), sorted(names)
    assert {"hatch-kinmodels", "hatchling", "numpy", "sympy", "platformdirs"} <= names
    spec = REPO / "robot_specs" / "ur5.toml"
    out = tmp_path / "models"
    run([python, "-m", "hatch_kinmodels", "generate", spec, "--output", out, "--no-cache"],
        build_env)  # fmt: skip
    from hatch_kinmodels.pipeline.generate import generate_one
    from hatch_kinmodels.spec import load_spec_file

    sympy = run([python, "-c", "import sympy; print(sympy.__version__)"], build_env).stdout
    import sympy as sp

    if sympy.strip() == sp.__version__:  # the same generator and sympy: the same bytes
        expected = generate_one(load_spec_file(spec, root=REPO)).text
        assert (out / "ur5.py").read_text(encoding="utf-8") == expected


# -- the example project --------------------------------------------------------------------


def test_example_project_builds_and_runs(build_env, runtime_python, tmp_path):
    project = tmp_path / "example_project"
    shutil.copytree(REPO / "example_project", project)
    done = pip_wheel(project, tmp_path / "out", build_env, "--no-build-isolation")
    lines = kinmodels_lines(done.stdout + done.stderr)
    assert sorted(x.split()[1] for x in lines if " s, " in x) == [
        "dual_arm",
        "panda_like",
        "puma560",
        "quadruped",
        "ur5_like",
    ]
    (wheel,) = (tmp_path / "out").glob("*.whl")
    run([runtime_python, "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall", wheel],
        build_env)  # fmt: skip
    result = run([runtime_python, "-m", "kinmodels_example"], build_env, cwd=tmp_path)
    out = result.stdout
    for name in ("dual_arm", "panda_like", "puma560", "quadruped", "ur5_like"):
        assert f"== {name}:" in out
    # the quadruped on its floating base: four feet in the world, its weight held
    feet = re.findall(r"^  (\w\w_foot) +\[", out, re.MULTILINE)
    assert feet == ["fl_foot", "fr_foot", "hl_foot", "hr_foot"], out
    (com_z, mass) = re.findall(r"centre of mass \[.* (\S+)\] m in the world, (\S+) kg", out)[0]
    assert 0.0 < float(com_z) < 0.32 and float(mass) > 1.0, out  # below the trunk's origin
    assert re.search(r"falling with no torque: trunk acceleration \[-?0\. +-?0\. +-9\.81\]", out)
    errors = [float(e) for e in re.findall(r"IK from a perturbed start: pose error (\S+) ", out)]
    assert len(errors) == 4 and max(errors) < 1e-9
    # the arms with "ik" print every solution of their pose with its error
    counts = [int(k) for k in re.findall(r"analytic IK \(\w+\): (\d+) solutions", out)]
    assert len(counts) == 2 and min(counts) >= 1  # puma560, ur5_like
    ik_errors = [float(e) for e in re.findall(r"\] pose error (\S+)", out)]
    assert len(ik_errors) == sum(counts) and max(ik_errors) < 1e-10
    (residual,) = re.findall(r"inverse_dynamics\(forward_dynamics\(tau\)\) - tau: (\S+) N m", out)
    assert float(residual) < 1e-9


def test_hatch_build_gives_the_same_models_as_pip(built, build_env, wheelhouse, tmp_path):
    """``hatch build`` drives the same hook: a wheel whose model files are pip's, byte for byte."""
    hatch = Path(PY).with_name("hatch")
    assert hatch.exists(), "the test extras install hatch"
    project = write_project(tmp_path / "demo")
    env = dict(build_env)
    env.update(
        HATCH_DATA_DIR=str(tmp_path / "hatch-data"),
        HATCH_CACHE_DIR=str(tmp_path / "hatch-cache"),
        UV_FIND_LINKS=str(wheelhouse),
    )
    env.pop("PIP_NO_INDEX")  # hatch resolves its build environment itself; our wheel via links
    done = run([hatch, "build", "-t", "wheel"], env, cwd=project)
    lines = kinmodels_lines(done.stdout + done.stderr)
    assert any(line.startswith("kinmodels: arm (descriptions/arm.urdf) ") for line in lines), lines
    (wheel,) = (project / "dist").glob("*.whl")
    assert model_bytes(wheel) == model_bytes(built["wheel"])
