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

import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import venv
import zipfile
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

from tests.hatch.test_bad_configurations import bad_project
from tests.helpers import REPO
from tests.helpers.projects import MODEL_FILES, write_project

pytestmark = pytest.mark.wheel

PY = sys.executable
EPOCH = "1700000000"
TOL = 1e-10


def run(cmd: list[str], env: dict[str, str], cwd: Path | None = None, ok: bool = True):
    done = subprocess.run(
        [str(c) for c in cmd], env=env, cwd=cwd, capture_output=True, text=True, timeout=600
    )
    if ok:
        assert done.returncode == 0, f"{cmd}\n{done.stdout[-4000:]}\n{done.stderr[-4000:]}"
    return done


def kinmodels_lines(output: str) -> list[str]:
    return [line.strip() for line in output.splitlines() if line.strip().startswith("kinmodels: ")]


@pytest.fixture(scope="session")
def wheelhouse(tmp_path_factory) -> Path:
    """The plugin's wheel and every wheel an isolated build of a project needs."""
    house = tmp_path_factory.mktemp("wheelhouse")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run([PY, "-m", "pip", "wheel", "--no-deps", "-q", "-w", house, REPO], env)
    (plugin,) = house.glob("hatch_kinmodels-*.whl")
    run(
        [
            PY,
            "-m",
            "pip",
            "download",
            "-q",
            "-d",
            house,
            plugin,
            "hatchling",
            "editables",
            "mujoco",
            # the versions of this test environment, so an isolated build and one
            # --no-build-isolation build generate and compile with the same sympy and numpy
            f"sympy=={metadata.version('sympy')}",
            f"numpy=={metadata.version('numpy')}",
        ],
        env,
    )
    return house


@pytest.fixture(scope="session")
def build_env(wheelhouse, tmp_path_factory) -> dict[str, str]:
    """Environment for offline builds: our wheelhouse first, the machine's find-links kept."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    links = " ".join(filter(None, [str(wheelhouse), os.environ.get("PIP_FIND_LINKS", "")]))
    env.update(
        PIP_NO_INDEX="1",
        PIP_FIND_LINKS=links,
        PIP_NO_COMPILE="1",
        PIP_DISABLE_PIP_VERSION_CHECK="1",
        SOURCE_DATE_EPOCH=EPOCH,
        HATCH_KINMODELS_CACHE_DIR=str(tmp_path_factory.mktemp("build-cache")),
    )
    return env


def make_venv(folder: Path, env: dict[str, str]) -> Path:
    """A fresh venv with numpy only; returns its python."""
    venv.EnvBuilder(with_pip=True, clear=True).create(folder)
    python = folder / "bin" / "python"
    run([python, "-m", "pip", "install", "-q", "numpy"], env)
    return python


def start(cmd: list, env: dict[str, str], cwd: Path | None = None) -> subprocess.Popen:
    return subprocess.Popen(
        [str(c) for c in cmd],
        env=env,
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def finish(process: subprocess.Popen) -> str:
    output, _ = process.communicate(timeout=600)
    assert process.returncode == 0, f"{process.args}\n{output[-6000:]}"
    return output


def pip_wheel_cmd(project: Path | str, out: Path, *extra: str) -> list:
    return [PY, "-m", "pip", "wheel", "-v", "--no-deps", "-w", out, *extra, project]


def pip_wheel(project: Path | str, out: Path, env: dict[str, str], *extra: str, ok: bool = True):
    return run(pip_wheel_cmd(project, out, *extra), env, ok=ok)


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


@pytest.fixture(scope="session")
def runtime_python(build_env, tmp_path_factory) -> Path:
    return make_venv(tmp_path_factory.mktemp("runtime") / "venv", build_env)


def model_bytes(wheel: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(wheel) as archive:
        return {
            n: archive.read(n) for n in archive.namelist() if n.startswith("demo_robots/models/")
        }


# -- references -----------------------------------------------------------------------------

QS = {
    "arm": [[0.3, -0.7], [1.1, 0.4], [-1.5, 1.9]],
    "mj": [[0.2, 0.5], [-2.5, -1.2], [3.0, 1.4]],
    "rp": [[0.4, 0.1], [-1.0, -0.3], [2.0, 0.25]],
}

PROBE = """
import json, sys, warnings, importlib, importlib.util
warnings.simplefilter("always")
with warnings.catch_warnings(record=True) as caught:
    models = importlib.import_module("demo_robots.models")
    mods = {name: importlib.import_module(f"demo_robots.models.{name}") for name in models.ROBOTS}
qs = json.loads(sys.argv[1])
out = {"robots": list(models.ROBOTS), "warnings": [str(w.message) for w in caught],
       "heavy": sorted(m for m in ("sympy", "hatch_kinmodels", "mujoco", "yourdfpy")
                       if m in sys.modules or importlib.util.find_spec(m) is not None)}
for name, mod in mods.items():
    out[name] = {"joints": list(mod.JOINT_NAMES), "values": [
        [mod.fk(q).tolist(), mod.jacobian(q).tolist(), mod.gravity(q).tolist()] for q in qs[name]]}
print(json.dumps(out))
"""


def probe(python: Path, env: dict[str, str], cwd: Path) -> dict:
    clean = {k: v for k, v in env.items() if k != "PYTHONPATH"}
    done = run([python, "-c", PROBE, json.dumps(QS)], clean, cwd=cwd)
    return json.loads(done.stdout)


def pinocchio_arm(urdf: Path, q: list[float]):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    frame = model.getFrameId("hand")
    qv = np.array(q)
    pin.forwardKinematics(model, data, qv)
    pin.updateFramePlacements(model, data)
    T_hand = data.oMf[frame].homogeneous
    tcp = np.eye(4)
    tcp[2, 3] = 0.05
    T = T_hand @ tcp
    J = pin.computeFrameJacobian(model, data, qv, frame, pin.LOCAL_WORLD_ALIGNED)
    r = T[:3, 3] - T_hand[:3, 3]
    skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    J = np.vstack([J[:3] - skew @ J[3:], J[3:]])
    return T, J, pin.computeGeneralizedGravity(model, data, qv)


def mujoco_mj(xml: Path, q: list[float]):
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(xml))
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_forward(m, d)
    hand = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "hand")
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = d.xmat[hand].reshape(3, 3), d.xpos[hand]
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacBody(m, d, jacp, jacr, hand)
    return T, np.vstack([jacp, jacr]), d.qfrc_bias.copy()


def dh_rp(project: Path, q: list[float]):
    from hatch_kinmodels.spec import load_hook_config
    from hatch_kinmodels.verify.checks import dh_reference
    from tests.helpers.projects import HOOK_CONFIG

    (rp,) = [r for r in load_hook_config(HOOK_CONFIG, project).robots if r.name == "rp"]
    return dh_reference(rp, np.array(q))


def check_against_references(result: dict, project: Path) -> None:
    refs = {
        "arm": lambda q: pinocchio_arm(project / "descriptions" / "arm.urdf", q),
        "mj": lambda q: mujoco_mj(project / "descriptions" / "mj.xml", q),
        "rp": lambda q: dh_rp(project, q),
    }
    assert result["arm"]["joints"] == ["shoulder", "elbow"]
    assert result["mj"]["joints"] == ["h1", "h2"]
    assert result["rp"]["joints"] == ["joint1", "joint2"]
    for name, ref in refs.items():
        for q, (T, J, g) in zip(QS[name], result[name]["values"], strict=True):
            T_ref, J_ref, g_ref = ref(q)
            np.testing.assert_allclose(T, T_ref, atol=TOL, err_msg=f"{name} pose at {q}")
            np.testing.assert_allclose(J, J_ref, atol=TOL, err_msg=f"{name} Jacobian at {q}")
            np.testing.assert_allclose(g, g_ref, atol=TOL, err_msg=f"{name} gravity at {q}")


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
        "ur5_like",
    ]
    (wheel,) = (tmp_path / "out").glob("*.whl")
    run([runtime_python, "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall", wheel],
        build_env)  # fmt: skip
    result = run([runtime_python, "-m", "kinmodels_example"], build_env, cwd=tmp_path)
    out = result.stdout
    for name in ("dual_arm", "panda_like", "puma560", "ur5_like"):
        assert f"== {name}:" in out
    errors = [float(e) for e in re.findall(r"IK from a perturbed start: pose error (\S+) ", out)]
    assert len(errors) == 4 and max(errors) < 1e-9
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
