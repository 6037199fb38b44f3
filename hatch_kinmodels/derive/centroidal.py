"""Centroidal quantities of the subtree (the ``centroidal`` kind), from the same per-body
spatial quantities the dynamics recursions use (``dynamics.ChainDynamics``).

Outputs, by name (n velocity entries; every vector in the base frame, which is the world
for a fixed base; in the world with a floating base, see below; ``centroidal_axes`` says
which, for the docstrings):

- ``total_mass``: a float, the mass of every body the joint variables move (each step's
  rigid group, ``inertia.rigid_groups``; the links fixed to the base do not move and do
  not count, as in Pinocchio, whose model puts them on the universe);
- ``com`` (3 x 1): the centre of mass G of those bodies and the payload;
- ``com_jacobian`` (3 x n): dG/dt = J_com qd;
- ``centroidal_momentum_matrix`` (6 x n): A_G, the centroidal momentum h_G = A_G qd, linear
  momentum first, then the angular momentum about G (Orin, Goswami and Lee 2013;
  Pinocchio's ``ccrba``); its linear rows are ``mass * com_jacobian``;
- ``centroidal_bias`` (6 x 1): dh_G/dt at zero acceleration, ``d/dt (A_G(q)) qd``
  (Pinocchio's ``computeCentroidalMomentumTimeVariation`` with a = 0, ``data.dhg``).

How (Featherstone's spatial algebra, in each step's own frame, everything bound):

- composite inertias backward, children into their parent (CRBA's first pass); the
  whole tree moved into the base frame gives the first moment, so ``G = H / m``;
- a column of A_G is a joint's motion-subspace column S (in its frame) times the
  composite inertia of the subtree it moves: the momentum that subtree has at a unit
  rate, ``(m v + w x h, h x v + J w)`` at the frame's origin, rotated into the base
  frame by the frame's pose (``kinematics.step_poses``, shared with ``fk``) and moved
  to G: ``L_G = R n + (p - G) x (R f)``;
- the bias is Newton-Euler's forward pass with the accelerations of the joint rates
  only (no gravity, no qdd), each body's ``I a + v x* I v``, summed backward into the
  base frame: the rate of change ``(F, N_O)`` of the momentum about the fixed base
  origin; about G it is ``N_O - G x F`` (the moving G adds ``G' x p = 0``, as p = m G').

Joints enter only through their motion subspace (``motion_subspace``: one column for a
revolute or prismatic joint, a mimic follower's column scaled into its leader's, three for a
ball joint), so a joint of several degrees of freedom adds its columns without another rule:
``_columns`` takes any frame pose, inertia and subspace, and the bias's forward pass adds
``S qd`` of any subspace. A floating base (``floating.FloatingBase``) is one more such joint
above the root steps: its body (what it carries, ``inertia.base_group``) counts in the mass,
the root steps' composite inertias go into it, its six unit columns (``base_subspace``) take
the whole robot's composite inertia in the base frame, and the bias's pass starts from its
twist ``qd[0:6]`` at zero spatial acceleration with its body's force in the sum; the
base-frame results are then turned into world axes by ``R_world_base`` (G also placed by the
base position), as Pinocchio's free-flyer gives them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import DescriptionError
from .chain import Step, let3
from .dynamics import ChainDynamics, _Inertia
from .inertia import base_group
from .kinematics import step_poses
from .symbols import Bindings, mmul, num, smat

__all__ = ["SubspaceColumn", "base_subspace", "centroidal", "motion_subspace"]


@dataclass(frozen=True)
class SubspaceColumn:
    """One column of a joint's motion subspace, in the joint's frame (after its motion):
    the spatial motion ``(v, w)`` (linear velocity of the frame's origin, angular
    velocity) at a unit rate of ``q[variable]``, times ``multiplier`` (a mimic joint's)."""

    variable: int
    multiplier: float
    v: Any  # 3x1
    w: Any  # 3x1


def motion_subspace(step: Step, at: int | None = None) -> tuple[SubspaceColumn, ...]:
    """S of the step's joint, its columns the velocity entries from ``at`` (default: the
    step's variable): a revolute joint turns its frame about the axis through the origin
    (``w = k``), a prismatic one slides it along the axis (``v = k``), a ball joint turns
    it about each of its own axes (three columns ``w = e_k``)."""
    import sympy as sp

    at = step.variable if at is None else at
    zero = sp.zeros(3, 1)
    if step.joint.ball:
        units = [sp.Matrix([1 if r == c else 0 for r in range(3)]) for c in range(3)]
        return tuple(SubspaceColumn(at + c, step.multiplier, zero, units[c]) for c in range(3))
    k = smat(np.asarray(step.axis, dtype=float).reshape(3, 1))
    v, w = (zero, k) if step.joint.revolute else (k, zero)
    return (SubspaceColumn(at, step.multiplier, v, w),)


def base_subspace() -> tuple[SubspaceColumn, ...]:
    """S of a floating base: six unit columns in the base frame, linear then angular, of
    the velocity entries 0-5 (Pinocchio's free-flyer)."""
    import sympy as sp

    zero = sp.zeros(3, 1)
    units = [sp.Matrix([1 if r == c else 0 for r in range(3)]) for c in range(3)]
    return (
        *(SubspaceColumn(c, 1.0, units[c], zero) for c in range(3)),
        *(SubspaceColumn(3 + c, 1.0, zero, units[c]) for c in range(3)),
    )


def _momentum(b: Bindings, inertia: _Inertia, v, w):
    """The spatial momentum ``I (v, w) = (m v + w x h, h x v + J w)`` at the origin."""
    m, h, J = inertia.m, inertia.h, inertia.J
    return let3(b, m * v + w.cross(h)), let3(b, h.cross(v) + mmul(J, w))


def _columns(
    b: Bindings,
    A: list[list[Any]],
    pose,
    G,
    inertia: _Inertia,
    subspace: Sequence[SubspaceColumn],
) -> None:
    """Add the centroidal-momentum columns of one joint to ``A`` (6 rows of n entries):
    the momentum ``inertia`` has at a unit rate of each subspace column (in the frame of
    ``pose``, ``T_base_frame``), in the base frame, about G."""
    R, p = pose[:3, :3], pose[:3, 3]
    arm = let3(b, p - G)
    for column in subspace:
        f, n = _momentum(b, inertia, column.v, column.w)
        linear = let3(b, mmul(R, f))
        angular = let3(b, mmul(R, n) + arm.cross(linear))
        mult = num(column.multiplier)
        for r, e in enumerate([*linear, *angular]):
            A[r][column.variable] += mult * e


def _bias(dyn: ChainDynamics, qd, load, com):
    """``(F, N_O)``: the rate of change of the momentum about the base origin at zero
    acceleration, in the base frame (Newton-Euler without gravity or qdd; a floating
    base moves at ``qd[0:6]`` with zero spatial acceleration, its body included)."""
    import sympy as sp

    b, steps, o = dyn.b, dyn.steps, dyn.offset
    zero = sp.zeros(3, 1)
    bodies = dyn.bodies(load, com)
    root = (zero,) * 4
    total = [zero, zero]
    if dyn.base is not None:
        root = (sp.Matrix(qd[0:3]), sp.Matrix(qd[3:6]), zero, zero)
        total = list(dyn._body_force(bodies[-1], *root))
    motions: list[tuple[Any, Any, Any, Any]] = []  # (v, w, a, al) of every step frame
    forces = []
    for step, body in zip(steps, bodies, strict=False):
        v, w, a, al = root if step.parent < 0 else motions[step.parent]
        v, w = dyn.to_child(step, v, w)
        a, al = dyn.to_child(step, a, al)
        vj, wj = zero, zero  # the joint's own motion S qd
        for column in motion_subspace(step, o + dyn.at[step.variable]):
            rate = num(column.multiplier) * qd[column.variable]
            vj, wj = vj + column.v * rate, wj + column.w * rate
        # a_child = a_parent + v_parent x (S qd) (spatial cross product of motions)
        a = let3(b, a + v.cross(wj) + w.cross(vj))
        al = let3(b, al + w.cross(wj))
        v, w = let3(b, v + vj), let3(b, w + wj)
        motions.append((v, w, a, al))
        forces.append(dyn._body_force(body, v, w, a, al))
    carried: list[list[tuple[Any, Any]]] = [[] for _ in steps]
    for i in range(len(steps) - 1, -1, -1):  # children before their parent
        f, n = forces[i]
        if carried[i]:
            f = let3(b, f + sum((c[0] for c in carried[i]), zero))
            n = let3(b, n + sum((c[1] for c in carried[i]), zero))
        f, n = dyn.to_parent(steps[i], f, n)
        if steps[i].parent >= 0:
            carried[steps[i].parent].append((f, n))
        else:
            total = [total[0] + f, total[1] + n]
    return let3(b, total[0]), let3(b, total[1])


def _rotated(b: Bindings, R, rows: list[list[Any]]) -> list[list[Any]]:
    """``R`` applied to each three rows of ``rows`` (base-frame axes to the world's)."""
    out = []
    for first in (0, 3):
        block = rows[first : first + 3]
        for r in range(3):
            out.append(
                [b.let(sum(R[r, k] * block[k][c] for k in range(3))) for c in range(len(rows[0]))]
            )
    return out


def centroidal(c: Any) -> dict[str, Any]:
    """The outputs of the module docstring for a ``kinds.Context``."""
    import sympy as sp

    request, plan, b = c.request, c.plan, c.bindings
    dyn = ChainDynamics(request, plan, b, c.trig, c.base)
    n = dyn.nv + dyn.offset
    masses = [g.mass for g in dyn.groups]
    if c.base is not None:
        masses.append(base_group(request, plan).mass)
    total = math.fsum(masses)  # exact sum, rounded once
    if total == 0.0:
        raise DescriptionError(
            f"{request.model.source}: the joint variables move no mass, so the centre of mass "
            "and the centroidal momentum are undefined; give the links an <inertial> or leave "
            '"centroidal" out of `models`'
        )
    composite = dyn.composites(c.load, c.com)
    if c.base is not None:
        H = composite[-1].h  # the first moment of everything, in the base frame
    else:
        H = sp.zeros(3, 1)
        for i, step in enumerate(plan.steps):
            if step.parent < 0:
                H = H + dyn.inertia_to_parent(step, composite[i]).h
    inverse = b.let(1 / (num(total) + c.load))
    G = let3(b, H * inverse)
    poses = step_poses(plan, b, c.trig)
    A: list[list[Any]] = [[sp.Integer(0)] * n for _ in range(6)]
    if c.base is not None:
        _columns(b, A, sp.eye(4), G, composite[-1], base_subspace())
    for i, step in enumerate(plan.steps):
        subspace = motion_subspace(step, dyn.offset + dyn.at[step.variable])
        _columns(b, A, poses[i][0], G, composite[i], subspace)
    F, N = _bias(dyn, c.qd, c.load, c.com)
    bias = [*F, *(N - G.cross(F))]
    if c.base is not None:  # base-frame axes to the world's; G placed in the world
        R, p = c.base.R, c.base.p
        A = _rotated(b, R, A)
        bias = [row[0] for row in _rotated(b, R, [[e] for e in bias])]
        G = let3(b, p + mmul(R, G))
    return {
        "total_mass": total,
        "com": G,
        "com_jacobian": sp.Matrix(3, n, lambda r, k: A[r][k] * inverse),
        "centroidal_momentum_matrix": sp.Matrix(6, n, lambda r, k: A[r][k]),
        "centroidal_bias": sp.Matrix(bias),
        "centroidal_axes": "world" if c.base is not None else "base",
    }
