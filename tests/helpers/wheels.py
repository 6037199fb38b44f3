"""Real builds with pip: running commands, the plugin's wheelhouse environment, a probe of
the installed models and their references (Pinocchio, MuJoCo, the closed-form DH product).
The session fixtures that use them (``wheelhouse``, ``build_env``, ``runtime_python``) are in
``tests/hatch/conftest.py``."""

from __future__ import annotations

import json
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import numpy as np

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


def model_bytes(wheel: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(wheel) as archive:
        return {
            n: archive.read(n) for n in archive.namelist() if n.startswith("demo_robots/models/")
        }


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
