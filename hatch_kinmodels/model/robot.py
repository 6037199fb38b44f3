"""The robot model: frozen dataclasses every later stage works from.

A ``RobotModel`` is a tree of links joined by joints, read exactly from a URDF,
MJCF or DH description (see ``hatch_kinmodels.describe``). It knows no file format
and no sympy.

Frames and conventions
----------------------
``T_a_b`` is the pose of frame ``b`` expressed in frame ``a``. For a joint::

    T_parent_child(q) = origin @ Tr(pivot) @ M(axis, q - reference) @ Tr(-pivot)

where ``M`` rotates about (revolute, continuous) or translates along (prismatic)
the unit ``axis``, both given in the joint frame ``origin``. URDF joints have
``pivot = 0`` and ``reference = 0``; an MJCF joint ``pos`` is the pivot and its
``qpos0`` (``ref``) the reference, so the joint variable is MuJoCo's qpos.
A fixed joint is ``origin``. Joints that are not on a chain are held at their
reference (URDF: zero; MJCF: qpos0).

A mimic joint's value is ``multiplier * q[leader] + offset``.

Joints a description has but this package cannot move (URDF floating and planar,
MJCF ball and free) are kept as ``fixed`` joints held at their reference pose, with
``held`` naming the description's type; they are right off a chain, and
``RobotModel.chain`` refuses a chain through one, naming it.
Link mass properties (``com``, ``inertia``) are in the link frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np

from ..errors import DescriptionError
from .floats import matmul
from .transforms import IDENTITY4, Matrix4, Vector3, axis_angle_matrix, translation

JointType = Literal["revolute", "continuous", "prismatic", "fixed", "ball"]
JOINT_TYPES: tuple[str, ...] = ("revolute", "continuous", "prismatic", "fixed", "ball")
MOVABLE_TYPES: tuple[str, ...] = ("revolute", "continuous", "prismatic", "ball")

_ZERO3: Vector3 = (0.0, 0.0, 0.0)
_ZERO33: tuple[Vector3, Vector3, Vector3] = (_ZERO3, _ZERO3, _ZERO3)


def _names(items: list[str] | tuple[str, ...], limit: int = 12) -> str:
    """Valid choices for an error message, cut after ``limit``."""
    shown = ", ".join(items[:limit])
    return shown + (f", ... ({len(items)} in all)" if len(items) > limit else "")


def _quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """The rotation of the normalised quaternion (x, y, z, w)."""
    s = 2.0 / (x * x + y * y + z * z + w * w)
    return np.array(
        [
            [1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
            [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
            [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)],
        ]
    )


def _floating_hint(joint: Joint) -> str:
    """For a free or floating joint in the way: how its body becomes a floating base."""
    if joint.held not in ("free", "floating"):
        return ""
    return f" (a floating base on {joint.child!r}: `floating = true`)"


@dataclass(frozen=True)
class Mimic:
    """The joint follows ``leader``: value = multiplier * q[leader] + offset."""

    leader: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Link:
    """A rigid body; ``com`` and ``inertia`` (3x3, about the com) in the link frame."""

    name: str
    mass: float = 0.0
    com: Vector3 = _ZERO3
    inertia: tuple[Vector3, Vector3, Vector3] = _ZERO33

    @property
    def inert(self) -> bool:
        """True when the link resists no motion: no mass and no rotational inertia (an
        inertia counts whatever the mass, as in Pinocchio and MuJoCo)."""
        return self.mass == 0.0 and not any(map(any, self.inertia))


@dataclass(frozen=True)
class Joint:
    """A joint between two links; see the module docstring for the transform."""

    name: str
    type: JointType
    parent: str
    child: str
    origin: Matrix4 = IDENTITY4
    axis: Vector3 = (1.0, 0.0, 0.0)
    pivot: Vector3 = _ZERO3
    reference: float = 0.0
    lower: float = -math.inf
    upper: float = math.inf
    mimic: Mimic | None = None
    held: str | None = None
    """The description's type ("floating", "planar", "ball", "free") of a joint
    that is modelled as ``fixed`` at its reference; None for every other joint."""
    armature: float = 0.0
    """Rotor inertia reflected to the joint (kg m^2, or kg for a prismatic joint), added
    on the mass matrix's diagonal: MuJoCo's ``armature``."""

    @property
    def movable(self) -> bool:
        return self.type != "fixed"

    @property
    def revolute(self) -> bool:
        return self.type in ("revolute", "continuous")

    @property
    def ball(self) -> bool:
        """A ball joint (MJCF ``ball``, Pinocchio's spherical joint): three rotations about
        its pivot, a unit quaternion in ``q`` (4 entries) and the angular velocity in the
        child frame in a velocity (3 entries)."""
        return self.type == "ball"

    @property
    def nq(self) -> int:
        """Entries of this joint's variable in ``q``: 4 for a ball joint, else 1."""
        return 4 if self.ball else 1

    @property
    def nv(self) -> int:
        """Entries of this joint's variable in a velocity: 3 for a ball joint, else 1."""
        return 3 if self.ball else 1

    def transform(self, value: float | None = None) -> np.ndarray:
        """``T_parent_child`` at joint value ``value`` (default: the reference)."""
        t = np.array(self.origin, dtype=float)
        if not self.movable:
            return t
        if self.ball:  # at its reference (the identity) unless given a quaternion x, y, z, w
            if value is None or np.ndim(value) == 0:
                return t
            x, y, z, w = (float(v) for v in value)  # type: ignore[union-attr]
            motion = np.eye(4)
            motion[:3, :3] = _quaternion_matrix(x, y, z, w)
            pivot = np.asarray(self.pivot, dtype=float)
            motion = matmul(matmul(translation(pivot), motion), translation(-pivot))
            return matmul(t, motion)
        dq = 0.0 if value is None else float(value) - self.reference
        if self.revolute:
            motion = np.eye(4)
            motion[:3, :3] = axis_angle_matrix(self.axis, dq)
        else:
            motion = translation(np.asarray(self.axis) * dq)
        if any(self.pivot):
            pivot = translation(self.pivot)
            motion = matmul(matmul(pivot, motion), translation(-np.asarray(self.pivot)))
        return matmul(t, motion)


@dataclass(frozen=True)
class Chain:
    """The joints from ``base`` down to ``tip`` and the variables that move them.

    ``joints`` holds every joint on the path in order, fixed ones included.
    ``variables`` are the names of the independent joint variables, in chain
    order: a movable chain joint that is not a mimic follower, or the (root)
    leader of one that is, listed where it first matters.
    """

    base: str
    tip: str
    joints: tuple[Joint, ...]
    variables: tuple[str, ...]

    @property
    def movable(self) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if j.movable)


@dataclass(frozen=True)
class Selection:
    """What one model covers: the paths from ``base`` to ``tip`` and to every frame.

    ``variables`` are the independent joint variables, in depth-first order of the
    description (children in description order) over the union of the paths: a
    movable joint on a path that is not a mimic follower, or the root leader of one
    that is, where it first matters. ``moving`` holds every joint those variables move
    (on a path or not: a mimic leader off the paths, other followers), depth-first;
    every other joint is held at its reference. ``frames`` are as given.
    """

    base: str
    tip: str
    frames: tuple[str, ...]
    variables: tuple[str, ...]
    moving: tuple[Joint, ...]


@dataclass(frozen=True)
class RobotModel:
    """A validated tree of links and joints read from one description.

    ``source`` is the description's file name (never an absolute path) and is
    what error messages name. Construction validates the tree: unique names,
    one parent per link, no cycles, joints that name existing links, finite
    origins, unit axes, non-negative masses, mimic leaders that exist and do
    not loop.
    """

    name: str
    source: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    root: str = field(default="")

    def __post_init__(self) -> None:
        _validate(self)
        if not self.root:
            object.__setattr__(self, "root", self._find_root())

    # -- lookups -----------------------------------------------------------
    @cached_property
    def _links(self) -> dict[str, Link]:
        return {link.name: link for link in self.links}

    @cached_property
    def _joints(self) -> dict[str, Joint]:
        return {joint.name: joint for joint in self.joints}

    @cached_property
    def _parent_joint(self) -> dict[str, Joint]:
        return {joint.child: joint for joint in self.joints}

    @cached_property
    def _child_joints(self) -> dict[str, tuple[Joint, ...]]:
        children: dict[str, list[Joint]] = {link.name: [] for link in self.links}
        for joint in self.joints:
            children[joint.parent].append(joint)
        return {name: tuple(js) for name, js in children.items()}

    def link(self, name: str) -> Link:
        """The link ``name``; DescriptionError listing the links when there is none."""
        try:
            return self._links[name]
        except KeyError:
            raise DescriptionError(
                f"{self.source}: link {name!r} is not in the description; links are: "
                f"{_names([link.name for link in self.links])}"
            ) from None

    def joint(self, name: str) -> Joint:
        """The joint ``name``; DescriptionError listing the joints when there is none."""
        try:
            return self._joints[name]
        except KeyError:
            raise DescriptionError(
                f"{self.source}: joint {name!r} is not in the description; joints are: "
                f"{_names([joint.name for joint in self.joints])}"
            ) from None

    def parent_joint(self, link: str) -> Joint | None:
        """The joint whose child is ``link`` (None for the root)."""
        self.link(link)
        return self._parent_joint.get(link)

    def child_joints(self, link: str) -> tuple[Joint, ...]:
        """The joints whose parent is ``link``, in description order."""
        self.link(link)
        return self._child_joints[link]

    def subtree(self, link: str) -> tuple[str, ...]:
        """``link`` and every link below it, depth first in description order."""
        out: list[str] = []
        stack = [link]
        while stack:
            name = stack.pop()
            out.append(name)
            stack.extend(j.child for j in reversed(self.child_joints(name)))
        return tuple(out)

    def mimic_root(self, joint: Joint) -> tuple[str, float, float]:
        """(leader, multiplier, offset) of ``joint`` resolved to a joint that mimics nothing."""
        name, mult, off = joint.name, 1.0, 0.0
        current = joint
        while current.mimic is not None:
            m = current.mimic
            mult, off = mult * m.multiplier, off * m.multiplier + m.offset
            name = m.leader
            current = self.joint(name)
        # value(joint) = mult * q[name] + off
        return name, mult, off

    # -- chains ------------------------------------------------------------
    def path(self, base: str, tip: str) -> tuple[Joint, ...]:
        """The joints from ``base`` down to ``tip``; DescriptionError when tip is not below base."""
        self.link(base)
        self.link(tip)
        joints: list[Joint] = []
        name = tip
        while name != base:
            joint = self._parent_joint.get(name)
            if joint is None:
                raise DescriptionError(
                    f"{self.source}: link {tip!r} is not below link {base!r}; links below "
                    f"{base!r} are: {_names(list(self.subtree(base)[1:]) or ['(none)'])}"
                )
            joints.append(joint)
            name = joint.parent
        return tuple(reversed(joints))

    def chain(self, base: str, tip: str) -> Chain:
        """The chain from ``base`` to ``tip`` with its independent variables."""
        joints = self.path(base, tip)
        for joint in joints:
            if joint.held is not None:
                raise DescriptionError(
                    f"{self.source}: joint {joint.name!r} is a {joint.held} joint on the chain "
                    f"from {base!r} to {tip!r}; chains can hold revolute, continuous, prismatic "
                    f"and fixed joints only{_floating_hint(joint)}"
                )
        variables: dict[str, None] = {}  # ordered set: first occurrence wins
        for joint in joints:
            if not joint.movable:
                continue
            leader = self.mimic_root(joint)[0] if joint.mimic else joint.name
            variables.setdefault(leader, None)
        return Chain(base=base, tip=tip, joints=joints, variables=tuple(variables))

    def select(self, base: str, tip: str, frames: tuple[str, ...] = ()) -> Selection:
        """The subtree from ``base`` to ``tip`` and ``frames`` (see :class:`Selection`).

        DescriptionError when a target is not below ``base`` or is reached only through
        a joint that cannot move on a chain (floating, planar, ball, free).
        """
        on_paths: set[str] = {base}
        for target in (tip, *frames):
            for joint in self.path(base, target):
                if joint.held is not None:
                    what = "the chain" if target == tip else f"the path to frame {target!r}"
                    raise DescriptionError(
                        f"{self.source}: joint {joint.name!r} is a {joint.held} joint on "
                        f"{what} from {base!r}; paths can hold revolute, continuous, "
                        f"prismatic and fixed joints only{_floating_hint(joint)}"
                    )
                on_paths.add(joint.child)
        variables: dict[str, None] = {}  # ordered set: first occurrence wins
        below = self.subtree(base)
        for name in below:
            joint = self._parent_joint.get(name)
            if name == base or name not in on_paths or joint is None or not joint.movable:
                continue
            leader = self.mimic_root(joint)[0] if joint.mimic else joint.name
            variables.setdefault(leader, None)
        moving = []
        for name in below[1:]:
            joint = self._parent_joint[name]
            if joint.movable:
                leader = self.mimic_root(joint)[0] if joint.mimic else joint.name
                if leader in variables:
                    moving.append(joint)
        return Selection(base, tip, tuple(frames), tuple(variables), tuple(moving))

    # -- numeric kinematics (the reference the symbolic stage must agree with) ---
    def joint_values(self, values: Mapping[str, float]) -> dict[str, float]:
        """Values of every movable joint: given ones, mimic followers from their leaders,
        the rest at their reference."""
        out: dict[str, float] = {}
        for joint in self.joints:
            if not joint.movable:
                continue
            if joint.mimic is not None:
                leader, mult, off = self.mimic_root(joint)
                lead = values.get(leader, self._joints[leader].reference)
                out[joint.name] = mult * lead + off
            else:
                out[joint.name] = values.get(joint.name, joint.reference)
        return out

    def link_poses(self, values: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
        """``T_root_link`` of every link at the given joint values (others at reference)."""
        q = self.joint_values(values or {})
        poses = {self.root: np.eye(4)}
        for name in self.subtree(self.root):
            for joint in self._child_joints[name]:
                poses[joint.child] = matmul(poses[name], joint.transform(q.get(joint.name)))
        return poses

    def _find_root(self) -> str:
        roots = [link.name for link in self.links if link.name not in self._parent_joint]
        if len(roots) != 1:
            raise DescriptionError(
                f"{self.source}: the links must form one tree, but {len(roots)} links have no "
                f"parent: {_names(roots)}"
            )
        return roots[0]


def _finite(values: object) -> bool:
    return bool(np.all(np.isfinite(np.asarray(values, dtype=float))))


def _validate(model: RobotModel) -> None:
    """Raise DescriptionError naming the file and the offending link or joint."""
    src = model.source
    link_names: set[str] = set()
    for link in model.links:
        if link.name in link_names:
            raise DescriptionError(f"{src}: link {link.name!r} is defined twice")
        link_names.add(link.name)
        if not (math.isfinite(link.mass) and _finite(link.com) and _finite(link.inertia)):
            raise DescriptionError(
                f"{src}: link {link.name!r} has a non-finite mass, com or inertia"
            )
        if link.mass < 0:
            raise DescriptionError(f"{src}: link {link.name!r} has a negative mass {link.mass!r}")
    joint_names: set[str] = set()
    parent_of: dict[str, str] = {}
    for joint in model.joints:
        where = f"{src}: joint {joint.name!r}"
        if joint.name in joint_names:
            raise DescriptionError(f"{where} is defined twice")
        joint_names.add(joint.name)
        if joint.type not in JOINT_TYPES:
            raise DescriptionError(
                f"{where} has type {joint.type!r}; types that can be modelled are: "
                f"{', '.join(JOINT_TYPES)}"
            )
        for role, name in (("parent", joint.parent), ("child", joint.child)):
            if name not in link_names:
                raise DescriptionError(
                    f"{where} names {role} link {name!r}, which is not defined; links are: "
                    f"{_names(sorted(link_names))}"
                )
        if joint.child in parent_of:
            raise DescriptionError(
                f"{src}: link {joint.child!r} has two parents: joint {parent_of[joint.child]!r} "
                f"and joint {joint.name!r}"
            )
        parent_of[joint.child] = joint.name
        if not (_finite(joint.origin) and _finite(joint.pivot) and math.isfinite(joint.reference)):
            raise DescriptionError(f"{where} has a non-finite origin")
        if joint.movable:
            norm = math.sqrt(sum(a * a for a in joint.axis))
            if not math.isfinite(norm) or abs(norm - 1.0) > 1e-9:
                raise DescriptionError(
                    f"{where} has axis {joint.axis!r}; the model needs a unit axis"
                )
        if joint.held is not None and joint.type != "fixed":
            raise DescriptionError(f"{where} is held ({joint.held}) but has type {joint.type!r}")
        if any(math.isnan(v) for v in (joint.lower, joint.upper)):
            raise DescriptionError(f"{where} has a NaN limit")
        if not (math.isfinite(joint.armature) and joint.armature >= 0.0):
            raise DescriptionError(
                f"{where} has armature {joint.armature!r}; it must be a finite number >= 0"
            )
    # cycles: walk up from every link (in description order), each link once: O(n)
    child_to_parent = {j.child: j.parent for j in model.joints}
    acyclic: set[str] = set()
    for link in model.links:
        walked: list[str] = []
        on_walk: set[str] = set()
        name = link.name
        while name not in acyclic:
            if name in on_walk:
                raise DescriptionError(f"{src}: the joints form a cycle through link {name!r}")
            on_walk.add(name)
            walked.append(name)
            if name not in child_to_parent:
                break
            name = child_to_parent[name]
        acyclic.update(walked)
    # mimic
    by_name = {j.name: j for j in model.joints}
    for joint in model.joints:
        if joint.mimic is None:
            continue
        seen = {joint.name}
        current = joint
        while current.mimic is not None:
            leader = current.mimic.leader
            if leader not in by_name:
                raise DescriptionError(
                    f"{src}: joint {current.name!r} mimics joint {leader!r}, which is not defined"
                )
            if not by_name[leader].movable:
                raise DescriptionError(
                    f"{src}: joint {current.name!r} mimics joint {leader!r}, which is fixed"
                )
            if current.ball or by_name[leader].ball:
                raise DescriptionError(
                    f"{src}: joint {current.name!r} mimics joint {leader!r}; a ball joint can "
                    "neither mimic nor be mimicked"
                )
            if leader in seen:
                raise DescriptionError(f"{src}: mimic joints form a loop through joint {leader!r}")
            seen.add(leader)
            current = by_name[leader]
        if not (math.isfinite(joint.mimic.multiplier) and math.isfinite(joint.mimic.offset)):
            raise DescriptionError(f"{src}: joint {joint.name!r} has a non-finite mimic factor")
