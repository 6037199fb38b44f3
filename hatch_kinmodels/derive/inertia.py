"""What each movable joint carries rigidly: mass, first moment and inertia, numerically.

Group ``i`` belongs to the frame after step ``i`` (the frame at the pivot of that
joint, after its motion): every link reached from the joint's child without crossing
another movable chain joint. Off-chain joints are held at their reference, so their
links are rigid parts of the group; bodies past the tip are carried by the last joint.
Gravity needs the mass and first moment; dynamics also the rotational inertia about
the frame's origin. A link's rotational inertia counts whatever its mass, as in
Pinocchio and MuJoCo: a massless flange with a nonzero inertia still resists turning.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.floats import dot, matmul
from ..model.transforms import rotate_inertia, translation
from .chain import Plan
from .request import ModelRequest

__all__ = ["RigidGroup", "base_group", "rigid_groups"]


@dataclass(frozen=True)
class RigidGroup:
    """Links rigidly attached to one chain frame, in that frame.

    ``moment`` is the first moment (sum of ``m * com``); ``inertia`` the rotational
    inertia about the frame's origin (3x3, symmetric), ``sum(R I R^T + m K(com))`` with
    ``K(c) = (c . c) 1 - c c^T``.
    """

    mass: float
    moment: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """The centre of mass (a single massive link's own, exactly)."""
    inertia_com: tuple[tuple[float, float, float], ...] = ((0.0,) * 3,) * 3
    """The rotational inertia about ``com``: computed there, not shifted back from the
    origin, so a link's exact zeros stay exact."""


def _k(c: np.ndarray) -> np.ndarray:
    """``K(c) = (c . c) 1 - c c^T``: the inertia of a unit point mass at ``c``."""
    return dot(c, c) * np.eye(3) - np.outer(c, c)


def rigid_groups(request: ModelRequest, plan: Plan) -> list[RigidGroup]:
    """The rigid group of every step of ``plan`` (see the module docstring)."""
    chain_movable = frozenset(s.joint.name for s in plan.steps)
    groups: list[RigidGroup] = []
    for step in plan.steps:
        pivot = np.asarray(step.joint.pivot, dtype=float)
        start = translation(-pivot) if pivot.any() else np.eye(4)
        groups.append(_group(request, step.joint.child, start, chain_movable))
    return groups


def base_group(request: ModelRequest, plan: Plan) -> RigidGroup:
    """What a floating base carries rigidly: the base link and every link reached from it
    without crossing a moving joint, in the base frame."""
    chain_movable = frozenset(s.joint.name for s in plan.steps)
    return _group(request, request.base, np.eye(4), chain_movable)


def _group(request: ModelRequest, first: str, start: np.ndarray, chain_movable) -> RigidGroup:
    """The links reached from ``first`` (at pose ``start`` in the group's frame) without
    crossing a joint of ``chain_movable``, as one rigid group."""
    model = request.model
    mass, moment, inertia = 0.0, np.zeros(3), np.zeros((3, 3))
    parts: list[tuple[float, np.ndarray, np.ndarray]] = []  # (mass, com, R I R^T)
    stack: list[tuple[str, np.ndarray]] = [(first, start)]
    while stack:
        name, pose = stack.pop()
        link = model.link(name)
        if request.include_link_masses and not link.inert:
            com = matmul(pose[:3, :3], link.com) + pose[:3, 3]
            mass += link.mass
            moment += link.mass * com
            rotated = rotate_inertia(pose[:3, :3], link.inertia)
            parts.append((link.mass, com, rotated))
            inertia += rotated + link.mass * _k(com)
        for child in model.child_joints(name):
            if child.name in chain_movable:
                continue
            stack.append((child.child, matmul(pose, child.transform())))
    centre = parts[0][1] if len(parts) == 1 else (moment / mass if mass else np.zeros(3))
    about_centre = sum((r + m * _k(c - centre) for m, c, r in parts), np.zeros((3, 3)))
    return RigidGroup(
        mass=mass,
        moment=_vector(moment),
        inertia=_symmetric(inertia),
        com=_vector(centre),
        inertia_com=_symmetric(about_centre),
    )


def _vector(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _symmetric(m: np.ndarray) -> tuple[tuple[float, float, float], ...]:
    m = 0.5 * (m + m.T)
    return tuple(_vector(row) for row in m)
