"""Test helpers for the symbolic and generated-model tests: robots and references.

Random robot trees built directly as ``RobotModel`` objects (arbitrary axes,
prismatic joints, mimic joints, pivots, branches carried by chain joints, links
past the tip), a Panda-like arm written from the published kinematic parameters,
and writers to URDF / MJCF text so Pinocchio and MuJoCo can serve as independent
references. Only the writers' output is fed to those libraries.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hatch_kinmodels.model import Joint, Link, Mimic, RobotModel
from hatch_kinmodels.model.transforms import (
    as_matrix4,
    make_transform,
    matrix_to_quat,
    matrix_to_rpy,
    quat_to_matrix,
    rpy_to_matrix,
)

HALF_PI = math.pi / 2


def seeds(inner: int, total: int) -> list:
    """Seeds ``0 .. total-1`` for a parametrised test of random robots: the first ``inner``
    run in the inner loop, the others (marked ``seeds``) only in the full suite."""
    more = [pytest.param(seed, marks=pytest.mark.seeds) for seed in range(inner, total)]
    return [*range(inner), *more]


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    return quat_to_matrix(q / np.linalg.norm(q))


def _random_axis(rng: np.random.Generator, general: bool) -> tuple[float, float, float]:
    if general and rng.random() < 0.6:
        a = rng.normal(size=3)
        a = a / np.linalg.norm(a)
        return (float(a[0]), float(a[1]), float(a[2]))
    axis = [0.0, 0.0, 0.0]
    axis[int(rng.integers(3))] = float(rng.choice([-1.0, 1.0]))
    return tuple(axis)  # type: ignore[return-value]


def _random_origin(rng: np.random.Generator, general: bool) -> np.ndarray:
    p = rng.uniform(-0.3, 0.3, size=3)
    if general and rng.random() < 0.6:
        return make_transform(_random_rotation(rng), p)
    rpy = rng.integers(-2, 3, size=3) * HALF_PI
    return make_transform(rpy_to_matrix(rpy), p)


def _random_link(rng: np.random.Generator, name: str, massless: float = 0.0) -> Link:
    if rng.random() < massless:
        return Link(name)
    d = rng.uniform(0.01, 0.02, size=3)
    return Link(
        name,
        mass=float(rng.uniform(0.2, 3.0)),
        com=tuple(float(v) for v in rng.uniform(-0.1, 0.1, size=3)),  # type: ignore[arg-type]
        inertia=((d[0], 0.0, 0.0), (0.0, d[1], 0.0), (0.0, 0.0, d[2])),
    )


def random_model(
    seed: int,
    n: int = 6,
    branches: int = 3,
    *,
    general: bool = True,
    prismatic: bool = True,
    mimic: bool = True,
    pivots: bool = False,
    fixed: bool = True,
    massless: float = 0.0,
    name: str = "rand",
) -> tuple[RobotModel, str, str]:
    """A random tree and its (base, tip): a chain of ``n`` movable joints from ``world``.

    ``pivots`` adds joint pivots and references (MJCF-style; not URDF-representable).
    Every link but the root has a mass unless ``massless`` (a probability) says otherwise.
    """
    rng = np.random.default_rng(seed)
    links = [Link("world")]
    joints: list[Joint] = []
    counter = [0]

    def new_joint(parent: str, kind: str, mimic_of: Joint | None = None) -> Joint:
        i = counter[0]
        counter[0] += 1
        child = f"l{i}"
        links.append(_random_link(rng, child, massless))
        lower, upper = (-math.inf, math.inf) if kind == "continuous" else (-2.5, 2.5)
        ref = float(rng.uniform(-0.5, 0.5)) if pivots and kind != "fixed" else 0.0
        pivot = (
            tuple(float(v) for v in rng.uniform(-0.1, 0.1, size=3))
            if pivots and kind != "fixed"
            else (0.0, 0.0, 0.0)
        )
        m = None
        if mimic_of is not None:
            m = Mimic(mimic_of.name, float(rng.uniform(-1.5, 1.5)), float(rng.uniform(-0.3, 0.3)))
        joint = Joint(
            name=f"j{i}",
            type=kind,  # type: ignore[arg-type]
            parent=parent,
            child=child,
            origin=as_matrix4(_random_origin(rng, general)),
            axis=_random_axis(rng, general),
            pivot=pivot,  # type: ignore[arg-type]
            reference=ref,
            lower=lower,
            upper=upper,
            mimic=m,
        )
        joints.append(joint)
        return joint

    def kind() -> str:
        r = rng.random()
        if prismatic and r < 0.25:
            return "prismatic"
        return "continuous" if r < 0.4 else "revolute"

    parent = "world"
    chain_links = []
    movable: list[Joint] = []
    while len(movable) < n:
        if fixed and rng.random() < 0.25:
            parent = new_joint(parent, "fixed").child
            chain_links.append(parent)
            continue
        leader = None
        if mimic and movable and rng.random() < 0.2:
            leader = movable[int(rng.integers(len(movable)))]
            if leader.mimic is not None:
                leader = None
        k = kind()
        if leader is not None:
            k = "prismatic" if leader.type == "prismatic" and prismatic else k
        j = new_joint(parent, k, leader)
        movable.append(j)
        parent = j.child
        chain_links.append(parent)
    tip = parent
    # past the tip: a fixed flange and a movable finger
    flange = new_joint(tip, "fixed").child
    new_joint(flange, kind(), None)
    # off-chain branches carried by chain joints (some with mimic followers)
    for _ in range(branches):
        at = chain_links[int(rng.integers(len(chain_links)))]
        leader = movable[int(rng.integers(len(movable)))] if mimic and rng.random() < 0.3 else None
        if leader is not None and leader.mimic is not None:
            leader = None
        b = new_joint(at, "fixed" if rng.random() < 0.3 else kind(), leader)
        if rng.random() < 0.5:
            new_joint(b.child, kind())
    model = RobotModel(name=name, source=f"{name}.urdf", links=tuple(links), joints=tuple(joints))
    return model, "world", tip


def panda_model() -> tuple[RobotModel, str, str]:
    """A Franka-Panda-like arm from its published kinematic parameters (plausible masses)."""
    d1, d3, d5, a4, a5, a7, d_f = 0.333, 0.316, 0.384, 0.0825, -0.0825, 0.088, 0.107
    spec = [  # (xyz, rpy)
        ((0.0, 0.0, d1), (0.0, 0.0, 0.0)),
        ((0.0, 0.0, 0.0), (-HALF_PI, 0.0, 0.0)),
        ((0.0, -d3, 0.0), (HALF_PI, 0.0, 0.0)),
        ((a4, 0.0, 0.0), (HALF_PI, 0.0, 0.0)),
        ((a5, d5, 0.0), (-HALF_PI, 0.0, 0.0)),
        ((0.0, 0.0, 0.0), (HALF_PI, 0.0, 0.0)),
        ((a7, 0.0, 0.0), (HALF_PI, 0.0, 0.0)),
    ]
    lower = (-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973)
    upper = (2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973)
    masses = (4.97, 0.646, 3.228, 3.587, 1.225, 1.666, 0.735, 0.73)
    coms = (
        (0.0036, 0.0379, -0.0249),
        (-0.0032, -0.0708, 0.0234),
        (0.0275, 0.0391, -0.0665),
        (-0.0532, 0.1048, 0.0274),
        (-0.0118, 0.0432, -0.0410),
        (0.0601, -0.0148, 0.0105),
        (0.0105, 0.0042, 0.0616),
        (0.0, 0.0, 0.0),
    )
    links = [Link("panda_link0")]
    joints = []
    for i, ((xyz, rpy), lo, hi) in enumerate(zip(spec, lower, upper, strict=True)):
        links.append(
            Link(
                f"panda_link{i + 1}",
                masses[i],
                coms[i],
                ((0.01, 0.0, 0.0), (0.0, 0.012, 0.0), (0.0, 0.0, 0.015)),
            )
        )
        joints.append(
            Joint(
                name=f"panda_joint{i + 1}",
                type="revolute",
                parent=f"panda_link{i}",
                child=f"panda_link{i + 1}",
                origin=as_matrix4(make_transform(rpy_to_matrix(rpy), xyz)),
                axis=(0.0, 0.0, 1.0),
                lower=lo,
                upper=hi,
            )
        )
    links.append(
        Link("panda_link8", 0.73, (0.0, 0.0, 0.03), ((0.001, 0, 0), (0, 0.001, 0), (0, 0, 0.001)))
    )
    joints.append(
        Joint(
            "panda_joint8",
            "fixed",
            "panda_link7",
            "panda_link8",
            origin=as_matrix4(make_transform(None, (0.0, 0.0, d_f))),
        )
    )
    model = RobotModel("panda", "panda.urdf", tuple(links), tuple(joints))
    return model, "panda_link0", "panda_link8"


# -- writers -----------------------------------------------------------------------


def _f(values) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(values))


def to_urdf(model: RobotModel) -> str:
    """URDF text of a model without pivots/references; mimic tags dropped (set q by hand)."""
    out = [f'<robot name="{model.name}">']
    for link in model.links:
        out.append(f'  <link name="{link.name}">')
        if link.mass > 0 or np.any(link.inertia):
            i = np.asarray(link.inertia, dtype=float).tolist()
            out.append(
                f'    <inertial><origin xyz="{_f(link.com)}" rpy="0 0 0"/>'
                f'<mass value="{link.mass!r}"/><inertia ixx="{i[0][0]!r}" ixy="{i[0][1]!r}" '
                f'ixz="{i[0][2]!r}" iyy="{i[1][1]!r}" iyz="{i[1][2]!r}" izz="{i[2][2]!r}"/>'
                "</inertial>"
            )
        out.append("  </link>")
    for j in model.joints:
        assert not any(j.pivot) and j.reference == 0.0
        o = np.asarray(j.origin)
        kind = "revolute" if j.type == "continuous" else j.type
        out.append(f'  <joint name="{j.name}" type="{kind}">')
        out.append(f'    <parent link="{j.parent}"/><child link="{j.child}"/>')
        out.append(f'    <origin xyz="{_f(o[:3, 3])}" rpy="{_f(matrix_to_rpy(o[:3, :3]))}"/>')
        if j.movable:
            out.append(f'    <axis xyz="{_f(j.axis)}"/>')
            out.append('    <limit lower="-100" upper="100" effort="1" velocity="1"/>')
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out)


def to_mjcf(model: RobotModel) -> str:
    """MJCF text: one body per link (root = worldbody), joint pos = pivot, ref = reference."""
    out = ['<mujoco model="m">', '  <compiler angle="radian" autolimits="true"/>', "  <worldbody>"]

    def body(link_name: str, depth: int) -> None:
        pad = "  " * depth
        for j in model.child_joints(link_name):
            o = np.asarray(j.origin)
            quat = matrix_to_quat(o[:3, :3])
            child = model.link(j.child)
            out.append(f'{pad}<body name="{child.name}" pos="{_f(o[:3, 3])}" quat="{_f(quat)}">')
            if child.mass > 0:
                d = np.diag(np.asarray(child.inertia))
                out.append(
                    f'{pad}  <inertial pos="{_f(child.com)}" mass="{child.mass!r}" '
                    f'diaginertia="{_f(d)}"/>'
                )
            if j.movable:
                kind = "slide" if j.type == "prismatic" else "hinge"
                out.append(
                    f'{pad}  <joint name="{j.name}" type="{kind}" pos="{_f(j.pivot)}" '
                    f'axis="{_f(j.axis)}" ref="{j.reference!r}"/>'
                )
            body(child.name, depth + 1)
            out.append(f"{pad}</body>")

    body(model.root, 2)
    out += ["  </worldbody>", "</mujoco>"]
    return "\n".join(out)


# -- references --------------------------------------------------------------------


def moving_joints(model: RobotModel, variables, base: str | None = None) -> list[Joint]:
    """Every joint the ``variables`` move: the movable joints below ``base`` (default: the
    root) whose (root) mimic leader is one of them, on a chain or not."""
    names = set(variables)
    below = set(model.subtree(model.root if base is None else base)[1:])  # strictly below
    out = []
    for joint in model.joints:
        if joint.movable and joint.child in below:
            leader = model.mimic_root(joint)[0] if joint.mimic else joint.name
            if leader in names:
                out.append(joint)
    return out


def full_values(model: RobotModel, chain, variables, q) -> dict[str, float]:
    """Values of the joints the variables ``q`` move below the chain's base (mimic
    applied). Every other joint stays at its reference, as the generated models hold them.
    """
    given = dict(zip(variables, (float(v) for v in q), strict=True))
    values = model.joint_values(given)
    base = chain[0].parent if chain else model.root
    return {j.name: values[j.name] for j in moving_joints(model, variables, base)}


class _ChainReference:
    """What both references share: the chain, its variables, mimic bookkeeping."""

    def __init__(self, model: RobotModel, base: str, tip: str, variables, gravity) -> None:
        self.robot = model
        self.variables = tuple(variables)
        self.chain = model.path(base, tip)
        self.moving = moving_joints(model, self.variables, base)
        self.gravity = np.asarray(gravity, dtype=float)

    def _dof(self, joint_name: str) -> int:
        """The reference's velocity index of a joint."""
        raise NotImplementedError

    def _combine(self, per_dof: np.ndarray) -> np.ndarray:
        """Sum per-dof columns into the variables with the mimic multipliers (every joint a
        variable moves, on the chain or not)."""
        out = np.zeros((*per_dof.shape[:-1], len(self.variables)))
        index = {v: i for i, v in enumerate(self.variables)}
        for joint in self.moving:
            leader, mult, _ = (
                self.robot.mimic_root(joint) if joint.mimic else (joint.name, 1.0, 0.0)
            )
            out[..., index[leader]] += mult * per_dof[..., self._dof(joint.name)]
        return out


class MujocoRef(_ChainReference):
    """MuJoCo as the reference: pose, Jacobian (at the tip body origin), gravity.

    ``xml`` is the description MuJoCo reads (MJCF, or URDF with a <mujoco> tag);
    default: ``to_mjcf(model)``. Joint and body names follow the loaders' rule for
    unnamed elements (``joint<id>``, ``body<id>``). The base's orientation in the
    world rotates the results into the base frame.
    """

    def __init__(
        self, model: RobotModel, base: str, tip: str, variables, xml=None, gravity=(0.0, 0.0, -9.81)
    ) -> None:
        import mujoco

        from tests.helpers.random_files import body_names, joint_names

        super().__init__(model, base, tip, variables, gravity)
        self.mj = mujoco
        self.m = mujoco.MjModel.from_xml_string(to_mjcf(model) if xml is None else xml)
        self.d = mujoco.MjData(self.m)
        self.joint_id = {n: j for j, n in enumerate(joint_names(self.m))}
        bodies = {n: b for b, n in enumerate(body_names(self.m))}
        bodies.setdefault(model.root, 0)
        self.base = bodies[base]
        self.tip = bodies[tip]

    def _set(self, q) -> None:
        values = full_values(self.robot, self.chain, self.variables, q)
        self.d.qpos[:] = self.m.qpos0
        for name, v in values.items():
            self.d.qpos[self.m.jnt_qposadr[self.joint_id[name]]] = v
        self.d.qvel[:] = 0.0

    def _dof(self, joint_name: str) -> int:
        return int(self.m.jnt_dofadr[self.joint_id[joint_name]])

    def _pose(self, b: int) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = self.d.xmat[b].reshape(3, 3)
        T[:3, 3] = self.d.xpos[b]
        return T

    def fk_jacobian(self, q) -> tuple[np.ndarray, np.ndarray]:
        mj = self.mj
        self._set(q)
        mj.mj_kinematics(self.m, self.d)
        mj.mj_comPos(self.m, self.d)
        Tb, Tt = self._pose(self.base), self._pose(self.tip)
        jacp = np.zeros((3, self.m.nv))
        jacr = np.zeros((3, self.m.nv))
        mj.mj_jacBody(self.m, self.d, jacp, jacr, self.tip)
        Rb = Tb[:3, :3]
        J = np.vstack([Rb.T @ jacp, Rb.T @ jacr])
        return np.linalg.inv(Tb) @ Tt, self._combine(J)

    def gravity_torques(self, q) -> np.ndarray:
        mj = self.mj
        self._set(q)
        mj.mj_kinematics(self.m, self.d)
        Rb = self._pose(self.base)[:3, :3]
        self.m.opt.gravity[:] = Rb @ self.gravity
        # qfrc_bias at zero velocity, without factorising the (possibly singular) mass matrix
        mj.mj_comPos(self.m, self.d)
        mj.mj_comVel(self.m, self.d)
        bias = np.zeros(self.m.nv)
        mj.mj_rne(self.m, self.d, 0, bias)
        return self._combine(bias)

    gravity_at = gravity_torques


def pinocchio_q(pin, m, values) -> np.ndarray:
    """Pinocchio's configuration vector of model ``m`` holding joint ``values`` (name ->
    value; a continuous joint is (cos, sin) in Pinocchio), neutral elsewhere."""
    out = pin.neutral(m)
    for name, v in values.items():
        joint = m.joints[m.getJointId(name)]
        if joint.nq == 2:  # continuous joint: (cos, sin)
            out[joint.idx_q : joint.idx_q + 2] = (math.cos(v), math.sin(v))
        else:
            out[joint.idx_q] = v
    return out


class PinocchioRef(_ChainReference):
    """Pinocchio as the reference (URDF models): pose, Jacobian, gravity.

    ``xml`` is URDF text (default ``to_urdf(model)``); mimic tags are ignored by
    Pinocchio here, so followers are set by hand like every other chain joint.
    """

    def __init__(
        self, model: RobotModel, base: str, tip: str, variables, xml=None, gravity=(0.0, 0.0, -9.81)
    ) -> None:
        import pinocchio as pin

        super().__init__(model, base, tip, variables, gravity)
        self.pin = pin
        self.m = pin.buildModelFromXML(to_urdf(model) if xml is None else xml)
        self.d = self.m.createData()
        self.base = self.m.getFrameId(base)
        self.tip = self.m.getFrameId(tip)

    def _q(self, q) -> np.ndarray:
        return pinocchio_q(self.pin, self.m, full_values(self.robot, self.chain, self.variables, q))

    def _dof(self, joint_name: str) -> int:
        return int(self.m.joints[self.m.getJointId(joint_name)].idx_v)

    def fk_jacobian(self, q) -> tuple[np.ndarray, np.ndarray]:
        pin = self.pin
        qq = self._q(q)
        pin.forwardKinematics(self.m, self.d, qq)
        pin.updateFramePlacements(self.m, self.d)
        T_w_base = self.d.oMf[self.base].homogeneous
        T_w_tip = self.d.oMf[self.tip].homogeneous
        J = pin.computeFrameJacobian(self.m, self.d, qq, self.tip, pin.LOCAL_WORLD_ALIGNED)
        Rb = T_w_base[:3, :3]
        J = np.vstack([Rb.T @ J[:3], Rb.T @ J[3:]])
        return np.linalg.inv(T_w_base) @ T_w_tip, self._combine(J)

    def gravity_torques(self, q) -> np.ndarray:
        pin = self.pin
        qq = self._q(q)
        pin.forwardKinematics(self.m, self.d, qq)
        pin.updateFramePlacements(self.m, self.d)
        Rb = self.d.oMf[self.base].rotation
        self.m.gravity.linear = Rb @ self.gravity
        return self._combine(pin.computeGeneralizedGravity(self.m, self.d, qq))


# -- generated modules ---------------------------------------------------------------


def import_source(source: str, path: Path, name: str = "genmod"):
    """Write ``source`` to ``path`` and import it as module ``name``."""
    path.write_text(source, encoding="utf-8")
    return import_path(path, name)


def python_module(request: Any, folder: Path, name: str | None = None, derivation: Any = None):
    """The Python module of ``request`` (from ``derivation`` when given), written to
    ``folder`` and imported as ``name`` (default: the request's name)."""
    from hatch_kinmodels.emit import emit_module

    name = request.name if name is None else name
    return import_source(emit_module(request, derivation), folder / f"{name}.py", name)


def generate_module(
    folder: Path, model: RobotModel, base: str, tip: str, name: str, frames=(), **fields
):
    """The Python module of the request ``name`` for ``model`` from ``base`` to ``tip`` and
    ``frames`` (``fields``: the request's other fields), written to ``folder`` and imported."""
    from hatch_kinmodels.derive import ModelRequest

    request = ModelRequest(name=name, model=model, base=base, tip=tip, frames=frames, **fields)
    return python_module(request, folder)


def assert_batch_is_its_rows(mod, calls, atol: float = 1e-12) -> None:
    """Each ``(function name, batch arguments)`` of ``calls``: the batch's result has a row
    per configuration, each within ``atol`` of the call on that row's arguments alone."""
    for name, args in calls:
        f = getattr(mod, name)
        batch = f(*args)
        for k in range(len(args[0])):
            one = f(*(x[k] for x in args))
            assert batch.shape == (len(args[0]), *one.shape), name
            np.testing.assert_allclose(batch[k], one, rtol=0, atol=atol, err_msg=name)


def import_path(path: Path, name: str = "genmod"):
    """Import the file ``path`` as module ``name`` (not left in ``sys.modules``)."""
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.pop(name, None)
    spec.loader.exec_module(module)
    return module


def fd_jacobian(fk, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Central finite differences of the pose: linear rows from p, angular from R."""
    q = np.asarray(q, dtype=float)
    J = np.zeros((6, q.size))
    T0 = fk(q)
    for i in range(q.size):
        dq = np.zeros(q.size)
        dq[i] = h
        Tp, Tm = fk(q + dq), fk(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
        W = dR @ T0[:3, :3].T
        J[3:, i] = (W[2, 1], W[0, 2], W[1, 0])
    return J


def dh_standard_product(a, alpha, d, theta, q) -> np.ndarray:
    """The closed-form pose of a standard-DH chain: the product of
    ``Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``, written out entry by entry."""
    T = np.eye(4)
    for ai, al, di, th, qi in zip(a, alpha, d, theta, q, strict=True):
        ct, st = math.cos(th + qi), math.sin(th + qi)
        ca, sa = math.cos(al), math.sin(al)
        T = T @ np.array(
            [
                [ct, -st * ca, st * sa, ai * ct],
                [st, ct * ca, -ct * sa, ai * st],
                [0, sa, ca, di],
                [0, 0, 0, 1],
            ]
        )
    return T


def dh_robot(table: dict, *, name: str = "dh", source: str = "<dh>") -> RobotModel:
    """The RobotModel of a DH table given as a dict, read as specs and the seed read it."""
    from hatch_kinmodels.describe.dh import dh_model, read_dh_table
    from hatch_kinmodels.options import Where

    return dh_model(read_dh_table(table, Where(source)), name=name, source=source)


SHA = "ab" * 32
"""A stand-in sha256 of a description (64 lowercase hex digits)."""


def panda_request(**kwargs: Any) -> Any:
    """The ModelRequest of the Franka-like arm (``panda_model``) with a stand-in source."""
    from hatch_kinmodels.derive import ModelRequest

    model, base, tip = panda_model()
    return ModelRequest(
        "panda", model, base, tip, description="Franka-like arm",
        sources=(("descriptions/panda.urdf", SHA),), **kwargs,
    )  # fmt: skip


KINEMATICS = frozenset({"kinematics"})
GRAVITY = frozenset({"gravity"})
DYNAMICS = frozenset({"kinematics", "gravity", "dynamics"})
CORIOLIS = DYNAMICS | {"coriolis"}
"""Model kinds of a ModelRequest (``derive.kinds``): kinematics only, gravity only, with
dynamics, with the Coriolis matrix too."""
