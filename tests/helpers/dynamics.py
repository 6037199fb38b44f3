"""Independent references for the dynamics functions: Pinocchio and MuJoCo.

The references run the full description (every joint of it; joints the variables do
not move at their reference) and map the variables to the joints they move with the
mimic multipliers ``G`` (joint rates = ``G @ qd``), so ``M_ref = G^T M G``, ``bias_ref = G^T
bias(G qd)`` and so on. A payload becomes a point-mass link fixed to the tip.
"""

from __future__ import annotations

import math
import re

import numpy as np

from hatch_kinmodels.model import Joint, Link, RobotModel
from hatch_kinmodels.model.transforms import as_matrix4, translation
from hatch_kinmodels.verify.checks import full_inertia
from tests.helpers.robots import full_values, moving_joints, pinocchio_q, to_mjcf, to_urdf


def with_payload(model: RobotModel, tip: str, load: float, com) -> RobotModel:
    """``model`` with a point mass ``load`` fixed at ``com`` in the ``tip`` frame."""
    if not load:
        return model
    link = Link("payload_mass", mass=float(load), inertia=((0.0,) * 3,) * 3)
    joint = Joint(
        "payload_fixed", "fixed", tip, link.name, origin=as_matrix4(translation(np.asarray(com)))
    )
    return RobotModel(
        name=model.name,
        source=model.source,
        links=(*model.links, link),
        joints=(*model.joints, joint),
    )


def mjcf_with_armature(model: RobotModel) -> str:
    """``to_mjcf(model)`` with each joint's armature written on it."""
    text = to_mjcf(model)
    for joint in model.joints:
        if joint.armature:
            text = re.sub(
                rf'(<joint name="{re.escape(joint.name)}" )',
                rf'\1armature="{joint.armature!r}" ',
                text,
            )
    return text


def _rate_map(model: RobotModel, variables, base, index_of) -> list[tuple[int, int, float]]:
    """``G``'s entries: dof rates from the variables' rates, mimic multipliers included,
    for every joint the variables move."""
    column = {v: i for i, v in enumerate(variables)}
    rows = []
    for joint in moving_joints(model, variables, base):
        leader, mult, _ = model.mimic_root(joint) if joint.mimic else (joint.name, 1.0, 0.0)
        rows.append((index_of(joint.name), column[leader], mult))
    return rows


def kinematic_hessian(pin, m, d, qq, frame: int, G) -> np.ndarray:
    """Pinocchio's ``getFrameKinematicHessian`` (LOCAL_WORLD_ALIGNED) of ``frame`` at
    ``qq``, mapped through ``G``: ``H[r, j, k] = sum H_ref[r, a, b] G[a, j] G[b, k]``. The
    Hessian comes back from the bindings as Eigen's column-major buffer in a C-ordered
    array, so it is read in that order. Leaves ``d`` with the frames placed at ``qq``."""
    pin.computeJointJacobians(m, d, qq)
    pin.framesForwardKinematics(m, d, qq)
    pin.computeJointKinematicHessians(m, d, qq)
    raw = pin.getFrameKinematicHessian(m, d, frame, pin.LOCAL_WORLD_ALIGNED)
    H = np.asarray(raw).ravel(order="K").reshape(raw.shape, order="F")
    return np.einsum("rab,aj,bk->rjk", H, G, G)


class PinocchioDynamics:
    """Pinocchio (``crba``, ``nonLinearEffects``, ``rnea``, ``computeCoriolisMatrix``,
    ``aba``, ``getFrameJacobianTimeVariation``) on the URDF of ``model``."""

    def __init__(self, model: RobotModel, base: str, tip: str, variables, gravity=(0, 0, -9.81)):
        import pinocchio as pin

        self.pin, self.robot, self.variables = pin, model, tuple(variables)
        self.chain = model.path(base, tip)
        self.m = pin.buildModelFromXML(to_urdf(model))
        self.d = self.m.createData()
        self.base, self.tip = self.m.getFrameId(base), self.m.getFrameId(tip)
        self.m.gravity.linear = np.asarray(gravity, dtype=float)  # base = root here
        rows = _rate_map(model, self.variables, base, self._idx_v)
        self.G = np.zeros((self.m.nv, len(self.variables)))
        for r, c, mult in rows:
            self.G[r, c] += mult

    def _idx_v(self, name: str) -> int:
        return self.m.joints[self.m.getJointId(name)].idx_v

    def _q(self, q) -> np.ndarray:
        return pinocchio_q(self.pin, self.m, full_values(self.robot, self.chain, self.variables, q))

    def _reduced(self, q, armature=None):
        """The model reduced to exactly the chain's joints (the others locked at their
        reference), its data and its configuration at ``q``. Chains without mimic joints
        only (Pinocchio's aba sees mimic joints as free)."""
        pin = self.pin
        moving = moving_joints(self.robot, self.variables, self.chain[0].parent)
        assert not any(j.mimic for j in moving), "aba sees mimic joints as free"
        keep = {j.name for j in moving}
        locked = [i for i in range(1, self.m.njoints) if self.m.names[i] not in keep]
        reduced = pin.buildReducedModel(self.m, locked, self._q(np.zeros(len(self.variables))))
        if armature is not None:
            reduced.armature = np.asarray(armature, dtype=float)
        order = [reduced.getJointId(v) for v in self.variables]
        assert [reduced.joints[i].idx_v for i in order] == list(range(len(self.variables)))
        q_reduced = pin.neutral(reduced)
        for v, i in zip(np.asarray(q), order, strict=True):
            joint = reduced.joints[i]
            if joint.nq == 2:
                q_reduced[joint.idx_q : joint.idx_q + 2] = (math.cos(v), math.sin(v))
            else:
                q_reduced[joint.idx_q] = v
        return reduced, reduced.createData(), q_reduced

    def forward(self, q, qd, tau, armature=None) -> np.ndarray:
        """``aba`` on the reduced model (``_reduced``): the joint accelerations."""
        m, d, qq = self._reduced(q, armature)
        return self.pin.aba(m, d, qq, np.asarray(qd), np.asarray(tau))

    def forward_derivatives(self, q, qd, tau, armature=None) -> dict[str, np.ndarray]:
        """``computeABADerivatives`` on the reduced model: ddq_dq, ddq_dv and Minv."""
        m, d, qq = self._reduced(q, armature)
        self.pin.computeABADerivatives(m, d, qq, np.asarray(qd), np.asarray(tau))
        dq, dv, minv = (np.array(x, copy=True) for x in (d.ddq_dq, d.ddq_dv, d.Minv))  # d dies
        return {"dqdd_dq": dq, "dqdd_dqd": dv, "minv": np.triu(minv) + np.triu(minv, 1).T}

    def derivatives(self, q, qd, qdd) -> dict[str, np.ndarray]:
        """``computeRNEADerivatives``, ``computeGeneralizedGravityDerivatives`` and the tip's
        ``getFrameKinematicHessian`` (LOCAL_WORLD_ALIGNED, rotated into the base frame),
        mapped through ``G``: ``d/dq = G^T (d/dq_ref) G`` for torques, the Hessian as
        ``kinematic_hessian`` maps it."""
        pin, m, d, G = self.pin, self.m, self.d, self.G
        qq, v, a = self._q(q), G @ np.asarray(qd), G @ np.asarray(qdd)
        dq, dv, _ = pin.computeRNEADerivatives(m, d, qq, v, a)
        dg = pin.computeGeneralizedGravityDerivatives(m, d, qq)
        H = kinematic_hessian(pin, m, d, qq, self.tip, G)
        Rb = d.oMf[self.base].rotation
        H = np.concatenate([np.einsum("xy,yjk->xjk", Rb.T, H[3 * i : 3 * i + 3]) for i in (0, 1)])
        return {"dtau_dq": G.T @ dq @ G, "dtau_dqd": G.T @ dv @ G, "dg_dq": G.T @ dg @ G, "H": H}

    def __call__(self, q, qd, qdd) -> dict[str, np.ndarray]:
        pin, m, d, G = self.pin, self.m, self.d, self.G
        qq, v, a = self._q(q), G @ np.asarray(qd), G @ np.asarray(qdd)
        M = pin.crba(m, d, qq)
        M = np.triu(M) + np.triu(M, 1).T
        out = {
            "M": G.T @ M @ G,
            "bias": G.T @ pin.nonLinearEffects(m, d, qq, v),
            "tau": G.T @ pin.rnea(m, d, qq, v, a),
            "C": G.T @ pin.computeCoriolisMatrix(m, d, qq, v) @ G,
            "g": G.T @ pin.computeGeneralizedGravity(m, d, qq),
        }
        pin.computeJointJacobiansTimeVariation(m, d, qq, v)
        pin.updateFramePlacements(m, d)
        Jdot = pin.getFrameJacobianTimeVariation(m, d, self.tip, pin.LOCAL_WORLD_ALIGNED)
        Rb = d.oMf[self.base].rotation
        out["Jdot"] = np.vstack([Rb.T @ Jdot[:3], Rb.T @ Jdot[3:]]) @ G
        return out


class MujocoDynamics:
    """MuJoCo (``mj_crb``/``mj_fullM`` with armature, ``mj_rne``, ``mj_jacDot``) on MJCF
    text; the base is the world body."""

    def __init__(self, model: RobotModel, xml: str, base: str, tip: str, variables):
        import mujoco

        from hatch_kinmodels.describe.mjcf import mujoco_names

        self.mj, self.robot, self.variables = mujoco, model, tuple(variables)
        self.chain = model.path(base, tip)
        self.m = mujoco.MjModel.from_xml_string(xml)
        self.d = mujoco.MjData(self.m)
        bodies, joints = mujoco_names(self.m)
        self.joint_id = {n: i for i, n in enumerate(joints)}
        self.tip = bodies.index(tip)
        rows = _rate_map(model, self.variables, base, self._dof)
        self.G = np.zeros((self.m.nv, len(self.variables)))
        for r, c, mult in rows:
            self.G[r, c] += mult

    def _dof(self, name: str) -> int:
        return int(self.m.jnt_dofadr[self.joint_id[name]])

    def __call__(self, q, qd, qdd) -> dict[str, np.ndarray]:
        mj, m, d, G = self.mj, self.m, self.d, self.G
        values = full_values(self.robot, self.chain, self.variables, q)
        d.qpos[:] = m.qpos0
        for name, v in values.items():
            d.qpos[m.jnt_qposadr[self.joint_id[name]]] = v
        d.qvel[:] = G @ np.asarray(qd)
        mj.mj_kinematics(m, d)
        mj.mj_comPos(m, d)
        mj.mj_comVel(m, d)
        mj.mj_crb(m, d)
        full = full_inertia(mj, m, d)
        bias = np.zeros(m.nv)
        mj.mj_rne(m, d, 0, bias)
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mj.mj_jacDot(m, d, jacp, jacr, d.xpos[self.tip], self.tip)
        M = G.T @ full @ G
        h = G.T @ bias
        return {
            "M": M,
            "bias": h,
            "tau": M @ np.asarray(qdd) + h,
            "Jdot": np.vstack([jacp, jacr]) @ G,
        }


def assert_frames_like_mujoco(mod, ref: MujocoDynamics, q, tol: float) -> None:
    """``mod.fk_jacobian_frames(q)`` against MuJoCo's bodies of ``mod.FRAMES`` at the state
    ``ref`` was last called with (at ``q``): poses, and Jacobians projected through ``ref.G``."""
    mj, m, d = ref.mj, ref.m, ref.d
    T, J = mod.fk_jacobian_frames(q)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for k, name in enumerate(mod.FRAMES):
        b = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, name)
        np.testing.assert_allclose(T[k][:3, 3], d.xpos[b], rtol=0, atol=tol, err_msg=name)
        np.testing.assert_allclose(T[k][:3, :3], d.xmat[b].reshape(3, 3), rtol=0, atol=tol)
        mj.mj_jac(m, d, jacp, jacr, d.xpos[b], b)
        np.testing.assert_allclose(J[k], np.vstack([jacp, jacr]) @ ref.G, rtol=0, atol=tol)
