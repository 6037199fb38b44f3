"""The inverse-kinematics class of a chain, from its exact joint axes (the ``ik`` kind).

:func:`ik_geometry` places the chain at its reference (every joint at 0 from its
reference) in the product-of-exponentials form: the unit axis ``h_j`` and a point
``o_j`` of each joint in the base frame, the tip's pose, from the plan's numeric steps
(products exact and rounded once, ``model.floats``). It then names the first class that
fits, in this order, and picks the points so that the runtime's subproblems read them
directly (``routines/ik.py``):

- ``spherical_wrist_parallel``: axes 4, 5, 6 meet in one point and axes 2, 3 are
  parallel (Puma, KUKA KR, ABB, Fanuc, Staubli): SP4, SP3, SP1, then the wrist (SP2, SP1);
- ``spherical_wrist_intersecting``: axes 4, 5, 6 meet and axes 1, 2 meet (Stanford-like
  shoulder): SP3, SP2, then the wrist;
- ``three_parallel``: axes 2, 3, 4 parallel and axes 5, 6 meet (UR): SP4, SP4, SP1, SP1,
  SP3, SP1;
- ``spherical_wrist_prismatic``: joint 3 prismatic, axes 1, 2 meet, axes 4, 5, 6 meet
  (Stanford arm): the slide from a quadratic, SP2, then the wrist;
- a 3-joint chain, for the position of its tip alone: ``position_parallel`` (axes 2, 3
  parallel: SP4, SP3, SP1) or ``position_intersecting`` (axes 1, 2 meet: SP3, SP2);
- chains of 1, 2, 4 and 5 joints, for the poses they reach (``SHORT_CLASSES``,
  ``_short_geometry``).

Two axes are parallel when the sine of their angle is at most ``ANGLE_TOL``; two lines
meet when they are at most ``DISTANCE_TOL`` (m) apart. When no class fits, the chain is
read from the tip (the axes of T^-1, last joint first: a spherical shoulder becomes a
spherical wrist). Joints named by ``[ik] free`` (the first or last of the chain, and at
most one between solved joints: a :class:`Pivot`, classified at each of
``PIVOT_SAMPLES``) are held as parameters and the other six classified. A chain that
fits no class stops the build with one line saying which axes miss by how much.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import DescriptionError
from ..model.floats import dot, matmul
from .chain import Plan

__all__ = [
    "ANGLE_TOL",
    "CLASSES",
    "DISTANCE_TOL",
    "PIVOT_SAMPLES",
    "IkGeometry",
    "Pivot",
    "ik_geometry",
]

ANGLE_TOL = 1e-9
DISTANCE_TOL = 1e-9
PIVOT_SAMPLES = (0.0, 1.0, 2.0, 3.0, -1.5, -2.5)
"""The values (from its reference) at which a chain with a held joint in the middle is
classified: the class must fit at each (its conditions are trigonometric in the held
value: parallel axes across it are parallel at three values only if at every one)."""

CLASSES = (
    "spherical_wrist_parallel",
    "spherical_wrist_intersecting",
    "three_parallel",
    "spherical_wrist_prismatic",
    "position_parallel",
    "position_intersecting",
    "one_axis",
    "two_axes",
    "two_parallel",
    "roll_parallel",
    "roll_intersecting",
    "wrist2_parallel",
    "wrist2_intersecting",
)
"""The classes (their solvers: ``routines/ik.py``): the 6-joint ones in the order they
are tried; then 3-joint chains', solved for the position of the tip alone, and those of
chains of 1, 2, 4 and 5 joints (``SHORT_CLASSES``)."""

Vec = tuple[float, float, float]


@dataclass(frozen=True)
class IkGeometry:
    """A chain ready for the runtime solver: its class, the six (or three) axes ``H``, the
    seven (four) offsets ``P`` (base origin to the first point, point to point, last point
    to the tip, base frame at the reference), the tip's rotation ``R`` there, each joint's
    reference and limits (radians)."""

    robot: str
    ik_class: str
    H: tuple[Vec, ...]
    P: tuple[Vec, ...]
    R: tuple[Vec, Vec, Vec]
    reference: tuple[float, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    max_solutions: int = 8
    order: tuple[int, ...] = (0, 1, 2, 3, 4, 5)
    """The index in ``q`` of each solved joint, in the solver's order."""
    reversed: bool = False
    """Solved from the tip: the constants are the reversed chain's, for T^-1."""
    free: tuple[tuple[int, bool | None, Vec, Vec, float], ...] = ()
    """Each held joint: (index in q, last of the chain (None: in the middle, the
    ``pivot``), axis, point, reference)."""
    slide: tuple[bool, ...] = (False,) * 6
    """Which solved joints are prismatic (their value slides along the axis)."""
    pivot: Pivot | None = None
    """A held joint in the middle of the chain (its motion moves the axes on one side)."""


@dataclass(frozen=True)
class Pivot:
    """A held joint between solved joints ``split - 1`` and ``split`` (solver order), in
    the solving frame at the reference: its unit ``axis`` and a ``point`` o on it, and
    the vectors the offsets across it are made of: ``before`` = o - (the point of solved
    joint split - 1), ``after`` = (the point of solved joint split) - o, ``first`` = (the
    point of solved joint 0) - o. At a held value f the joints after it turn about its
    line by f (``routines/ik.py`` rotates one side's axes and offsets by rot(axis, f) at
    run time, from f's cosine and sine)."""

    axis: Vec
    point: Vec
    split: int
    before: Vec
    after: Vec
    first: Vec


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
    """The one-line error (the pipeline puts the spec file and the robot's name in front)."""
    return DescriptionError(
        f"no closed-form inverse kinematics: {text}; hold joints as parameters with "
        '[ik] free = ["joint", ...] or drop "ik" from models'
    )


def _classify(
    H: list[Vec], pts: list[Vec], slide: tuple[bool, ...] = (False,) * 6, skip=frozenset()
) -> tuple[str | None, list[Vec], str]:
    """(class or None, the points the runtime reads, why none fits) of six axes (``slide``:
    which are prismatic; only joint 3 of a Stanford-like arm may be), the classes in
    ``skip`` not tried."""
    d456, c45 = _meet(pts[3], H[3], pts[4], H[4])
    d56, c56 = _meet(pts[4], H[4], pts[5], H[5])
    gap = _sub(c45, c56)
    wrist = max(d456, d56, math.sqrt(dot(gap, gap)))
    if _sine(H[3], H[4]) <= ANGLE_TOL or _sine(H[4], H[5]) <= ANGLE_TOL:
        wrist = math.inf
    par23, par34 = _sine(H[1], H[2]), _sine(H[2], H[3])
    d12, c12 = _meet(pts[0], H[0], pts[1], H[1])
    points = list(pts)
    if any(slide):
        meets = d12 <= DISTANCE_TOL and _sine(H[0], H[1]) > ANGLE_TOL
        stanford = slide == (False, False, True, False, False, False)
        if stanford and wrist <= DISTANCE_TOL and meets and "spherical_wrist_prismatic" not in skip:
            points[3:6] = [c56] * 3
            points[0:2] = [c12] * 2
            return "spherical_wrist_prismatic", points, ""
        why = (
            "a prismatic joint is solved only as joint 3 of a Stanford-like arm (axes 1, 2 "
            f"meeting: {d12:.3g} m apart; axes 4, 5, 6 in one point: {wrist:.3g} m off)"
        )
        return None, points, why
    if wrist <= DISTANCE_TOL and par23 <= ANGLE_TOL and "spherical_wrist_parallel" not in skip:
        points[3:6] = [c56] * 3
        return "spherical_wrist_parallel", points, ""
    intersecting = d12 <= DISTANCE_TOL and _sine(H[0], H[1]) > ANGLE_TOL
    if wrist <= DISTANCE_TOL and intersecting and "spherical_wrist_intersecting" not in skip:
        points[3:6] = [c56] * 3
        points[0:2] = [c12] * 2
        return "spherical_wrist_intersecting", points, ""
    parallel = par23 <= ANGLE_TOL and par34 <= ANGLE_TOL
    if parallel and d56 <= DISTANCE_TOL and "three_parallel" not in skip:
        points[4:6] = [c56] * 2
        return "three_parallel", points, ""
    why = (
        f"axes 4, 5, 6 miss one point by {wrist:.3g} m, axes 1, 2 miss by {d12:.3g} m, "
        f"axes 2-3 and 3-4 are {par23:.3g} and {par34:.3g} from parallel (sine), "
        f"axes 5, 6 miss by {d56:.3g} m"
    )
    return None, points, why


def _reverse(
    H: list[Vec], pts: list[Vec], tip: np.ndarray
) -> tuple[list[Vec], list[Vec], np.ndarray]:
    """The chain read from the tip (for T^-1): axes -R0^T h, points R0^T (o - p0), in the
    tip frame at the reference, last joint first; its tip is T0^-1."""
    Rt = np.ascontiguousarray(tip[:3, :3].T)
    p0 = tip[:3, 3]
    axes = [tuple(-float(v) for v in matmul(Rt, np.array(h))) for h in reversed(H)]
    points = [tuple(float(v) for v in matmul(Rt, np.array(o) - p0)) for o in reversed(pts)]
    inverse = np.eye(4)
    inverse[:3, :3] = Rt
    inverse[:3, 3] = -matmul(Rt, p0)
    return axes, points, inverse  # type: ignore[return-value]


def ik_geometry(request, plan: Plan) -> IkGeometry:
    """The class and runtime constants of ``request``'s chain (DescriptionError naming the
    axes that fail when none fits)."""
    robot = request.name
    path = plan.tip_path
    for step in path:
        if step.joint.mimic is not None:
            raise _refuse(robot, f"joint {step.joint.name!r} follows another (mimic)")
    free = tuple(request.ik_free)
    unknown = [name for name in free if name not in plan.variables]
    if unknown:
        raise _refuse(robot, f"[ik] free names {unknown[0]!r}, which is no joint of the chain")
    if len(plan.variables) != len(path):
        raise _refuse(robot, "the chain has joints off the path to the tip")
    if len(plan.variables) - len(free) != 6 and (free or len(plan.variables) > 6):
        raise _refuse(
            robot,
            f"the chain has {len(plan.variables)} joint variables and {len(free)} free, "
            "not 6 to solve (or 1-5, none free)",
        )
    H_all, points_all, tip = _frames(plan)
    if len(path) < 6:
        return _short_geometry(robot, plan, H_all, points_all, tip)
    names = [plan.variables[step.variable] for step in path]
    held = [k for k, name in enumerate(names) if name in free]
    if any(not path[k].joint.revolute for k in held):
        raise _refuse(robot, "a held ([ik] free) joint must be revolute")
    n_lead = next((k for k in range(len(path)) if k not in held), len(path))
    n_trail = next((k for k in range(len(path)) if len(path) - 1 - k not in held), len(path))
    middle = [k for k in held if n_lead <= k < len(path) - n_trail]
    if len(middle) > 1:
        raise _refuse(
            robot,
            f"[ik] free joints {names[middle[0]]!r} and {names[middle[1]]!r} are both in the "
            "middle of the chain (one held joint between solved ones at most)",
        )
    solved = [k for k in range(len(path)) if k not in held]
    H, pts = [H_all[k] for k in solved], [points_all[k] for k in solved]
    holds = tuple(
        (
            path[k].variable,
            None if k in middle else k >= n_lead,
            *_free_motion(H_all[k], points_all[k], tip, k >= n_lead and k not in middle),
            float(path[k].joint.reference),
        )
        for k in held
    )
    order = [path[k].variable for k in solved]
    joints = [path[k].joint for k in solved]
    slide = tuple(not j.revolute for j in joints)
    pivot = None
    if middle:
        m = middle[0]
        split = sum(1 for k in solved if k < m)
        pivot = (H_all[m], points_all[m], split)
    name, points, why = _classify_held(H, pts, slide, pivot)
    reverse = False
    if name is None and any(slide):
        raise _refuse(robot, why)
    if name is None:
        rH, rO, rtip = _reverse(H, pts, tip)
        rpivot = None if pivot is None else _reverse_pivot(pivot, tip)
        name, points, _ = _classify_held(rH, rO, slide[::-1], rpivot)
        if name is None:
            solving = ", ".join(names[k] for k in solved)
            raise _refuse(
                robot, f"of its joints {solving} (1-6), {why}; read from the tip, none fits either"
            )
        reverse, H, tip, pivot = True, rH, rtip, rpivot
        order, joints = order[::-1], joints[::-1]
    return _geometry(
        robot, name, H, points, tip, joints,
        order=tuple(order), reversed=reverse, free=holds, slide=slide,
        pivot=None if pivot is None else _pivot(pivot, points),
    )  # fmt: skip


def _turned(H: list[Vec], pts: list[Vec], pivot, angle: float) -> tuple[list[Vec], list[Vec]]:
    """The solved axes and points with those after the held joint ``pivot`` (axis, point,
    split) turned about its line by ``angle`` (for classification only)."""
    axis, o, split = pivot
    R = _rotation(axis, angle)
    turn = [tuple(float(v) for v in matmul(R, np.array(h))) for h in H[split:]]
    moved = [
        tuple(float(v) for v in matmul(R, np.array(p) - np.array(o)) + np.array(o))
        for p in pts[split:]
    ]
    return [*H[:split], *turn], [*pts[:split], *moved]  # type: ignore[list-item]


def _rotation(k: Vec, t: float) -> np.ndarray:
    """Rodrigues' rotation by ``t`` about the unit axis ``k``."""
    c, s = math.cos(t), math.sin(t)
    x, y, z = k
    K = np.array(((0.0, -z, y), (z, 0.0, -x), (-y, x, 0.0)))
    return np.eye(3) + s * K + (1.0 - c) * matmul(K, K)


def _classify_held(H, pts, slide, pivot) -> tuple[str | None, list[Vec], str]:
    """``_classify`` of the solved axes; with a held joint in the middle, at each of
    ``PIVOT_SAMPLES`` (the class must fit at every held value: one that fits only at
    some is refused), the points of its reference's."""
    skip: set[str] = set()
    while True:
        name, points, why = _classify(H, pts, slide, frozenset(skip))
        if pivot is None or name is None:
            if skip:
                why += (
                    f"; {', '.join(sorted(skip))} fit at the held joint's reference but not at "
                    "its other values"
                )
            return name, points, why
        if all(
            _classify(*_turned(H, pts, pivot, angle), slide, frozenset(skip))[0] == name
            for angle in PIVOT_SAMPLES[1:]
        ):
            return name, points, why
        skip.add(name)


def _reverse_pivot(pivot, tip: np.ndarray):
    """A held joint's (axis, point, split) in the chain read from the tip."""
    axis, o, split = pivot
    (h,), (p,), _ = _reverse([axis], [o], tip)
    return h, p, 6 - split


def _pivot(pivot, points: list[Vec]) -> Pivot:
    """The :class:`Pivot` of (axis, point, split) with the solver's ``points``."""
    axis, o, split = pivot
    return Pivot(
        axis=axis,
        point=o,
        split=split,
        before=_sub(o, points[split - 1]),
        after=_sub(points[split], o),
        first=_sub(points[0], o),
    )


def _geometry(robot, name, H, points, tip, joints, **rest) -> IkGeometry:
    """The plan of class ``name``: the axes ``H``, the offsets between ``points`` and the
    ``tip``, the tip's rotation, the solved ``joints``' references and limits, and ``rest``
    (the order, the held joints, ...) as given."""
    return IkGeometry(
        robot=robot,
        ik_class=name,
        H=tuple(H),
        P=_offsets(points, tip),
        R=tuple(tuple(float(v) for v in row) for row in tip[:3, :3]),  # type: ignore[arg-type]
        reference=tuple(float(j.reference) for j in joints),
        lower=tuple(float(j.lower) for j in joints),
        upper=tuple(float(j.upper) for j in joints),
        **rest,
    )


def _offsets(points: list[Vec], tip: np.ndarray) -> tuple[Vec, ...]:
    """The base origin to the first point, point to point, the last point to the tip."""
    tip_p = tuple(float(v) for v in tip[:3, 3])
    n = len(points)
    inner = (_sub(points[k + 1], points[k]) for k in range(n - 1))
    return (points[0], *inner, _sub(tip_p, points[n - 1]))  # type: ignore[return-value]


SHORT_CLASSES = {
    1: ("one_axis",),
    2: ("two_axes", "two_parallel"),
    3: ("position_parallel", "position_intersecting"),
    4: ("roll_parallel", "roll_intersecting"),
    5: ("wrist2_parallel", "wrist2_intersecting"),
}
"""The classes of chains of 1-5 joints (none held), by their number of joints: what each
reaches is in ``_short_geometry``."""


def _short_geometry(robot: str, plan: Plan, H: list[Vec], pts: list[Vec], tip) -> IkGeometry:
    """A chain of 1-5 revolute joints, solved for what it reaches:

    - 1 joint (``one_axis``): the rotation about its axis (SP1 on T's rotation);
    - 2 joints: axes not parallel (``two_axes``): T's rotation (SP1, SP1); parallel
      (``two_parallel``, a planar arm): the tip's position in its plane (SP3, SP1);
    - 3 joints: the tip's position alone, whatever T's rotation: axes 2, 3 parallel
      (``position_parallel``: SP4 for t1, SP3, SP1) or axes 1, 2 meeting
      (``position_intersecting``: SP3, SP2), axis 1 not parallel to axis 2;
    - 4 joints (``roll_...``): joints 1-3 as a 3-joint chain for a point of axis 4
      (where T puts it: the roll about axis 4 does not move it), then SP1 for t4;
    - 5 joints (``wrist2_...``): axes 4 and 5 meet; joints 1-3 for their meeting point,
      then t4 and t5 from T's rotation (SP1, SP1).

    Chains of 1, 2, 4 and 5 joints are checked against the whole pose: a pose they
    cannot reach (most poses: they have fewer than six joints) has no solution."""
    path = plan.tip_path
    joints = [step.joint for step in path]
    n = len(joints)
    names = ", ".join(j.name for j in joints)
    if not all(j.revolute for j in joints):
        raise _refuse(robot, f"a chain of {n} joints is solved only with revolute joints")
    points = list(pts)
    order = tuple(step.variable for step in path)
    if n < 3:
        name, count = "one_axis", 1
        if n == 2 and _sine(H[0], H[1]) <= ANGLE_TOL:
            name, count = "two_parallel", 2
            if _distance_to_axis(_tip(tip), points[1], H[1]) <= DISTANCE_TOL:
                raise _refuse(robot, "the tip lies on axis 2: its angle does not move the tip")
        elif n == 2:
            name = "two_axes"
        return _geometry(
            robot, name, H, points, tip, joints,
            max_solutions=count, order=order, slide=(False,) * n,
        )  # fmt: skip
    reach = _tip(tip)
    if n == 5:
        d45, c45 = _meet(pts[3], H[3], pts[4], H[4])
        if d45 > DISTANCE_TOL or _sine(H[3], H[4]) <= ANGLE_TOL:
            raise _refuse(
                robot,
                f"of its joints {names} (1-5), axes 4, 5 miss by {d45:.3g} m or are parallel "
                f"(sine {_sine(H[3], H[4]):.3g}): a 5-joint chain needs a 2-axis wrist",
            )
        points[3:5] = [c45] * 2
        reach = c45
    elif n == 4:
        reach = pts[3]
    if _distance_to_axis(reach, pts[2], H[2]) <= DISTANCE_TOL:
        what = "the tip" if n == 3 else "the wrist point (axis 4's)"
        raise _refuse(robot, f"{what} lies on axis 3: its angle does not move it")
    par12, par23 = _sine(H[0], H[1]), _sine(H[1], H[2])
    d12, c12 = _meet(pts[0], H[0], pts[1], H[1])
    kind = {3: "position", 4: "roll", 5: "wrist2"}[n]
    if par23 <= ANGLE_TOL and par12 > ANGLE_TOL:
        name = f"{kind}_parallel"
    elif d12 <= DISTANCE_TOL and par12 > ANGLE_TOL:
        name = f"{kind}_intersecting"
        points[0:2] = [c12] * 2
    else:
        raise _refuse(
            robot,
            f"of its joints {names} (1-{n}, "
            f"{'the position of the tip alone' if n == 3 else 'joints 1-3 for a wrist point'}), "
            "axes 2, 3 are "
            f"{par23:.3g} from parallel (sine), axes 1, 2 miss by {d12:.3g} m, axes 1, 2 "
            f"are {par12:.3g} from parallel",
        )
    return _geometry(
        robot, name, H, points, tip, joints, max_solutions=4, order=order, slide=(False,) * n
    )  # fmt: skip


def _tip(tip: np.ndarray) -> Vec:
    return tuple(float(v) for v in tip[:3, 3])  # type: ignore[return-value]


def _distance_to_axis(p: Vec, o: Vec, h: Vec) -> float:
    """The distance of the point p from the line through o along the unit h."""
    off = _sub(p, o)
    along = dot(off, h)
    rest = _sub(off, tuple(along * x for x in h))
    return math.sqrt(dot(rest, rest))


def _free_motion(h: Vec, o: Vec, tip: np.ndarray, last: bool) -> tuple[Vec, Vec]:
    """A held joint's axis and point: in the base frame (a first joint), or in the tip
    frame at the reference (a last joint: its motion is taken out of T from the right)."""
    if not last:
        return h, o
    Rt = np.ascontiguousarray(tip[:3, :3].T)
    axis = tuple(float(v) for v in matmul(Rt, np.array(h)))
    point = tuple(float(v) for v in matmul(Rt, np.array(o) - tip[:3, 3]))
    return axis, point  # type: ignore[return-value]
