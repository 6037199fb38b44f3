"""The model-kind registry: what a module can hold (``models = [...]`` in a spec), one object each.

A :class:`ModelKind` says what it requires (dynamics brings gravity), the parts of the
derivation it runs, the bullets it adds to a module's docstring, the quantities verify
compares and its benchmark row. The routines each kind's functions are made of are built
by ``routines.kinds`` (one builder per kind, keyed by the same names, checked by a test);
the printers paste the runtime helpers a kind names. A derivation part and a docstring
bullet carry a place (``order``), so that kinds interleave in one fixed order whatever set
of them a robot asks for.

Adding a kind (``coriolis``, ``ik``, ``derivatives``, ``centroidal`` were added so) is its
derivation part (a function over :class:`Context`), one entry in ``KINDS`` and its routine
builder.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

__all__ = [
    "KINDS",
    "Context",
    "ModelKind",
    "Part",
    "closure",
    "get_kind",
    "kind_names",
    "ordered",
]


@dataclass
class Context:
    """The working state of one derivation, handed to each part in turn: the request,
    the chain plan, the bindings, the joint trigonometry, the symbols and ``out``, the
    outputs found so far by name (a part may read an earlier part's). ``rates``: the
    caller asked for time derivatives too (``derive`` does; the seed's API does not)."""

    request: Any
    plan: Any
    bindings: Any
    trig: Any
    q: tuple[Any, ...]
    load: Any
    com: tuple[Any, Any, Any]
    qd: tuple[Any, ...]
    qdd: tuple[Any, ...]
    tau: tuple[Any, ...]
    out: dict[str, Any]
    rates: bool = True
    base: Any = None
    """The floating base's pose (``floating.FloatingBase``), None for a fixed base: then
    ``q`` starts with the base's 7 entries, ``qd``, ``qdd`` and ``tau`` with its 6."""

    @property
    def joint_q(self) -> tuple[Any, ...]:
        """The joints' configuration symbols (after the base's entries of ``q``)."""
        return self.q if self.base is None else self.q[7:]


@dataclass(frozen=True)
class Part:
    """A step of the derivation: ``run(context)`` fills ``context.out``; parts run in
    ``order`` (the order fixes the bindings' order, and so the module's bytes)."""

    order: int
    run: Callable[[Context], None]


@dataclass(frozen=True)
class ModelKind:
    """One kind of model a module can hold.

    ``requires``: kinds it brings with it; ``parts``: its derivation; ``docs``: (place,
    text) of its bullets in the module docstring; ``runtime``: the runtime helpers
    (``emit/runtime``) its functions use; ``checks``: what verify compares against the
    reference, as its message names them; ``bench``: its benchmark row; ``split_from``
    and ``names``: see below.
    """

    name: str
    requires: tuple[str, ...] = ()
    parts: tuple[Part, ...] = ()
    docs: tuple[tuple[int, str], ...] = ()
    runtime: tuple[str, ...] = ()
    checks: tuple[str, ...] = ()
    bench: str = ""
    split_from: str = ""
    """The kind that gave this kind's functions before it was a kind of its own: a module
    of that kind without this one explains, when one of ``names`` is asked for, how to
    get it."""
    names: tuple[str, ...] = ()
    """The public functions this kind adds (for that explanation)."""


def _pose(c: Context) -> None:
    from .kinematics import kinematics

    (T, J), frames = kinematics(c.plan, c.request.model, c.bindings, c.trig, c.base)
    c.out["pose"], c.out["jacobian"], c.out["frames"] = T, J, tuple(frames)


def _jacobian_dot(c: Context) -> None:
    if not c.rates:
        return
    import sympy as sp

    from .autodiff import Differentiator, bound_trig
    from .passes import prune

    entries = list(c.out["jacobian"])
    ad = Differentiator(c.bindings, prune(c.bindings.assignments, entries), bound_trig(c.bindings))
    from .floating import motion_seeds

    seeds = motion_seeds(c, c.qd)
    c.out["jacobian_dot"] = sp.Matrix(6, len(c.qd), ad.along(seeds, entries))


def _gravity(c: Context) -> None:
    from .gravity import gravity

    c.out["gravity"] = gravity(c.request, c.plan, c.bindings, c.trig, c.load, c.com, c.base)


def _dynamics(c: Context) -> None:
    """M (the composite-rigid-body algorithm), the bias and inverse dynamics (RNEA)."""
    import sympy as sp

    from .dynamics import ChainDynamics

    n, load, com = len(c.qd), c.load, c.com
    dyn = ChainDynamics(c.request, c.plan, c.bindings, c.trig, c.base)
    armature = c.request.armature
    c.out["mass_matrix"] = dyn.mass_matrix(load, com, armature)
    c.out["bias"] = dyn.rnea(c.qd, [sp.Integer(0)] * n, load, com)
    c.out["inverse_dynamics"] = dyn.rnea(c.qd, c.qdd, load, com, armature)


def _coriolis(c: Context) -> None:
    """C = (1/2) d(bias)/d(qd): the bias is quadratic in qd (Christoffel symbols)."""
    import sympy as sp

    from .autodiff import Differentiator, bound_trig
    from .passes import prune

    n, b, qd, M = len(c.qd), c.bindings, c.qd, c.out["mass_matrix"]
    entries = list(c.out["bias"])
    ad = Differentiator(b, prune(b.assignments, entries), bound_trig(c.bindings))
    columns = [ad.along({qd[k]: sp.Float(0.5)}, entries) for k in range(n)]
    if c.base is not None:  # Pinocchio's C of a free-flyer: + (1/2) M[:, :6] crm(v_base)
        columns = _lie_columns(b, M, qd, columns)
    o = 0 if c.base is None else 6
    for step in c.plan.steps:  # and of a spherical joint: + (1/2) M[:, ball] [w]x
        if step.joint.ball:
            columns = _ball_columns(b, M, qd, columns, o + c.plan.v_index[step.variable])
    c.out["coriolis"] = sp.Matrix(n, n, lambda i, k: columns[k][i])


def _forward_dynamics(c: Context) -> None:
    """qdd from an unrolled L D L^T of M (after the Coriolis matrix, when asked for, so
    that a module with both binds in the order it always did)."""
    import sympy as sp

    from .dynamics import solve_ldlt

    n, M, bias = len(c.qd), c.out["mass_matrix"], c.out["bias"]
    rhs = [c.tau[i] - bias[i] for i in range(n)]
    from .floating import dof_names

    names = dof_names(c.request.model, c.plan.variables, c.base is not None)
    solution = solve_ldlt(c.bindings, M, rhs, names, c.request.model.source)
    c.out["forward_dynamics"] = sp.Matrix(n, 1, solution)


def _lie_columns(b: Any, M: Any, qd: tuple[Any, ...], columns: list[list[Any]]) -> list:
    """The Coriolis columns of a floating base as Pinocchio's ``computeCoriolisMatrix``
    gives them: the base's velocity is not the derivative of coordinates, so half the
    derivative of the bias along it misses ``(1/2) M[:, :6] crm(v_b)`` (``crm`` the
    motion cross product of the base twist, linear first), which keeps ``dM/dt - 2C``
    skew."""
    v, w = qd[0:3], qd[3:6]

    def skew(x):
        return ((0, -x[2], x[1]), (x[2], 0, -x[0]), (-x[1], x[0], 0))

    crm = [[0] * 6 for _ in range(6)]
    for i in range(3):
        for j in range(3):
            crm[i][j] = crm[3 + i][3 + j] = skew(w)[i][j]
            crm[i][3 + j] = skew(v)[i][j]
    out = [list(col) for col in columns]
    for col in range(6):
        for row in range(M.rows):
            extra = sum(M[row, k] * crm[k][col] for k in range(6) if crm[k][col] != 0)
            out[col][row] = b.let(out[col][row] + extra / 2)
    return out


def _ball_columns(b: Any, M: Any, qd: tuple[Any, ...], columns: list, at: int) -> list:
    """The Coriolis columns ``at .. at + 2`` of a ball joint as Pinocchio's spherical joint
    has them: its angular velocity is not the derivative of coordinates either, so they
    gain ``(1/2) M[:, at:at+3] [w]x`` (``w`` the joint's angular velocity)."""
    w = qd[at : at + 3]
    skew = ((0, -w[2], w[1]), (w[2], 0, -w[0]), (-w[1], w[0], 0))
    out = [list(col) for col in columns]
    for col in range(3):
        for row in range(M.rows):
            extra = sum(M[row, at + k] * skew[k][col] for k in range(3) if skew[k][col] != 0)
            out[at + col][row] = b.let(out[at + col][row] + extra / 2)
    return out


def _refuse_balls(c: Context, kind: str) -> None:
    """A DescriptionError for a floating base or naming the first ball joint: ``kind`` is
    not built with them (the spec refuses it first for a floating base)."""
    from ..errors import DescriptionError

    if c.base is not None:
        raise DescriptionError(
            f'{c.request.model.source}: a floating base has no "{kind}" yet: remove it from '
            "`models`"
        )
    for step in c.plan.steps:
        if step.joint.ball:
            raise DescriptionError(
                f"{c.request.model.source}: joint {step.joint.name!r} is a ball joint; "
                f'models with ball joints do not have "{kind}" yet: remove it from `models`'
            )


def _centroidal(c: Context) -> None:
    from .centroidal import centroidal

    c.out.update(centroidal(c))


def _ik(c: Context) -> None:
    from .ik import ik_geometry

    _refuse_balls(c, "ik")
    c.out["ik"] = ik_geometry(c.request, c.plan)


def _derivatives(c: Context) -> None:
    from .derivatives import derivatives

    c.out.update(derivatives(c))


_POSE_DOC = """\
- ``fk`` returns ``T_base_tip``: the pose of the tip frame (the tool frame when a
  tcp was given at build time) in the base frame, a 4x4 homogeneous matrix.
- ``jacobian`` is the geometric Jacobian, 6 x NJ, in the base frame: rows 0-2 the
  linear velocity of the tip frame's origin, rows 3-5 the angular velocity
  (Pinocchio's LOCAL_WORLD_ALIGNED frame Jacobian of the tip, MuJoCo's
  mj_jacBody).
"""
_FRAMES_DOC = """\
- ``fk_frames``/``jacobian_frames`` (when ``FRAMES`` is not empty) give the pose
  and Jacobian of every frame at once, in ``FRAMES`` order (a column is zero for a
  joint that does not move the frame); ``frame_positions`` only their origins.
"""
_GRAVITY_DOC = """\
- ``gravity`` returns the joint torques that hold the robot still against
  gravity ``GRAVITY`` (m/s^2, in the base frame): g = dV/dq, the sign of
  Pinocchio's computeGeneralizedGravity and MuJoCo's qfrc_bias at zero velocity.
  Every body a joint variable moves counts, bodies past the tip and off the
  paths included; every other joint is held at its reference. A payload of mass
  ``load`` at ``com`` (tip frame) is added.
"""
_DYNAMICS_DOC = """\
- Dynamics (``mass_matrix``, ``coriolis_matrix``, ``bias``, ``inverse_dynamics``,
  ``forward_dynamics``, when built with them): tau = M(q) qdd + C(q, qd) qd + g(q),
  rigid bodies with the rotor inertias (armature) on M's diagonal; no friction,
  damping, springs or constraints. The payload is a point mass.
"""

KINEMATICS = ModelKind(
    name="kinematics",
    parts=(Part(10, _pose), Part(30, _jacobian_dot)),
    docs=((30, _POSE_DOC), (50, _FRAMES_DOC)),
    runtime=("tool",),
    checks=("pose", "Jacobian"),
    bench="fk_jacobian",
)
GRAVITY = ModelKind(
    name="gravity",
    parts=(Part(20, _gravity),),
    docs=((40, _GRAVITY_DOC),),
    runtime=("payload",),
    checks=("gravity",),
    bench="gravity",
)
DYNAMICS = ModelKind(
    name="dynamics",
    requires=("gravity",),
    parts=(Part(40, _dynamics), Part(44, _forward_dynamics)),
    docs=((60, _DYNAMICS_DOC),),
    runtime=("payload",),
    checks=("dynamics",),
    bench="mass_matrix",
)
CORIOLIS = ModelKind(
    name="coriolis",
    requires=("dynamics",),
    parts=(Part(42, _coriolis),),
    runtime=("payload",),
    checks=("Coriolis matrix",),
    bench="coriolis_matrix",
    split_from="dynamics",
    names=("coriolis_matrix",),
)
"""Its own kind since its n^2 entries cost more than the rest of the dynamics together
(``dynamics`` brought it before). No docstring bullet: the dynamics bullet names it."""

DERIVATIVES = ModelKind(
    name="derivatives",
    requires=("dynamics",),
    parts=(Part(50, _derivatives),),
    checks=("derivatives (central differences, 1e-7 of scale)",),
    bench="inverse_dynamics_derivatives",
)
"""No module docstring bullet: every module states every kind's conventions, so a bullet
here would change the bytes of every module; the functions' docstrings state them."""

IK = ModelKind(
    name="ik",
    requires=("kinematics",),
    parts=(Part(60, _ik),),
    runtime=("ik",),
    checks=("inverse kinematics",),
    bench="ik",
)
"""No docstring bullets: every module states every kind's bullets, and ``ik`` documents
itself in its function's docstring, so modules without it keep their bytes."""

CENTROIDAL = ModelKind(
    name="centroidal",
    parts=(Part(45, _centroidal),),
    runtime=("payload",),
    checks=("centre of mass and centroidal momentum",),
    bench="centroidal_momentum_matrix",
)
"""The centre of mass and the centroidal momentum (``derive/centroidal.py``): a kind of its
own, so that modules without it keep their bytes and their generation time; no docstring
bullet (the functions' docstrings state the conventions)."""

KINDS: dict[str, ModelKind] = {
    k.name: k for k in (KINEMATICS, GRAVITY, DYNAMICS, CORIOLIS, DERIVATIVES, IK, CENTROIDAL)
}
"""Every kind by name, in the order messages and modules list them."""


def kind_names() -> tuple[str, ...]:
    return tuple(KINDS)


def get_kind(name: str) -> ModelKind:
    """The kind ``name`` (KeyError for an unknown one: a bug, specs are checked)."""
    return KINDS[name]


def closure(names: Iterable[str]) -> frozenset[str]:
    """``names`` with every kind they require (``dynamics`` brings ``gravity``)."""
    out: set[str] = set()
    todo = list(names)
    while todo:
        name = todo.pop()
        if name not in out:
            out.add(name)
            todo.extend(get_kind(name).requires)
    return frozenset(out)


def ordered(names: Iterable[str]) -> tuple[ModelKind, ...]:
    """The kinds of ``names`` in registry order."""
    chosen = set(names)
    return tuple(k for k in KINDS.values() if k.name in chosen)
