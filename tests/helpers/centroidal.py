"""Independent references for the centroidal functions: Pinocchio and MuJoCo.

Both see exactly the bodies the joint variables move. Pinocchio runs on the model reduced
to the joints the variables move (mimic followers kept as joints of their own, every other
joint locked at its reference, so that what is fixed to the base sits on the universe and
does not count, as in the module); MuJoCo on the whole description, summing the subtrees
of the moving bodies nearest the base (``subtree_com``, ``subtree_linvel`` and
``subtree_angmom`` from ``mj_subtreeVel``). Joint rates are ``G @ qd`` (mimic multipliers),
so a reference's per-dof columns map to the variables as ``X @ G``.
"""

from __future__ import annotations

import numpy as np

from hatch_kinmodels.model import RobotModel
from tests.helpers.robots import full_values, moving_joints, pinocchio_q, to_urdf


def _rate_map(model: RobotModel, moving, variables, dof_of) -> np.ndarray:
    """``G``: dof rates from the variables' rates (mimic multipliers)."""
    column = {v: i for i, v in enumerate(variables)}
    rows = [dof_of(j.name) for j in moving]
    G = np.zeros((max(rows, default=-1) + 1, len(variables)))
    for joint, row in zip(moving, rows, strict=True):
        leader, mult, _ = model.mimic_root(joint) if joint.mimic else (joint.name, 1.0, 0.0)
        G[row, column[leader]] += mult
    return G


class PinocchioCentroidal:
    """``computeTotalMass``, ``centerOfMass``, ``jacobianCenterOfMass``, ``ccrba`` and
    ``computeCentroidalMomentumTimeVariation`` (a = 0) on the reduced URDF model; the
    base must be the description's root (its frame is Pinocchio's world)."""

    def __init__(self, model: RobotModel, base: str, tip: str, variables) -> None:
        import pinocchio as pin

        assert base == model.root, "the base frame is Pinocchio's world"
        self.pin, self.robot, self.variables = pin, model, tuple(variables)
        self.chain = model.path(base, tip)
        full = pin.buildModelFromXML(to_urdf(model))
        self.moving = moving_joints(model, self.variables, base)
        keep = {j.name for j in self.moving}
        locked = [i for i in range(1, full.njoints) if full.names[i] not in keep]
        self.m = pin.buildReducedModel(full, locked, pin.neutral(full))
        self.d = self.m.createData()
        self.G = _rate_map(model, self.moving, self.variables, self._dof)
        assert self.G.shape[0] == self.m.nv

    def _dof(self, name: str) -> int:
        return int(self.m.joints[self.m.getJointId(name)].idx_v)

    def _q(self, q) -> np.ndarray:
        values = full_values(self.robot, self.chain, self.variables, q)
        return pinocchio_q(self.pin, self.m, values)

    @property
    def total_mass(self) -> float:
        return float(self.pin.computeTotalMass(self.m))

    def __call__(self, q, qd) -> dict[str, np.ndarray]:
        pin, m, d, G = self.pin, self.m, self.d, self.G
        qq, v = self._q(q), G @ np.asarray(qd)
        out = {"com": np.array(pin.centerOfMass(m, d, qq))}
        out["com_jacobian"] = np.array(pin.jacobianCenterOfMass(m, d, qq)) @ G
        out["A"] = np.array(pin.ccrba(m, d, qq, v)) @ G
        out["h"] = np.array(d.hg.vector)
        pin.computeCentroidalMomentumTimeVariation(m, d, qq, v, np.zeros(m.nv))
        out["dh"] = np.array(d.dhg.vector)
        return out


class MujocoCentroidal:
    """MuJoCo's subtree centre of mass and momentum of the bodies the variables move, on
    MJCF text whose world body is the base."""

    def __init__(self, model: RobotModel, xml: str, base: str, tip: str, variables) -> None:
        import mujoco

        from hatch_kinmodels.describe.mjcf import mujoco_names

        self.mj, self.robot, self.variables = mujoco, model, tuple(variables)
        self.chain = model.path(base, tip)
        self.m = mujoco.MjModel.from_xml_string(xml)
        self.d = mujoco.MjData(self.m)
        _, joints = mujoco_names(self.m)
        self.joint_id = {n: i for i, n in enumerate(joints)}
        self.moving = moving_joints(model, self.variables, base)
        moved = {int(self.m.jnt_bodyid[self.joint_id[j.name]]) for j in self.moving}

        def above(b: int) -> bool:  # a moving body strictly above b
            b = int(self.m.body_parentid[b])
            while b > 0:
                if b in moved:
                    return True
                b = int(self.m.body_parentid[b])
            return False

        self.roots = sorted(b for b in moved if not above(b))
        self.G = _rate_map(model, self.moving, self.variables, self._dof)
        self.G = np.vstack([self.G, np.zeros((self.m.nv - self.G.shape[0], self.G.shape[1]))])

    def _dof(self, name: str) -> int:
        return int(self.m.jnt_dofadr[self.joint_id[name]])

    @property
    def total_mass(self) -> float:
        return float(sum(self.m.body_subtreemass[b] for b in self.roots))

    def __call__(self, q, qd) -> dict[str, np.ndarray]:
        mj, m, d = self.mj, self.m, self.d
        d.qpos[:] = m.qpos0
        for name, v in full_values(self.robot, self.chain, self.variables, q).items():
            d.qpos[m.jnt_qposadr[self.joint_id[name]]] = v
        d.qvel[:] = self.G @ np.asarray(qd)
        mj.mj_forward(m, d)
        mj.mj_subtreeVel(m, d)
        mass = np.array([m.body_subtreemass[b] for b in self.roots])
        coms = np.array([d.subtree_com[b] for b in self.roots])
        com = mass @ coms / mass.sum()
        p = [mb * d.subtree_linvel[b] for mb, b in zip(mass, self.roots, strict=True)]
        L = sum(
            d.subtree_angmom[b] + np.cross(c - com, pb)
            for b, c, pb in zip(self.roots, coms, p, strict=True)
        )
        return {"com": com, "h": np.concatenate([sum(p), L])}
