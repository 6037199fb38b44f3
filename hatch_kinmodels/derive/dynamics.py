"""Rigid-body dynamics of the subtree from the recursions, in the joints' own frames.

Featherstone's algorithms (*Rigid Body Dynamics Algorithms*, ch. 5-6), written over
sympy with every intermediate bound, so code and generation time stay linear per
recursion and every constant of the description folds in:

- the mass matrix by the composite-rigid-body algorithm (``crba``): composite inertias
  backward, then each column's force carried up the chain;
- inverse dynamics by recursive Newton-Euler (``rnea``): velocities and accelerations
  forward (gravity as an acceleration of the base), forces backward; the bias
  ``C(q, qd) qd + g(q)`` is the same recursion with ``qdd = 0``;
- the Coriolis matrix as half the derivative of the bias with respect to ``qd``
  (``C_ij = sum_k Gamma_ijk qd_k`` with the Christoffel symbols, since the bias is
  quadratic in ``qd``), so that ``dM/dt - 2C`` is skew-symmetric;
- forward dynamics by an unrolled ``L D L^T`` factorisation of M and two triangular
  solves (no general inverse).

Spatial vectors are pairs of 3-vectors, linear part first, at the frame's origin (the
frame after each joint's motion, at its pivot: the frames of ``chain.plan_chain``).
A rigid body's inertia is ``(m, h, J)``: mass, first moment ``m c`` and rotational
inertia about the origin. Motion ``(v, w)`` gives momentum ``(m v + w x h, h x v +
J w)``. Mimic joints move with their leader (rate ``multiplier * qd_leader``), and
each joint's rotor inertia (``armature``, MuJoCo's meaning) adds to M's diagonal.

A floating base (``floating.FloatingBase``) is one more joint above the root steps, of
six degrees of freedom whose motion subspace is the identity in the base frame
(Pinocchio's free-flyer): its body is what the base carries rigidly, its rates and
accelerations the first six of ``qd``/``qdd``, gravity the base accelerating at
``-R^T g``; its "torque" is the wrench at the base origin in the base frame, and M's
first six rows and columns pair the base's composite inertia and every joint's column
force carried down to the base.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import DescriptionError
from .chain import Plan, Step, Trig, apply_motion, let3, motion_terms
from .inertia import base_group, rigid_groups
from .request import ModelRequest
from .symbols import Bindings, mmul, nmul, num, smat

__all__ = ["ChainDynamics", "inverse_ldlt", "solve_ldlt"]


@dataclass(frozen=True)
class _Inertia:
    """A spatial inertia in one frame: mass, first moment, rotational inertia at the origin.

    ``com``/``Jc`` (centre of mass, inertia about it) are set for a body of known mass.
    """

    m: Any
    h: Any  # 3x1
    J: Any  # 3x3, symmetric
    com: Any = None
    Jc: Any = None


def _matrix3(b: Bindings, M) -> Any:
    """A symmetric 3x3 with its six distinct entries bound."""
    import sympy as sp

    e = {(i, j): b.let(M[i, j]) for i in range(3) for j in range(i, 3)}
    return sp.Matrix(3, 3, lambda i, j: e[(min(i, j), max(i, j))])


def _k(t) -> Any:
    """``K(t) = (t . t) 1 - t t^T``: the inertia about the origin of a unit mass at ``t``."""
    import sympy as sp

    return _dot(t, t) * sp.eye(3) - mmul(t, t.T)


def _shift(h, t) -> Any:
    """``2 (h . t) 1 - h t^T - t h^T``: the inertia change when the origin moves by ``-t``
    for a body of first moment ``h``."""
    import sympy as sp

    ht = mmul(h, t.T)
    return 2 * _dot(h, t) * sp.eye(3) - ht - ht.T


def _dot(a, b) -> Any:
    import sympy as sp

    return sp.Add(*(x * y for x, y in zip(a, b, strict=True) if x != 0 and y != 0))


class ChainDynamics:
    """The recursions over one plan (a tree of steps, parents first; a chain is one),
    sharing bindings and joint trigonometry."""

    def __init__(
        self, request: ModelRequest, plan: Plan, b: Bindings, trig: Trig, base=None
    ) -> None:
        self.request, self.plan, self.b, self.trig = request, plan, b, trig
        self.steps = plan.steps
        self.groups = rigid_groups(request, plan)
        self.base = base
        self.offset = 0 if base is None else 6  # the joints' place in v
        self.at = plan.v_index or tuple(range(len(plan.variables)))  # each variable's in v
        self.nv = plan.nv if plan.v_index else len(plan.variables)
        self._motions: dict[int, Any] = {}

    # -- one joint ------------------------------------------------------------------------
    def _axis(self, step: Step):
        return smat(np.asarray(step.axis, dtype=float).reshape(3, 1))

    def _motion(self, step: Step):
        """(A, B, C, c, s) of a revolute joint's rotation; None for a prismatic joint."""
        if not step.joint.revolute:
            return None
        if step.index not in self._motions:
            c, s = self.trig(step)
            self._motions[step.index] = (*motion_terms(step.axis), c, s)
        return self._motions[step.index]

    def _displacement(self, step: Step):
        (d,) = self.trig(step)
        return self._axis(step) * d

    def to_child(self, step: Step, v, w):
        """A motion vector from the previous frame to the step's frame."""
        b = self.b
        Rt, pp = step.P[:3, :3].T, smat(step.P[:3, 3].reshape(3, 1))
        w1 = let3(b, nmul(Rt, w))
        v1 = let3(b, nmul(Rt, v + w.cross(pp)))
        if step.joint.ball:
            Rb = self.trig.rotation(step).T
            return let3(b, Rb * v1), let3(b, Rb * w1)
        motion = self._motion(step)
        if motion is not None:
            return apply_motion(b, motion, v1, True), apply_motion(b, motion, w1, True)
        return let3(b, v1 + w1.cross(self._displacement(step))), w1

    def to_parent(self, step: Step, f, n):
        """A force from the step's frame to the previous frame."""
        b = self.b
        motion = self._motion(step)
        if step.joint.ball:
            Rb = self.trig.rotation(step)
            f, n = let3(b, Rb * f), let3(b, Rb * n)
        elif motion is not None:
            f, n = apply_motion(b, motion, f, False), apply_motion(b, motion, n, False)
        else:
            n = let3(b, n + self._displacement(step).cross(f))
        Rp, pp = step.P[:3, :3], smat(step.P[:3, 3].reshape(3, 1))
        f2 = let3(b, nmul(Rp, f))
        return f2, let3(b, nmul(Rp, n) + pp.cross(f2))

    def inertia_to_parent(self, step: Step, inertia: _Inertia) -> _Inertia:
        """A spatial inertia from the step's frame to the previous frame."""
        import sympy as sp

        b = self.b
        m, h, J = inertia.m, inertia.h, inertia.J
        motion = self._motion(step)
        if step.joint.ball:  # R h, R J R^T
            Rb = self.trig.rotation(step)
            h = let3(b, Rb * h)
            X = sp.Matrix(3, 3, [b.let(e) for e in mmul(Rb, J)])
            J = _matrix3(b, mmul(X, Rb.T))
        elif motion is not None:
            h = apply_motion(b, motion, h, False)
            J = self._rotate(motion, J)
        else:
            t = self._displacement(step)
            J = _matrix3(b, J + _shift(h, t) + m * _k(t))
            h = let3(b, h + m * t)
        Rp, pp = step.P[:3, :3], smat(step.P[:3, 3].reshape(3, 1))
        h2 = let3(b, nmul(Rp, h))
        J2 = _matrix3(b, nmul(Rp, nmul(Rp, J).T).T + _shift(h2, pp) + m * _k(pp))
        return _Inertia(m, let3(b, h2 + m * pp), J2)

    def _rotate(self, motion, J):
        """``R J R^T`` for the joint rotation ``R = A + B c + C s``, entries bound."""
        import sympy as sp

        A, B, C, c, s = motion
        X = sp.Matrix(3, 3, [self.b.let(e) for e in nmul(A, J) + c * nmul(B, J) + s * nmul(C, J)])
        Xt = X.T
        return _matrix3(self.b, (nmul(A, Xt) + c * nmul(B, Xt) + s * nmul(C, Xt)).T)

    # -- bodies -----------------------------------------------------------------------------
    def bodies(self, load, com) -> list[_Inertia]:
        """Each step's rigid group as a spatial inertia, then (floating base) the base's;
        the payload (``load`` kg at ``com`` in the tip frame) joins the tip's."""
        import sympy as sp

        groups = [*self.groups]
        if self.base is not None:
            groups.append(base_group(self.request, self.plan))
        out = [
            _Inertia(
                num(g.mass),
                smat(np.array(g.moment).reshape(3, 1)),
                smat(g.inertia),
                smat(np.array(g.com).reshape(3, 1)),
                smat(g.inertia_com),
            )
            for g in groups
        ]
        tip_step = self.plan.tip_step if self.plan.tip_step >= 0 or self.base is None else -1
        if self.plan.tip_step >= 0 or self.base is not None:  # the payload, in its frame
            rest = self.plan.rest
            r = let3(self.b, smat(rest[:3, :3]) * sp.Matrix(com) + smat(rest[:3, 3].reshape(3, 1)))
            tip = out[tip_step]
            out[tip_step] = _Inertia(
                tip.m + load,
                let3(self.b, tip.h + load * r),
                _matrix3(self.b, tip.J + load * _k(r)),
            )
        return out

    def _joint_matrix(self, entries: dict[tuple[int, int, int], Any], armature, base=None):
        """Joint-level ``entries`` summed into the velocity's columns (mimic multipliers):
        ``(row step, column step, column dof) -> the row step's entries`` (one per dof of
        the row step), each off-diagonal block mirrored, with each joint's and each
        variable's armature on the diagonal; ``base`` (floating: ``(M_bb, {(step, dof):
        6 column entries})``) fills the first six rows and columns."""
        import sympy as sp

        o, at = self.offset, self.at
        n = self.nv + o
        M = [[sp.Integer(0)] * n for _ in range(n)]
        for (i, j, c), values in entries.items():
            si, sj = self.steps[i], self.steps[j]
            mult = num(si.multiplier * sj.multiplier)
            col = o + at[sj.variable] + c
            for r, e in enumerate(values):
                row = o + at[si.variable] + r
                if i == j and r < c:
                    continue  # the diagonal block's upper part: mirrored below
                term = mult * e
                M[row][col] += term
                if i != j or r != c:
                    M[col][row] += term
        for step in self.steps:
            if step.joint.armature:
                value = num(step.joint.armature * step.multiplier**2)
                for k in range(step.joint.nv):
                    index = o + at[step.variable] + k
                    M[index][index] += value
        for a, value in enumerate(armature):
            if value:
                M[o + at[a]][o + at[a]] += num(value)
        if base is not None:
            M_bb, columns = base
            for r in range(6):
                for c in range(6):
                    M[r][c] = M_bb[r][c]
            for (i, dof), column in columns.items():
                step = self.steps[i]
                index = o + at[step.variable] + dof
                for r, e in enumerate(column):
                    term = num(step.multiplier) * e
                    M[r][index] += term
                    M[index][r] += term
        return sp.Matrix(n, n, lambda a, c: M[a][c])

    # -- mass matrix --------------------------------------------------------------------------
    def composites(self, load, com) -> list[_Inertia]:
        """Each step's composite inertia (its body and every body below it), in its frame,
        then (floating base) the whole robot's in the base frame: the composite-rigid-body
        algorithm's backward pass, children before their parent (the mass matrix's and the
        centroidal quantities')."""
        b = self.b
        composite = self.bodies(load, com)
        root = len(self.steps)  # the floating base's body, when there is one
        for i in range(len(self.steps) - 1, -1, -1):
            j = self.steps[i].parent
            if j < 0:
                if self.base is None:
                    continue
                j = root
            moved = self.inertia_to_parent(self.steps[i], composite[i])
            parent = composite[j]
            composite[j] = _Inertia(
                parent.m + moved.m,
                let3(b, parent.h + moved.h),
                _matrix3(b, parent.J + moved.J),
            )
        return composite

    def mass_matrix(self, load, com, armature=()):
        """M(q) (n x n) by the composite-rigid-body algorithm."""
        b = self.b
        composite = self.composites(load, com)
        root = len(self.steps)  # the floating base's body, when there is one
        entries: dict[tuple[int, int, int], Any] = {}
        base_columns: dict[tuple[int, int], tuple[Any, ...]] = {}
        for i, step in enumerate(self.steps):
            inertia = composite[i]
            for c, k in enumerate(self._axes(step)):  # the force of each of its columns
                if step.joint.revolute or step.joint.ball:
                    f, n = let3(b, k.cross(inertia.h)), let3(b, mmul(inertia.J, k))
                else:
                    f, n = let3(b, inertia.m * k), let3(b, inertia.h.cross(k))
                entries[(i, i, c)] = self._pairs(step, f, n)
                child = i
                while self.steps[child].parent >= 0:  # the column's force, up the ancestors
                    f, n = self.to_parent(self.steps[child], f, n)
                    child = self.steps[child].parent
                    entries[(child, i, c)] = self._pairs(self.steps[child], f, n)
                if self.base is not None:  # down to the base frame: its six entries
                    f, n = self.to_parent(self.steps[child], f, n)
                    base_columns[(i, c)] = (*f, *n)
        base = None
        if self.base is not None:
            base = (self._base_inertia(composite[root]), base_columns)
        return self._joint_matrix(entries, armature, base)

    def _axes(self, step: Step) -> list[Any]:
        """The joint's motion axes in its frame: its axis, or a ball joint's three."""
        import sympy as sp

        if step.joint.ball:
            return [sp.Matrix([1 if r == c else 0 for r in range(3)]) for c in range(3)]
        return [self._axis(step)]

    def _pairs(self, step: Step, f, n) -> list[Any]:
        """The joint's motion axes paired with a force (one value per degree of freedom)."""
        if step.joint.ball:
            return list(n)
        return [self._pair(step, f, n)]

    def _base_inertia(self, inertia: _Inertia) -> list[list[Any]]:
        """The 6x6 spatial inertia of the base's composite body (linear rows first): the
        momentum ``(m v + w x h, h x v + J w)`` of each unit base motion."""
        import sympy as sp

        m, h, J = inertia.m, inertia.h, inertia.J
        columns = []
        for k in range(3):
            e = sp.Matrix([1 if i == k else 0 for i in range(3)])
            columns.append((*(m * e), *let3(self.b, h.cross(e))))
        for k in range(3):
            e = sp.Matrix([1 if i == k else 0 for i in range(3)])
            columns.append((*let3(self.b, e.cross(h)), *J[:, k]))
        return [[columns[c][r] for c in range(6)] for r in range(6)]

    def _pair(self, step: Step, f, n) -> Any:
        """The joint's motion axis paired with a force: ``k . n`` or ``k . f``."""
        return _dot(self._axis(step), n if step.joint.revolute else f)

    # -- inverse dynamics ---------------------------------------------------------------------
    def rnea(self, qd, qdd, load, com, armature=()):
        """``tau = M(q) qdd + C(q, qd) qd + g(q)`` (n x 1) by recursive Newton-Euler.

        ``qd``/``qdd`` are the variables' rates (symbols or zeros); gravity enters as the
        base accelerating at ``-g``.
        """
        import sympy as sp

        b, o = self.b, self.offset
        zero = sp.zeros(3, 1)
        g = sp.Matrix([num(x) for x in self.request.gravity_vector])
        bodies = self.bodies(load, com)
        if self.base is None:
            base = (zero, zero, -g, zero)
        else:
            gb = self.base.gravity_in_base(b, g)
            v, w = sp.Matrix(qd[0:3]), sp.Matrix(qd[3:6])
            base = (v, w, let3(b, sp.Matrix(qdd[0:3]) - gb), sp.Matrix(qdd[3:6]))
            base_force = self._body_force(bodies[-1], *base)
        motions: list[tuple[Any, Any, Any, Any]] = []  # (v, w, a, al) of every step frame
        forces = []
        for step, body in zip(self.steps, bodies, strict=False):
            k = self._axis(step)
            at = o + self.at[step.variable]
            v, w, a, al = base if step.parent < 0 else motions[step.parent]
            v, w = self.to_child(step, v, w)
            a, al = self.to_child(step, a, al)
            if step.joint.ball:  # the angular velocity and acceleration in the child frame
                kq, kd = sp.Matrix(qd[at : at + 3]), sp.Matrix(qdd[at : at + 3])
                a = let3(b, a + v.cross(kq))
                al = let3(b, al + w.cross(kq) + kd)
                w = let3(b, w + kq)
                motions.append((v, w, a, al))
                forces.append(self._body_force(body, v, w, a, al))
                continue
            rate = num(step.multiplier) * qd[at]
            acc = num(step.multiplier) * qdd[at]
            kq = k * rate
            if step.joint.revolute:
                a = let3(b, a + v.cross(kq))
                al = let3(b, al + w.cross(kq) + k * acc)
                w = let3(b, w + kq)
            else:
                a = let3(b, a + w.cross(kq) + k * acc)
                v = let3(b, v + kq)
            motions.append((v, w, a, al))
            forces.append(self._body_force(body, v, w, a, al))
        n = self.nv + o
        tau = [sp.Integer(0)] * n
        carried: list[list[tuple[Any, Any]]] = [[] for _ in range(len(self.steps) + 1)]
        for i in range(len(self.steps) - 1, -1, -1):  # children before their parent
            step = self.steps[i]
            f, nn = forces[i]
            if carried[i]:
                f = let3(b, f + sum((c[0] for c in carried[i]), sp.zeros(3, 1)))
                nn = let3(b, nn + sum((c[1] for c in carried[i]), sp.zeros(3, 1)))
            at = o + self.at[step.variable]
            if step.joint.ball:
                for r, e in enumerate(nn):
                    rotor = num(step.joint.armature) * qdd[at + r] if step.joint.armature else 0
                    tau[at + r] += e + rotor
            else:
                joint_tau = self._pair(step, f, nn)
                if step.joint.armature:  # the rotor: armature * the joint's acceleration
                    joint_tau += num(step.joint.armature * step.multiplier) * qdd[at]
                tau[at] += num(step.multiplier) * joint_tau
            if step.parent >= 0 or self.base is not None:  # the base's list is the last
                carried[step.parent].append(self.to_parent(step, f, nn))
        for a_index, value in enumerate(armature):
            if value:
                tau[o + self.at[a_index]] += num(value) * qdd[o + self.at[a_index]]
        if self.base is not None:
            f, nn = base_force
            f = f + sum((c[0] for c in carried[-1]), sp.zeros(3, 1))
            nn = nn + sum((c[1] for c in carried[-1]), sp.zeros(3, 1))
            tau[0:6] = [*f, *nn]
        return sp.Matrix(n, 1, tau)

    def _body_force(self, body: _Inertia, v, w, a, al):
        """``I a + v x* (I v)`` of one body (the force its motion needs, at the origin).

        A body of known mass is taken at its centre of mass ``c``: ``f = m (a + al x c +
        w x v_c)`` with ``v_c = v + w x c``, ``n = c x f + Jc al + w x (Jc w)`` (Newton
        and Euler; ``Jc`` about the centre), which costs less than the spatial product.
        The payload's body (symbolic mass) uses the spatial product itself.
        """
        import sympy as sp

        b = self.b
        m, h, J = body.m, body.h, body.J
        if m == 0:
            return sp.zeros(3, 1), sp.zeros(3, 1)
        if body.com is not None:
            c, Jc = body.com, body.Jc
            vc = let3(b, v + w.cross(c))
            f = let3(b, m * (a + al.cross(c) + w.cross(vc)))
            n = let3(b, c.cross(f) + mmul(Jc, al) + w.cross(let3(b, mmul(Jc, w))))
            return f, n
        p = let3(b, m * v + w.cross(h))  # momentum
        L = let3(b, h.cross(v) + mmul(J, w))
        f = let3(b, m * a + al.cross(h) + w.cross(p))
        n = let3(b, h.cross(a) + mmul(J, al) + v.cross(p) + w.cross(L))
        return f, n


def _ldlt(b: Bindings, M, variables: Sequence[str], source: str):
    """``(L, inv, order)`` of ``P M P^T = L D L^T`` unrolled (unit lower ``L`` by (row,
    column) below the diagonal, ``inv[j] = 1 / D_j``, no square roots; ``order[i]`` the
    variable at position ``i``), every entry bound (value numbering: the same M gives the
    same bindings, so each solve shares them).

    The variables are eliminated last first (children before their parents, the variables
    being parents first): Featherstone's ``L^T D L`` ("Efficient factorization of the
    joint-space inertia matrix for branched kinematic trees", 2005). Eliminating a leaf
    couples only its ancestors, which M couples already, so L keeps M's branch-induced
    zeros (no fill-in) and they are never multiplied: a tree's solve costs what its
    branches do, not n^3.

    A pivot that is exactly zero (a joint variable that moves no mass and no inertia:
    M is singular whatever q) is a DescriptionError naming the joint (``variables``) and
    the description (``source``)."""
    n = M.rows
    order = list(range(n - 1, -1, -1))  # position -> variable: children first
    A = [[M[order[i], order[j]] for j in range(n)] for i in range(n)]
    L: dict[tuple[int, int], Any] = {}
    D: list[Any] = []
    inv: list[Any] = []
    for j in range(n):
        known = _nonzero(L, j, j)
        e = {k: b.let(L[(j, k)] * D[k]) for k in known}  # L_jk D_k
        D.append(b.let(A[j][j] - sum((L[(j, k)] * e[k] for k in known), start=0)))
        if D[j] == 0:
            raise DescriptionError(
                f"{source}: joint {variables[order[j]]!r} moves no mass and no inertia, so "
                "the mass matrix is singular and forward dynamics has no solution; give the "
                "links it moves an <inertial> (or the joint an armature, [dynamics] armature)"
            )
        inv.append(b.let(1 / D[j]))
        for i in range(j + 1, n):
            rest = sum((L[(i, k)] * e[k] for k in known if L[(i, k)] != 0), start=0)
            L[(i, j)] = b.let((A[i][j] - rest) * inv[j])
    return L, inv, order


def _nonzero(L: dict[tuple[int, int], Any], i: int, j: int) -> list[int]:
    """The columns k < j where row i of L is not zero."""
    return [k for k in range(j) if L[(i, k)] != 0]


def solve_ldlt(b: Bindings, M, rhs, variables: Sequence[str], source: str) -> list[Any]:
    """``x`` with ``M x = rhs`` for a symmetric positive definite M, by an unrolled
    ``M = L D L^T`` (:func:`_ldlt`, its order and errors) and two triangular solves."""
    n = M.rows
    L, inv, order = _ldlt(b, M, variables, source)
    y: list[Any] = []
    for i in range(n):
        y.append(b.let(rhs[order[i]] - sum((L[(i, k)] * y[k] for k in _nonzero(L, i, i)), start=0)))
    x: list[Any] = [0] * n
    for i in range(n - 1, -1, -1):
        below = [k for k in range(i + 1, n) if L[(k, i)] != 0]
        x[i] = b.let(y[i] * inv[i] - sum((L[(k, i)] * x[k] for k in below), start=0))
    return [x[order.index(v)] for v in range(n)]


def inverse_ldlt(b: Bindings, M, variables: Sequence[str], source: str) -> Any:
    """``M^-1 = P^T W^T D^-1 W P`` with ``W = L^-1`` (unit lower) from the same factors as
    :func:`solve_ldlt` (its order and errors): about n^3 / 3 multiplications where n solves
    of the unit vectors take n^3; symmetric, the lower triangle computed and mirrored."""
    import sympy as sp

    n = M.rows
    L, inv, order = _ldlt(b, M, variables, source)
    W: dict[tuple[int, int], Any] = {(j, j): sp.Integer(1) for j in range(n)}
    for j in range(n):  # L W = 1, column by column
        for i in range(j + 1, n):
            W[(i, j)] = b.let(-sp.Add(*(L[(i, k)] * W[(k, j)] for k in range(j, i))))
    E = {(k, j): b.let(inv[k] * W[(k, j)]) for j in range(n) for k in range(j, n)}  # D^-1 W
    lower = {
        (i, j): b.let(sp.Add(*(W[(k, i)] * E[(k, j)] for k in range(i, n))))
        for i in range(n)
        for j in range(i + 1)
    }
    at = {v: i for i, v in enumerate(order)}  # variable -> position
    return sp.Matrix(n, n, lambda v, w: lower[(max(at[v], at[w]), min(at[v], at[w]))])
