"""References for floating-base modules: Pinocchio's free-flyer and MuJoCo's free joint.

Pinocchio builds the URDF of the model with ``JointModelFreeFlyer`` at the root (its q and
v are the module's for the base); the joint variables map to Pinocchio's joints through
``G`` (mimic multipliers), as ``dynamics.PinocchioDynamics`` does for a fixed base.
MuJoCo's free joint has its quaternion w first and its linear velocity in the world frame:
``qvel = T v`` with ``T = blockdiag(R, 1, G)``.
"""

from __future__ import annotations

import numpy as np

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.model import RobotModel
from tests.helpers.robots import full_values, moving_joints, pinocchio_q, random_model, to_urdf


def random_floating_request(
    seed: int, n: int, branches: int, name: str, kinds, frames: int = 0, **kw
) -> ModelRequest:
    """A random floating tree (``robots.random_model``: prismatic joints, mimic joints unless
    ``mimic=False``) as a request of ``kinds``, its last ``frames`` links off the tip as
    frames; ``kw`` other ``random_model`` options or request fields (``gravity_vector``,
    ``armature``)."""
    fields = {k: kw.pop(k) for k in ("gravity_vector", "armature") if k in kw}
    model, base, tip = random_model(seed, n, branches, **kw)
    chosen = tuple(j.child for j in model.joints if j.child != tip)[-frames:] if frames else ()
    return ModelRequest(
        name=name,
        model=model,
        base=base,
        tip=tip,
        frames=chosen,
        kinds=frozenset(kinds),
        floating=True,
        **fields,
    )


def tangent_central(f, integrate, q, nv: int, h: float = 1e-3) -> np.ndarray:
    """``d f / d q`` in the tangent space by fourth-order central differences along
    ``integrate(q, e_k, t)`` (the module's own ``integrate``): one column (last axis) per
    velocity entry, Pinocchio's convention for derivatives by q."""

    def at(t: float, e: np.ndarray) -> np.ndarray:
        return np.asarray(f(integrate(q, e, t)))

    columns = [
        (8 * (at(h, e) - at(-h, e)) - (at(2 * h, e) - at(-2 * h, e))) / (12 * h) for e in np.eye(nv)
    ]
    return np.stack(columns, axis=-1)


def random_state(rng: np.random.Generator, nj: int, nv: int):
    """A configuration with an unnormalised quaternion, a velocity and an acceleration."""
    q = np.concatenate([rng.normal(size=3), rng.normal(size=4) * 1.7, rng.uniform(-1, 1, nj)])
    return q, rng.normal(size=nv), rng.normal(size=nv)


def unit_q(q) -> np.ndarray:
    """``q`` with its quaternion normalised (what Pinocchio and MuJoCo need)."""
    out = np.array(q, dtype=float)
    out[3:7] /= np.linalg.norm(out[3:7])
    return out


class PinocchioFloating:
    """Pinocchio's free-flyer model of ``model`` (base: its root link)."""

    def __init__(self, model: RobotModel, variables, gravity=(0.0, 0.0, -9.81)) -> None:
        import pinocchio as pin

        self.pin, self.robot, self.variables = pin, model, tuple(variables)
        self.m = pin.buildModelFromXML(to_urdf(model), pin.JointModelFreeFlyer())
        self.d = self.m.createData()
        self.m.gravity.linear = np.asarray(gravity, dtype=float)
        nv = 6 + len(self.variables)
        self.G = np.zeros((self.m.nv, nv))
        self.G[:6, :6] = np.eye(6)
        column = {v: i for i, v in enumerate(self.variables)}
        for joint in moving_joints(model, self.variables):
            leader, mult, _ = model.mimic_root(joint) if joint.mimic else (joint.name, 1.0, 0.0)
            idx = self.m.joints[self.m.getJointId(joint.name)].idx_v
            self.G[idx, 6 + column[leader]] += mult

    def q(self, q) -> np.ndarray:
        q = unit_q(q)
        out = pinocchio_q(self.pin, self.m, full_values(self.robot, (), self.variables, q[7:]))
        out[:7] = q[:7]
        return out

    def __call__(self, q, v, a, frames) -> dict[str, np.ndarray]:
        pin, m, d, G = self.pin, self.m, self.d, self.G
        qq, vv, aa = self.q(q), G @ v, G @ a
        M = pin.crba(m, d, qq)
        M = np.triu(M) + np.triu(M, 1).T
        out = {
            "M": G.T @ M @ G,
            "bias": G.T @ pin.nonLinearEffects(m, d, qq, vv),
            "tau": G.T @ pin.rnea(m, d, qq, vv, aa),
            "C": G.T @ pin.computeCoriolisMatrix(m, d, qq, vv) @ G,
            "g": G.T @ pin.computeGeneralizedGravity(m, d, qq),
        }
        pin.computeJointJacobians(m, d, qq)
        pin.computeJointJacobiansTimeVariation(m, d, qq, vv)
        pin.framesForwardKinematics(m, d, qq)
        lwa = pin.LOCAL_WORLD_ALIGNED
        ids = [m.getFrameId(f) for f in frames]
        out["T"] = np.array([d.oMf[i].homogeneous for i in ids])
        out["J"] = np.array([pin.getFrameJacobian(m, d, i, lwa) @ G for i in ids])
        out["Jdot"] = np.array([pin.getFrameJacobianTimeVariation(m, d, i, lwa) @ G for i in ids])
        return out

    def _reduced(self, q):
        """The model reduced to the free-flyer and the variables' joints (the others locked
        at their reference; models without mimic joints: Pinocchio's aba sees them as
        free), its configuration at ``q`` and ``P``, the variables' columns in its order."""
        pin, m = self.pin, self.m
        keep = set(self.variables)
        locked = [i for i in range(2, m.njoints) if m.names[i] not in keep]
        reduced = pin.buildReducedModel(m, locked, self.q(q))
        assert reduced.nv == len(self.variables) + 6, "aba sees mimic joints as free"
        P = np.zeros((reduced.nv, reduced.nv))
        P[:6, :6] = np.eye(6)
        qq = pin.neutral(reduced)
        qq[:7] = unit_q(q)[:7]
        for i, name in enumerate(self.variables):
            joint = reduced.joints[reduced.getJointId(name)]
            assert joint.nq == 1, "one q entry per variable"
            P[joint.idx_v, 6 + i] = 1.0
            qq[joint.idx_q] = q[7 + i]
        return reduced, qq, P

    def aba(self, q, v, tau) -> np.ndarray:
        """``aba`` on the reduced model (``_reduced``), the variables in its order."""
        reduced, qq, P = self._reduced(q)
        data = reduced.createData()
        return P.T @ self.pin.aba(reduced, data, qq, P @ np.asarray(v), P @ np.asarray(tau))

    def aba_derivatives(self, q, v, tau) -> dict[str, np.ndarray]:
        """``computeABADerivatives`` on the reduced model (``_reduced``): ddq_dq, ddq_dv
        and Minv in the module's columns."""
        reduced, qq, P = self._reduced(q)
        data = reduced.createData()
        self.pin.computeABADerivatives(reduced, data, qq, P @ np.asarray(v), P @ np.asarray(tau))
        minv = np.triu(data.Minv) + np.triu(data.Minv, 1).T
        return {
            "dqdd_dq": P.T @ data.ddq_dq @ P,
            "dqdd_dqd": P.T @ data.ddq_dv @ P,
            "minv": P.T @ minv @ P,
        }

    def derivatives(self, q, v, a, tip: str) -> dict[str, np.ndarray]:
        """``computeRNEADerivatives`` and ``computeGeneralizedGravityDerivatives`` (tangent
        space: NV columns), the forward dynamics' derivatives they give at ``a``
        (``-M^-1 dtau``, mimic joints included, where ``computeABADerivatives`` cannot go)
        and the ``tip``'s ``getFrameKinematicHessian`` (LOCAL_WORLD_ALIGNED: world axes),
        mapped through ``G``."""
        from tests.helpers.dynamics import kinematic_hessian

        pin, m, d, G = self.pin, self.m, self.d, self.G
        qq, vv, aa = self.q(q), G @ np.asarray(v), G @ np.asarray(a)
        dq, dv, _ = (np.array(x, copy=True) for x in pin.computeRNEADerivatives(m, d, qq, vv, aa))
        dg = np.array(pin.computeGeneralizedGravityDerivatives(m, d, qq), copy=True)
        M = pin.crba(m, d, qq)
        M = G.T @ (np.triu(M) + np.triu(M, 1).T) @ G
        minv = np.linalg.inv(M)
        out = {"dtau_dq": G.T @ dq @ G, "dtau_dqd": G.T @ dv @ G, "dg_dq": G.T @ dg @ G}
        out["dqdd_dq"] = -minv @ out["dtau_dq"]
        out["dqdd_dqd"] = -minv @ out["dtau_dqd"]
        out["minv"] = minv
        out["H"] = kinematic_hessian(pin, m, d, qq, m.getFrameId(tip), G)
        return out


def pinocchio_centroidal(ref: PinocchioFloating, q, v) -> dict[str, np.ndarray]:
    """Pinocchio's centre of mass, its Jacobian, ``ccrba`` and ``dhg`` (a = 0) of the
    free-flyer model, in the module's velocity columns (``G``)."""
    pin, m, d, G = ref.pin, ref.m, ref.d, ref.G
    qq, vv = ref.q(q), G @ np.asarray(v)
    com = pin.centerOfMass(m, d, qq).copy()
    Jc = pin.jacobianCenterOfMass(m, d, qq) @ G
    A = pin.ccrba(m, d, qq, vv) @ G
    h = np.array(d.hg.vector)
    pin.computeCentroidalMomentumTimeVariation(m, d, qq, vv, np.zeros(m.nv))
    return {
        "total_mass": pin.computeTotalMass(m),
        "com": com,
        "com_jacobian": Jc,
        "A": A,
        "h": h,
        "dh": np.array(d.dhg.vector),
    }
