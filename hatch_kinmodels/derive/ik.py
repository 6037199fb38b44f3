"""The inverse-kinematics class of a chain, from its exact joint axes (the ``ik`` kind).

:func:`ik_geometry` places the chain at its reference (every joint at 0 from its
reference) in the product-of-exponentials form: the unit axis ``h_j`` and a point
``o_j`` of each joint in the base frame, the tip's pose, from the plan's numeric steps
(products exact and rounded once, ``model.floats``). It then names the first class that
fits, in this order, and picks the points so that the runtime's subproblems read them
directly (``emit/runtime/ik.py``):

- ``spherical_wrist_parallel``: axes 4, 5, 6 meet in one point and axes 2, 3 are
  parallel (Puma, KUKA KR, ABB, Fanuc, Staubli): SP4, SP3, SP1, then the wrist (SP2, SP1);
- ``spherical_wrist_intersecting``: axes 4, 5, 6 meet and axes 1, 2 meet (Stanford-like
  shoulder): SP3, SP2, then the wrist;
- ``three_parallel``: axes 2, 3, 4 parallel and axes 5, 6 meet (UR): SP4, SP4, SP1, SP1,
  SP3, SP1.

Two axes are parallel when the sine of their angle is at most ``ANGLE_TOL``; two lines
meet when they are at most ``DISTANCE_TOL`` (m) apart. A chain that fits no class stops
the build with one line saying which axes miss by how much.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import DescriptionError
from ..model.floats import dot, matmul
from .chain import Plan

__all__ = ["ANGLE_TOL", "CLASSES", "DISTANCE_TOL", "IkGeometry", "ik_geometry"]

ANGLE_TOL = 1e-9
DISTANCE_TOL = 1e-9

CLASSES = {
    "spherical_wrist_parallel": "_sw_parallel",
    "spherical_wrist_intersecting": "_sw_intersecting",
    "three_parallel": "_three_parallel",
}
"""Class name -> the runtime function that solves it (``emit/runtime/ik.py``)."""

Vec = tuple[float, float, float]


@dataclass(frozen=True)
class IkGeometry:
    """A chain ready for the runtime solver: its class, the six axes ``H``, the seven
    offsets ``P`` (base origin to the first point, point to point, last point to the tip,
    base frame at the reference), the tip's rotation ``R`` there, each joint's reference
    and limits (radians)."""

    robot: str
    ik_class: str
    H: tuple[Vec, ...]
    P: tuple[Vec, ...]
    R: tuple[Vec, Vec, Vec]
    reference: tuple[float, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    max_solutions: int = 8


def _cross(a, b) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _sub(a, b) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _sine(a: Vec, b: Vec) -> float:
    return math.sqrt(dot(_cross(a, b), _cross(a, b)))


def _meet(o1: Vec, h1: Vec, o2: Vec, h2: Vec) -> tuple[float, Vec]:
    """(distance between the lines, the midpoint of their closest points); parallel
    lines: (their distance, o1)."""
    n = _cross(h1, h2)
    nn = dot(n, n)
    d = _sub(o2, o1)
    if math.sqrt(nn) <= ANGLE_TOL:
        along = dot(d, h1)
        rest = _sub(d, tuple(along * x for x in h1))
        return math.sqrt(dot(rest, rest)), o1
    t1 = dot(_cross(d, h2), n) / nn
    t2 = dot(_cross(d, h1), n) / nn
    p1 = tuple(o + t1 * x for o, x in zip(o1, h1, strict=True))
    p2 = tuple(o + t2 * x for o, x in zip(o2, h2, strict=True))
    gap = _sub(p2, p1)
    return math.sqrt(dot(gap, gap)), tuple((a + b) / 2 for a, b in zip(p1, p2, strict=True))


def _frames(plan: Plan) -> tuple[list[Vec], list[Vec], np.ndarray]:
    """Axes and points of the chain's joints in the base frame, and the tip's pose."""
    T = np.eye(4)
    axes, points = [], []
    for step in plan.tip_path:
        T = matmul(T, step.P)
        h = tuple(float(v) for v in matmul(T[:3, :3], np.asarray(step.axis, dtype=float)))
        s = math.sqrt(dot(h, h))
        axes.append((h[0] / s, h[1] / s, h[2] / s))
        points.append(tuple(float(v) for v in T[:3, 3]))
    return axes, points, matmul(T, plan.rest)


def _refuse(robot: str, text: str) -> DescriptionError:
    return DescriptionError(
        f"robot {robot!r}: no closed-form inverse kinematics: {text}; hold joints as "
        'parameters with [ik] free = ["joint", ...] or drop "ik" from models'
    )


def ik_geometry(request, plan: Plan) -> IkGeometry:
    """The class and runtime constants of ``request``'s chain (DescriptionError naming the
    axes that fail when none fits)."""
    robot = request.name
    path = plan.tip_path
    if len(plan.variables) != 6 or len(path) != 6:
        raise _refuse(robot, f"the chain has {len(plan.variables)} joint variables, not 6")
    for step in path:
        if not step.joint.revolute or step.joint.mimic is not None:
            raise _refuse(robot, f"joint {step.joint.name!r} is not an independent revolute")
    H, O, tip = _frames(plan)  # noqa: E741 (O: the points, as H the axes)
    d456, c45 = _meet(O[3], H[3], O[4], H[4])
    d56, c56 = _meet(O[4], H[4], O[5], H[5])
    gap = _sub(c45, c56)
    wrist = max(d456, d56, math.sqrt(dot(gap, gap)))
    if _sine(H[3], H[4]) <= ANGLE_TOL or _sine(H[4], H[5]) <= ANGLE_TOL:
        wrist = math.inf
    par23, par34 = _sine(H[1], H[2]), _sine(H[2], H[3])
    d12, c12 = _meet(O[0], H[0], O[1], H[1])
    points = list(O)
    if wrist <= DISTANCE_TOL and par23 <= ANGLE_TOL:
        name, points[3:6] = "spherical_wrist_parallel", [c56] * 3
    elif wrist <= DISTANCE_TOL and d12 <= DISTANCE_TOL and _sine(H[0], H[1]) > ANGLE_TOL:
        name, points[3:6] = "spherical_wrist_intersecting", [c56] * 3
        points[0:2] = [c12] * 2
    elif par23 <= ANGLE_TOL and par34 <= ANGLE_TOL and d56 <= DISTANCE_TOL:
        name, points[4:6] = "three_parallel", [c56] * 2
    else:
        raise _refuse(
            robot,
            f"axes 4, 5, 6 miss one point by {wrist:.3g} m, axes 1, 2 miss by {d12:.3g} m, "
            f"axes 2-3 and 3-4 are {par23:.3g} and {par34:.3g} from parallel (sine), "
            f"axes 5, 6 miss by {d56:.3g} m",
        )
    tip_p = tuple(float(v) for v in tip[:3, 3])
    P = [points[0], *(_sub(points[k + 1], points[k]) for k in range(5)), _sub(tip_p, points[5])]
    joints = [step.joint for step in path]
    ref = tuple(float(j.reference) for j in joints)
    return IkGeometry(
        robot=robot,
        ik_class=name,
        H=tuple(H),
        P=tuple(P),
        R=tuple(tuple(float(v) for v in row) for row in tip[:3, :3]),  # type: ignore[arg-type]
        reference=ref,
        lower=tuple(float(j.lower) for j in joints),
        upper=tuple(float(j.upper) for j in joints),
    )
