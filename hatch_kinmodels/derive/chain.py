"""The subtree from base to tip (and frames) as the derivations see it: a tree of steps.

:func:`plan_chain` folds fixed joints, held joints, pivots and the tcp into numeric
transforms between the moving joints, so each derivation walks one ``Step`` per moving
joint, parents first: ``T_parent_frame = P @ motion(axis, value)``, with the frame's
origin on the pivot. A chain is the tree whose steps each follow the one before.
:class:`Trig` binds each joint's cosine and sine (or displacement) once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import DescriptionError
from ..model import MOVABLE_TYPES, Joint, RobotModel
from ..model.floats import matmul
from ..model.transforms import translation
from .request import ModelRequest
from .symbols import Bindings, nmul, num, smat, trivial

__all__ = [
    "Plan",
    "Step",
    "Target",
    "Trig",
    "apply_motion",
    "let3",
    "motion_terms",
    "plan_chain",
    "rotate_by_motion",
    "transform",
]


@dataclass(frozen=True)
class Step:
    """One moving joint: ``T_parent_frame = P @ motion``; the frame's origin on the pivot.

    ``parent`` is the step whose frame ``P`` starts from (-1: the base frame).
    """

    joint: Joint
    index: int  # moving joint number j (c<j>, s<j>, d<j>)
    variable: int  # index into q of its (root) leader
    multiplier: float  # d value / d q[variable]
    P: np.ndarray  # numeric 4x4 from the parent step's frame to the joint frame at the pivot
    axis: tuple[float, float, float]
    parent: int = -1


@dataclass(frozen=True)
class Target:
    """A frame the module reports: ``T_base_frame = T_base_step @ rest`` (step -1: base)."""

    name: str
    step: int
    rest: np.ndarray


@dataclass(frozen=True)
class Plan:
    """The moving joints as a tree (depth-first: parents before children) and the frames.

    ``rest`` and ``tip_step`` place the tip (with the tcp); ``frames`` are the extra
    frames the spec asks for, in its order.
    """

    variables: tuple[str, ...]
    steps: tuple[Step, ...]
    rest: np.ndarray
    tip_step: int = -1
    frames: tuple[Target, ...] = ()
    q_index: tuple[int, ...] = ()
    """Where each variable starts in the joints' part of ``q`` (a ball joint takes 4)."""
    v_index: tuple[int, ...] = ()
    """Where each variable starts in the joints' part of a velocity (a ball joint takes 3)."""
    nq: int = 0
    """Entries of the joints' part of ``q``."""
    nv: int = 0
    """Entries of the joints' part of a velocity."""

    def path(self, step: int) -> list[int]:
        """The steps from the base to ``step`` (inclusive), root first."""
        out = []
        while step >= 0:
            out.append(step)
            step = self.steps[step].parent
        return out[::-1]

    @property
    def tip_path(self) -> tuple[Step, ...]:
        """The steps from the base to the tip, in order: the chain."""
        return tuple(self.steps[i] for i in self.path(self.tip_step))


def plan_chain(request: ModelRequest) -> Plan:
    """Fold fixed and held joints, pivots and the tcp into numeric transforms between the
    moving joints (the steps) and from them to the tip and the frames."""
    model = request.model
    selection = model.select(request.base, request.tip, request.frames)
    for joint in selection.moving:
        if joint.type not in MOVABLE_TYPES:
            raise DescriptionError(
                f"{model.source}: joint {joint.name!r} has type {joint.type!r}, which cannot be "
                "modelled on a chain; use revolute, continuous, prismatic or fixed"
            )
    var_index = {name: i for i, name in enumerate(selection.variables)}
    step_of = {joint.name: i for i, joint in enumerate(selection.moving)}

    def above(link: str) -> tuple[int, np.ndarray]:
        """The nearest step above ``link`` (-1: the base) and the transform from that
        step's frame (at its pivot) to ``link``'s frame."""
        joints: list[Joint] = []
        name = link
        while name != request.base:
            joint = model.parent_joint(name)
            assert joint is not None  # select() checked the link is below the base
            if joint.name in step_of:
                break
            joints.append(joint)
            name = joint.parent
        parent = step_of[joint.name] if name != request.base else -1
        pending = np.eye(4)
        if parent >= 0:
            pivot = np.asarray(selection.moving[parent].pivot, dtype=float)
            pending = translation(-pivot) if pivot.any() else np.eye(4)
        for joint in reversed(joints):
            pending = matmul(pending, joint.transform())
        return parent, pending

    steps: list[Step] = []
    for joint in selection.moving:
        parent, pending = above(joint.parent)
        pivot = np.asarray(joint.pivot, dtype=float)
        P = matmul(pending, joint.origin)
        if pivot.any():
            P = matmul(P, translation(pivot))
        if joint.mimic is not None:
            leader, mult, _ = model.mimic_root(joint)
        else:
            leader, mult = joint.name, 1.0
        steps.append(
            Step(
                joint=joint,
                index=len(steps),
                variable=var_index[leader],
                multiplier=mult,
                P=P,
                axis=tuple(float(a) for a in joint.axis),  # type: ignore[arg-type]
                parent=parent,
            )
        )
    tip_step, rest = above(request.tip)
    if request.tcp is not None:
        rest = matmul(rest, request.tcp)
    frames = tuple(Target(name, *above(name)) for name in request.frames)
    q_index, v_index, nq, nv = [], [], 0, 0
    for name in selection.variables:
        joint = model.joint(name)
        q_index.append(nq)
        v_index.append(nv)
        nq, nv = nq + joint.nq, nv + joint.nv
    return Plan(
        selection.variables, tuple(steps), rest, tip_step, frames, tuple(q_index),
        tuple(v_index), nq, nv,
    )  # fmt: skip


def _joint_value(model: RobotModel, step: Step, q):
    """``value - reference`` of the step's joint as a sympy expression in q (``q`` holds
    one symbol per variable)."""
    joint = step.joint
    if joint.mimic is not None:
        _, mult, off = model.mimic_root(joint)
        return num(mult) * q[step.variable] + num(off - joint.reference)
    return q[step.variable] - num(joint.reference)


def motion_terms(axis: Sequence[float]):
    """Rodrigues ``R = A + B cos + C sin`` as three exact numeric 3x3 matrices."""
    k = np.asarray(axis, dtype=float)
    kk = np.outer(k, k)
    skew = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return kk, np.eye(3) - kk, skew


def rotate_by_motion(b: Bindings, R, A, B, C, c, s):
    """``R @ (A + B c + C s)`` collected as ``R@A + c (R@B) + s (R@C)``, entries bound."""
    import sympy as sp

    RA, RB, RC = R * smat(A), R * smat(B), R * smat(C)
    return sp.Matrix(3, 3, [b.let(RA[i] + c * RB[i] + s * RC[i]) for i in range(9)])


def transform(b: Bindings, T, P: np.ndarray):
    """``T @ P`` for numeric P, entries bound."""
    import sympy as sp

    out = T * smat(P)
    return sp.Matrix(4, 4, [b.let(e) if i < 12 else e for i, e in enumerate(out)])


def let3(b: Bindings, v):
    """A 3-vector with its entries bound."""
    import sympy as sp

    return sp.Matrix(3, 1, [b.let(e) for e in v])


def apply_motion(b: Bindings, motion, v, transpose: bool):
    """``(A + B c + C s) v`` (or the transpose), entries bound."""
    import sympy as sp

    A, B, C, c, s = motion
    if transpose:
        A, B, C = A.T, B.T, C.T
    Av, Bv, Cv = nmul(A, v), nmul(B, v), nmul(C, v)
    return sp.Matrix(3, 1, [b.let(Av[i] + c * Bv[i] + s * Cv[i]) for i in range(3)])


class Trig:
    """Binds each movable joint's cos/sin (or displacement) once, on first use; a ball
    joint's rotation (its nine entries, from its quaternion) likewise.

    ``q`` holds the joints' configuration symbols; ``q_index`` where each variable starts
    in it (default: one symbol each)."""

    def __init__(self, b: Bindings, model: RobotModel, q, q_index=None) -> None:
        self.b, self.model = b, model
        self.q_all = tuple(q)
        self.q_index = tuple(range(len(q))) if q_index is None else tuple(q_index)
        self.q = tuple(self.q_all[k] if k < len(self.q_all) else None for k in self.q_index)
        self._done: dict[int, tuple[object, ...]] = {}

    def rotation(self, step: Step):
        """The bound 3x3 rotation of a ball joint (its quaternion ``x, y, z, w``)."""
        from .floating import quaternion_rotation

        if step.index not in self._done:
            start = self.q_index[step.variable]
            quat = self.q_all[start : start + 4]
            R = quaternion_rotation(self.b, quat, 9 * step.index, "rb")
            self._done[step.index] = (R,)
        return self._done[step.index][0]

    def __call__(self, step: Step):
        import sympy as sp

        if step.joint.ball:
            return (self.rotation(step),)
        if step.index not in self._done:
            value = _joint_value(self.model, step, self.q)
            if step.joint.revolute:
                c = self.b.bind(f"c{step.index}", sp.cos(value))
                s = self.b.bind(f"s{step.index}", sp.sin(value))
                self._done[step.index] = (c, s)
            else:
                d = value if trivial(value) else self.b.bind(f"d{step.index}", value)
                self._done[step.index] = (d,)
        return self._done[step.index]
