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
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import DescriptionError
from .chain import Plan, Step, Trig, apply_motion, let3, motion_terms
from .inertia import rigid_groups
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

    def __init__(self, request: ModelRequest, plan: Plan, b: Bindings, trig: Trig) -> None:
        self.request, self.plan, self.b, self.trig = request, plan, b, trig
        self.steps = plan.steps
        self.groups = rigid_groups(request, plan)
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
        motion = self._motion(step)
        if motion is not None:
            return apply_motion(b, motion, v1, True), apply_motion(b, motion, w1, True)
        return let3(b, v1 + w1.cross(self._displacement(step))), w1

    def to_parent(self, step: Step, f, n):
        """A force from the step's frame to the previous frame."""
        b = self.b
        motion = self._motion(step)
        if motion is not None:
            f, n = apply_motion(b, motion, f, False), apply_motion(b, motion, n, False)
        else:
            n = let3(b, n + self._displacement(step).cross(f))
        Rp, pp = step.P[:3, :3], smat(step.P[:3, 3].reshape(3, 1))
        f2 = let3(b, nmul(Rp, f))
        return f2, let3(b, nmul(Rp, n) + pp.cross(f2))

    def inertia_to_parent(self, step: Step, inertia: _Inertia) -> _Inertia:
        """A spatial inertia from the step's frame to the previous frame."""
        b = self.b
        m, h, J = inertia.m, inertia.h, inertia.J
        motion = self._motion(step)
        if motion is not None:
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
        """Each step's rigid group as a spatial inertia; the payload (``load`` kg at ``com``
        in the tip frame) joins the last one."""
        import sympy as sp

        out = [
            _Inertia(
                num(g.mass),
                smat(np.array(g.moment).reshape(3, 1)),
                smat(g.inertia),
                smat(np.array(g.com).reshape(3, 1)),
                smat(g.inertia_com),
            )
            for g in self.groups
        ]
        if self.plan.tip_step >= 0:  # the payload, in the tip's step frame
            rest = self.plan.rest
            r = let3(self.b, smat(rest[:3, :3]) * sp.Matrix(com) + smat(rest[:3, 3].reshape(3, 1)))
            tip = out[self.plan.tip_step]
            out[self.plan.tip_step] = _Inertia(
                tip.m + load,
                let3(self.b, tip.h + load * r),
                _matrix3(self.b, tip.J + load * _k(r)),
            )
        return out

    def _joint_matrix(self, entries: dict[tuple[int, int], Any], armature, n: int):
        """Joint-level symmetric ``entries`` summed into the variables (mimic multipliers),
        with each joint's and each variable's armature on the diagonal."""
        import sympy as sp

        M = [[sp.Integer(0)] * n for _ in range(n)]
        for (i, j), e in entries.items():
            si, sj = self.steps[i], self.steps[j]
            term = num(si.multiplier * sj.multiplier) * e
            M[si.variable][sj.variable] += term
            if i != j:
                M[sj.variable][si.variable] += term
        for step in self.steps:
            if step.joint.armature:
                M[step.variable][step.variable] += num(step.joint.armature * step.multiplier**2)
        for a, value in enumerate(armature):
            if value:
                M[a][a] += num(value)
        return sp.Matrix(n, n, lambda a, c: M[a][c])

    # -- mass matrix --------------------------------------------------------------------------
    def mass_matrix(self, load, com, armature=()):
        """M(q) (n x n) by the composite-rigid-body algorithm."""
        b = self.b
        composite = self.bodies(load, com)
        for i in range(len(self.steps) - 1, -1, -1):  # children before their parent
            j = self.steps[i].parent
            if j < 0:
                continue
            moved = self.inertia_to_parent(self.steps[i], composite[i])
            parent = composite[j]
            composite[j] = _Inertia(
                parent.m + moved.m,
                let3(b, parent.h + moved.h),
                _matrix3(b, parent.J + moved.J),
            )
        entries: dict[tuple[int, int], Any] = {}
        for i, step in enumerate(self.steps):
            k, inertia = self._axis(step), composite[i]
            if step.joint.revolute:
                f, n = let3(b, k.cross(inertia.h)), let3(b, mmul(inertia.J, k))
            else:
                f, n = let3(b, inertia.m * k), let3(b, inertia.h.cross(k))
            entries[(i, i)] = self._pair(step, f, n)
            child = i
            while self.steps[child].parent >= 0:  # the column's force, up the ancestors
                f, n = self.to_parent(self.steps[child], f, n)
                child = self.steps[child].parent
                entries[(child, i)] = self._pair(self.steps[child], f, n)
        return self._joint_matrix(entries, armature, len(self.plan.variables))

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

        b = self.b
        zero = sp.zeros(3, 1)
        base = (zero, zero, sp.Matrix([num(-x) for x in self.request.gravity_vector]), zero)
        motions: list[tuple[Any, Any, Any, Any]] = []  # (v, w, a, al) of every step frame
        forces = []
        for step, body in zip(self.steps, self.bodies(load, com), strict=True):
            k = self._axis(step)
            rate = num(step.multiplier) * qd[step.variable]
            acc = num(step.multiplier) * qdd[step.variable]
            v, w, a, al = base if step.parent < 0 else motions[step.parent]
            v, w = self.to_child(step, v, w)
            a, al = self.to_child(step, a, al)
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
        n = len(self.plan.variables)
        tau = [sp.Integer(0)] * n
        carried: list[list[tuple[Any, Any]]] = [[] for _ in self.steps]
        for i in range(len(self.steps) - 1, -1, -1):  # children before their parent
            step = self.steps[i]
            f, nn = forces[i]
            if carried[i]:
                f = let3(b, f + sum((c[0] for c in carried[i]), sp.zeros(3, 1)))
                nn = let3(b, nn + sum((c[1] for c in carried[i]), sp.zeros(3, 1)))
            joint_tau = self._pair(step, f, nn)
            if step.joint.armature:  # the rotor: armature * the joint's acceleration
                joint_tau += num(step.joint.armature * step.multiplier) * qdd[step.variable]
            tau[step.variable] += num(step.multiplier) * joint_tau
            if step.parent >= 0:
                carried[step.parent].append(self.to_parent(step, f, nn))
        for a_index, value in enumerate(armature):
            if value:
                tau[a_index] += num(value) * qdd[a_index]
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
    """``(L, inv)`` of ``M = L D L^T`` unrolled (unit lower ``L`` by (row, column) below
    the diagonal, ``inv[j] = 1 / D_j``, no square roots), every entry bound (value
    numbering: the same M gives the same bindings, so each solve shares them).

    A pivot that is exactly zero (a joint variable that moves no mass and no inertia:
    M is singular whatever q) is a DescriptionError naming the joint (``variables``) and
    the description (``source``)."""
    n = M.rows
    L: dict[tuple[int, int], Any] = {}
    D: list[Any] = []
    inv: list[Any] = []
    for j in range(n):
        e = [b.let(L[(j, k)] * D[k]) for k in range(j)]  # L_jk D_k
        D.append(b.let(M[j, j] - sum((L[(j, k)] * e[k] for k in range(j)), start=0)))
        if D[j] == 0:
            raise DescriptionError(
                f"{source}: joint {variables[j]!r} moves no mass and no inertia, so the mass "
                "matrix is singular and forward dynamics has no solution; give the links it "
                "moves an <inertial> (or the joint an armature, [dynamics] armature)"
            )
        inv.append(b.let(1 / D[j]))
        for i in range(j + 1, n):
            rest = sum((L[(i, k)] * e[k] for k in range(j)), start=0)
            L[(i, j)] = b.let((M[i, j] - rest) * inv[j])
    return L, inv


def solve_ldlt(b: Bindings, M, rhs, variables: Sequence[str], source: str) -> list[Any]:
    """``x`` with ``M x = rhs`` for a symmetric positive definite M, by an unrolled
    ``M = L D L^T`` (:func:`_ldlt`, its errors) and two triangular solves."""
    n = M.rows
    L, inv = _ldlt(b, M, variables, source)
    y: list[Any] = []
    for i in range(n):
        y.append(b.let(rhs[i] - sum((L[(i, k)] * y[k] for k in range(i)), start=0)))
    x: list[Any] = [0] * n
    for i in range(n - 1, -1, -1):
        x[i] = b.let(y[i] * inv[i] - sum((L[(k, i)] * x[k] for k in range(i + 1, n)), start=0))
    return x


def inverse_ldlt(b: Bindings, M, variables: Sequence[str], source: str) -> Any:
    """``M^-1 = W^T D^-1 W`` with ``W = L^-1`` (unit lower) from the same factors as
    :func:`solve_ldlt` (its errors): about n^3 / 3 multiplications where n solves of the
    unit vectors take n^3; symmetric, the lower triangle computed and mirrored."""
    import sympy as sp

    n = M.rows
    L, inv = _ldlt(b, M, variables, source)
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
    return sp.Matrix(n, n, lambda i, j: lower[(max(i, j), min(i, j))])
