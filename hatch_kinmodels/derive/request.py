"""What to generate for one robot: the single input of derivation and emission."""

from __future__ import annotations

from dataclasses import dataclass

from ..model import RobotModel
from ..model.transforms import Matrix4, Vector3
from .kinds import closure

DEFAULT_GRAVITY: Vector3 = (0.0, 0.0, -9.81)


@dataclass(frozen=True)
class ModelRequest:
    """One robot model module to derive and emit.

    ``tcp`` is a fixed tool frame ``T_tip_tool`` appended to the chain at build
    time (the module's pose, Jacobian and payload frame are then the tool's).
    ``gravity_vector`` is in the base frame. ``prefix`` goes in front of the name
    in the seed-compatible function names (``kinmodel_<prefix><name>``).
    ``sources`` lists every input file as (name relative to the spec, sha256); the
    first is the description. No absolute path ever goes in here. ``kinds`` are the
    names of the model kinds to build (``derive.kinds``: kinematics, gravity,
    dynamics), closed over what each requires (dynamics brings gravity). ``armature``
    holds a rotor inertia per joint variable added on M's diagonal (on top of each
    joint's own ``Joint.armature``). ``frames`` are links whose poses and Jacobians the
    module reports besides the tip's (their paths add joint variables).
    """

    name: str
    model: RobotModel
    base: str
    tip: str
    description: str = ""
    kinds: frozenset[str] = frozenset({"kinematics", "gravity"})
    gravity_vector: Vector3 = DEFAULT_GRAVITY
    tcp: Matrix4 | None = None
    include_link_masses: bool = True
    prefix: str = ""
    sources: tuple[tuple[str, str], ...] = ()
    armature: tuple[float, ...] = ()
    frames: tuple[str, ...] = ()
    ik_free: tuple[str, ...] = ()
    """Joint variables ``ik`` holds as parameters (``[ik] free``)."""
    floating: bool = False
    """The base moves freely in the world (``derive.floating``): ``q`` starts with its
    position and quaternion, the velocities with its twist in the base frame, and
    ``gravity_vector`` is in the world frame."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "kinds", closure(self.kinds))  # also refuses unknown kinds

    @property
    def variables(self) -> tuple[str, ...]:
        """The module's joint variables (``JOINT_NAMES``), in the derivation's order."""
        return tuple(self.model.select(self.base, self.tip, self.frames).variables)

    def has(self, kind: str) -> bool:
        """Whether the module holds kind ``kind``."""
        return kind in self.kinds
