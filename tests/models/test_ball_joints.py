"""Ball joints (MJCF ``ball``) against MuJoCo, on a fixed and on a floating base.

A ball joint's quaternion is x, y, z, w in ``q`` (MuJoCo's qpos has w first) and its
angular velocity in the child frame in a velocity (MuJoCo's qvel: the same). Every
function is compared with MuJoCo; the Coriolis matrix with Pinocchio's (a spherical joint
on a model built by hand) and with the identities ``C v + g = bias``, ``dM/dt = C + C^T``.
"""

from __future__ import annotations

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.errors import DescriptionError
from hatch_kinmodels.verify.checks import full_inertia
from tests.helpers import require
from tests.helpers.ball_joints import ball_arm, ball_arm_request
from tests.helpers.ball_joints import ball_arm_mjcf as mjcf
from tests.helpers.robots import assert_batch_is_its_rows, python_module

TOL = 1e-9


@pytest.fixture(scope="module", params=[False, True], ids=["fixed", "floating"])
def arm(request, tmp_path_factory):
    """(MuJoCo model, module) of an arm with two ball joints, a hinge and a slide."""
    name = "ballf" if request.param else "ball"
    kinds = frozenset({"kinematics", "dynamics", "coriolis"})
    return ball_arm(tmp_path_factory.mktemp(name), request.param, name, kinds)


def state(rng, mod):
    """A configuration with unnormalised quaternions, a velocity, an acceleration."""
    q = rng.uniform(-1.0, 1.0, mod.NQ)
    return q, rng.normal(size=mod.NV), rng.normal(size=mod.NV)


def test_sizes_and_helpers(arm):
    _, mod = arm
    extra = (7, 6) if mod.FLOATING else (0, 0)
    assert (4, 10 + extra[0], 8 + extra[1]) == (mod.NJ, mod.NQ, mod.NV)
    assert mod.JOINT_NAMES == ("shoulder", "elbow", "wrist", "slider")
    q = mod.neutral()
    starts = [b[0] for b in mod._BALLS]
    assert all(q[s + 3] == 1.0 for s in starts) and q.sum() == len(starts) + mod.FLOATING


def test_every_function_like_mujoco(arm):
    mujoco = require("mujoco")
    m, mod = arm
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    hand, f = (mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n) for n in ("hand", "f"))
    for _ in range(3):
        q, v, a = state(rng, mod)
        qpos, qvel = mod.to_mujoco(q, v)
        for at in [3] * mod.FLOATING + [b[0] for b in mod._BALLS]:
            qpos[at : at + 4] /= np.linalg.norm(qpos[at : at + 4])
        T = np.eye(mod.NV)  # qvel = T v
        d.qpos[:], d.qvel[:] = qpos, 0.0
        mujoco.mj_forward(m, d)
        if mod.FLOATING:
            T[:3, :3] = d.xmat[1].reshape(3, 3)
        np.testing.assert_allclose(qvel, T @ v, rtol=0, atol=1e-14)
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        checks = {"gravity": (mod.gravity(q), T.T @ d.qfrc_bias)}
        for name, body, (Tb, Jb) in (
            ("tip", hand, (mod.fk(q), mod.jacobian(q))),
            ("frame", f, (mod.fk_frames(q)[0], mod.jacobian_frames(q)[0])),
        ):
            mujoco.mj_jac(m, d, jp, jr, d.xpos[body], body)
            checks[f"{name} position"] = (Tb[:3, 3], d.xpos[body])
            checks[f"{name} rotation"] = (Tb[:3, :3], d.xmat[body].reshape(3, 3))
            checks[f"{name} jacobian"] = (Jb, np.vstack([jp, jr]) @ T)
        d.qvel[:] = qvel
        mujoco.mj_forward(m, d)
        M = full_inertia(mujoco, m, d)
        turn = np.zeros(mod.NV)
        if mod.FLOATING:
            turn[:3] = T[:3, :3] @ np.cross(v[3:6], v[:3])
        checks["mass_matrix"] = (mod.mass_matrix(q), T.T @ M @ T)
        checks["bias"] = (mod.bias(q, v), T.T @ (M @ turn + d.qfrc_bias))
        mujoco.mj_jacDot(m, d, jp, jr, d.xpos[hand], hand)
        if not mod.FLOATING:  # MuJoCo's J-dot in its own velocity coordinates
            checks["jacobian_dot"] = (mod.jacobian_dot(q, v), np.vstack([jp, jr]))
        for name, (got, want) in checks.items():
            scale = max(1.0, float(np.abs(want).max()))
            np.testing.assert_allclose(got, want, rtol=0, atol=TOL * scale, err_msg=name)
        tau = mod.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(tau, mod.mass_matrix(q) @ a + mod.bias(q, v), atol=1e-10)
        np.testing.assert_allclose(mod.forward_dynamics(q, v, tau), a, rtol=0, atol=1e-9)


def test_coriolis_identities_and_jacobian_dot(arm):
    """``C v + g = bias`` and ``dM/dt = C + C^T`` along the motion (``integrate``), and
    ``jacobian_dot`` the derivative of ``jacobian`` along it, by central differences."""
    _, mod = arm
    rng = np.random.default_rng(2)
    q, v, _ = state(rng, mod)
    h = 1e-6
    ahead, behind = mod.integrate(q, v, h), mod.integrate(q, v, -h)
    Mdot = (mod.mass_matrix(ahead) - mod.mass_matrix(behind)) / (2 * h)
    Jdot = (mod.jacobian(ahead) - mod.jacobian(behind)) / (2 * h)
    C = mod.coriolis_matrix(q, v)
    np.testing.assert_allclose(C @ v + mod.gravity(q), mod.bias(q, v), rtol=0, atol=1e-12)
    np.testing.assert_allclose(C + C.T, Mdot, rtol=0, atol=1e-7)
    np.testing.assert_allclose(mod.jacobian_dot(q, v), Jdot, rtol=0, atol=1e-7)


def test_coriolis_like_pinocchios_spherical_joint(tmp_path):
    """A ball on a hinge, built by hand in Pinocchio (JointModelSpherical) and in MJCF."""
    pin = require("pinocchio")
    mujoco = require("mujoco")
    from hatch_kinmodels.describe.mjcf import model_from_mujoco

    xml = """<mujoco><worldbody><body name="l1" pos="0.1 0 0.2">
      <joint name="j1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.1 0.05 0" mass="1.5" diaginertia="0.02 0.03 0.04"/>
      <body name="l2" pos="0.4 0 0"><joint name="j2" type="ball"/>
        <inertial pos="0.2 0.1 0.05" mass="0.8" diaginertia="0.01 0.02 0.015"/>
        <body name="tip" pos="0.3 0 0"/></body></body></worldbody></mujoco>"""
    model = model_from_mujoco(mujoco.MjModel.from_xml_string(xml), name="s", source="s.xml")
    req = ModelRequest(
        name="sph", model=model, base="world", tip="tip", kinds=frozenset({"dynamics", "coriolis"})
    )
    mod = python_module(req, tmp_path, "sph")
    pm, here = pin.Model(), pin.SE3.Identity()
    at = pin.SE3(np.eye(3), np.array([0.1, 0.0, 0.2]))
    j1 = pm.addJoint(0, pin.JointModelRZ(), at, "j1")
    inertia = pin.Inertia(1.5, np.array([0.1, 0.05, 0.0]), np.diag([0.02, 0.03, 0.04]))
    pm.appendBodyToJoint(j1, inertia, here)
    at = pin.SE3(np.eye(3), np.array([0.4, 0.0, 0.0]))
    j2 = pm.addJoint(j1, pin.JointModelSpherical(), at, "j2")
    inertia = pin.Inertia(0.8, np.array([0.2, 0.1, 0.05]), np.diag([0.01, 0.02, 0.015]))
    pm.appendBodyToJoint(j2, inertia, here)
    pd = pm.createData()
    rng = np.random.default_rng(3)
    for _ in range(3):
        q, v, _ = state(rng, mod)
        qq = np.array(q)
        qq[1:5] /= np.linalg.norm(qq[1:5])
        M = pin.crba(pm, pd, qq)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(mod.mass_matrix(q), M, rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.bias(q, v), pin.nonLinearEffects(pm, pd, qq, v), atol=TOL)
        C = pin.computeCoriolisMatrix(pm, pd, qq, v)
        np.testing.assert_allclose(mod.coriolis_matrix(q, v), C, rtol=0, atol=TOL)
        np.testing.assert_allclose(
            mod.integrate(q, v, 0.3), pin.integrate(pm, qq, v * 0.3), rtol=0, atol=1e-12
        )


def test_a_batch_equals_its_rows(arm):
    _, mod = arm
    rng = np.random.default_rng(4)
    rows = [state(rng, mod) for _ in range(3)]
    Q, V, A = (np.array([r[k] for r in rows]) for k in range(3))
    calls = [
        ("jacobian", (Q,)),
        ("mass_matrix", (Q,)),
        ("coriolis_matrix", (Q, V)),
        ("forward_dynamics", (Q, V, A)),
        ("integrate", (Q, V)),
        ("difference", (Q, Q[::-1])),
    ]
    assert_batch_is_its_rows(mod, calls)


def test_ik_refuses_ball_joints():
    mujoco = require("mujoco")
    from hatch_kinmodels.describe.mjcf import model_from_mujoco
    from hatch_kinmodels.routines import model_module

    model = model_from_mujoco(
        mujoco.MjModel.from_xml_string(mjcf(False)), name="b", source="ball.xml"
    )
    req = ModelRequest(name="b", model=model, base="world", tip="hand", kinds=frozenset({"ik"}))
    with pytest.raises(DescriptionError, match=r"^ball.xml: joint 'shoulder' is a ball joint; "):
        model_module(req)


@pytest.mark.compiler
def test_c_backend_equals_python(tmp_path):
    from tests.helpers.compiled import both

    kinds = frozenset({"kinematics", "dynamics", "coriolis"})
    py, c = both(ball_arm_request(True, "ballc", kinds), tmp_path)
    rng = np.random.default_rng(6)
    rows = [state(rng, py) for _ in range(3)]
    Q, V, A = (np.array([r[k] for r in rows]) for k in range(3))
    for name, args in (
        ("fk_frames", (Q,)),
        ("jacobian", (Q,)),
        ("gravity", (Q,)),
        ("mass_matrix", (Q,)),
        ("coriolis_matrix", (Q, V)),
        ("inverse_dynamics", (Q, V, A)),
        ("forward_dynamics", (Q, V, A)),
        ("jacobian_dot", (Q, V)),
    ):
        want = getattr(py, name)(*args)
        np.testing.assert_allclose(getattr(c, name)(*args), want, rtol=0, atol=1e-12, err_msg=name)
        one = getattr(c, name)(*(x[0] for x in args))
        np.testing.assert_allclose(one, want[0], rtol=0, atol=1e-12, err_msg=name)
