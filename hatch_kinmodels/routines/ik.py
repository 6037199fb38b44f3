"""What a generated ``ik`` computes: the class's solver as a straight-line program.

:func:`ik_program` runs the solver of the chain's class (``derive.ik``) once at build
time on symbols (the pose's entries, the ``q_near`` hints) with the chain's constants as
numbers, and records each operation as a statement of a small program: the constants
folded in (a product with an exact 0 or 1 of a unit axis disappears, products of
constants are computed once, here, as the C and Python runtimes would), every result
bound to its own name, read by the printers of both backends (``emit/ik.py``), so that
both compute the same operations in the same order. Its statements:

- :class:`Let`: one operation on names and numbers;
- :class:`Roots`: a loop over the up to two roots a runtime helper finds (``trig``:
  every t with a cos t + b sin t = c, as (t, cos t, sin t); ``arc``: the same with a
  and b constants; ``cone``: the up to two heights z of SP2; ``slide``: the up to two
  slides of the Stanford arm's quadratic; ``half...``: the first root only, and whether
  there is a second, for a branch whose second root is its first flipped), with its body;
- :class:`Store`: a helper's roots found once, for a loop further in that does not
  depend on the loops around it (a Puma's elbow, the same for both shoulders);
- :class:`Angle`: SP1's angle of a cross and a dot product (and its cosine and sine),
  ``free`` where both vanish (a family);
- :class:`Guard`: the residuals of a part of the pose its body's candidates share
  (a UR's rotation, per wrist), checked once; :class:`When`: a body run when a value is
  not 0 (the flipped twin of a branch);
- :class:`Keep`: a candidate's joint values and its pose residuals (the chain's
  forward kinematics from the candidate's cosines and sines, minus T), kept when every
  residual is within the tolerance, with its flipped twin where there is one (the same
  pose by an identity: kept when the candidate is, not checked again).

The subproblems are IK-Geo's (SP1-SP4), computed as cosine-sine pairs: no sine or
cosine is taken at run time, and an angle's arc function only once, where it is found.
"""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

from ..derive.ik import IkGeometry

__all__ = [
    "EPS",
    "Angle",
    "Guard",
    "IkProgram",
    "Keep",
    "Let",
    "Name",
    "Num",
    "Roots",
    "Store",
    "When",
    "ik_program",
    "turns_before",
    "unit_normal",
]

EPS = 1e-10
"""Slack of a subproblem's existence test (|cos| <= 1 + EPS) and of the family test."""


@dataclass(frozen=True)
class Num:
    value: float


@dataclass(frozen=True)
class Name:
    name: str


Atom = Num | Name


@dataclass(frozen=True)
class Let:
    """``name = op(args)``; ``op`` one of + - * / neg sqrt atan2 acos."""

    name: str
    op: str
    args: tuple[Atom, ...]


@dataclass(frozen=True)
class Roots:
    """``for names in helper(args): body``."""

    helper: str
    args: tuple[Atom, ...]
    names: tuple[str, ...]
    body: tuple[Statement, ...]


@dataclass(frozen=True)
class Store:
    """``name = helper(args)``: the up to two roots of a helper (each ``size`` values),
    found once and looped over by a later :class:`Roots` of helper ``stored`` (args:
    the name), inside other loops (roots that do not depend on them)."""

    name: str
    helper: str
    args: tuple[Atom, ...]
    size: int


@dataclass(frozen=True)
class Angle:
    """(t, cos t, sin t) = the angle of (x, y), or (free, cos free, sin free) when
    x^2 + y^2 <= EPS^4 (a family: both vanish)."""

    names: tuple[str, str, str]
    y: Atom
    x: Atom
    free: Atom


@dataclass(frozen=True)
class Guard:
    """``if every residual is within the tolerance: body`` (a part of the pose that the
    candidates of ``body`` share, checked once)."""

    residuals: tuple[Atom, ...]
    body: tuple[Statement, ...]


@dataclass(frozen=True)
class When:
    """``if cond is not 0: body``."""

    cond: Atom
    body: tuple[Statement, ...]


@dataclass(frozen=True)
class Keep:
    """A candidate: its six joint values and its twelve pose residuals; ``twin``: the
    values of its flipped twin (the same pose by an identity), kept with it when
    ``pair`` is not 0, without a check of its own."""

    values: tuple[Atom, ...]
    residuals: tuple[Atom, ...]
    twin: tuple[Atom, ...] = ()
    pair: Atom | None = None
    distinct: bool = False
    """Whether it differs from every other candidate by construction (by more than the
    duplicate test's 1e-9 in some joint: another root of an arc function, whose roots
    are 2 acos(ratio) apart, at least 2.8e-7 from 0 and from 2 pi, or a twin, pi apart),
    so that it is appended without the duplicate test."""

    def reads(self) -> tuple[Atom, ...]:
        """Every atom the statement reads."""
        return (
            self.values + self.residuals + self.twin + (() if self.pair is None else (self.pair,))
        )


Statement = Let | Store | Roots | Angle | Guard | When | Keep


@dataclass(frozen=True)
class IkProgram:
    """The solver of one chain: the pose ``T`` as ``rows`` (3 rows of 4 names: R | p),
    the hints (``q_near`` minus the references, solver order), the statements and the
    chain (its references and limits, folded into each candidate's acceptance)."""

    rows: tuple[tuple[str, ...], ...]
    hints: tuple[str, ...]
    body: tuple[Statement, ...]
    geometry: IkGeometry | None = None
    pivot: tuple[str, ...] = ()
    """The names of the held middle joint's cosine and sine (the pose's last row, T[3][0]
    and T[3][1], as the runtime's ``_ik_prepare`` puts them), or none."""

    def lets(self) -> int:
        """The number of operations (for the benchmark's report)."""
        return _count(self.body)


def _count(body) -> int:
    n = 0
    for s in body:
        n += 1 if isinstance(s, (Let, Angle)) else 0
        if isinstance(s, (Roots, Guard, When)):
            n += _count(s.body)
    return n


# -- the recorder --------------------------------------------------------------------------


@dataclass
class _Recorder:
    """The statements being recorded, one block per open loop, and the operations each
    open block has recorded (an operation asked for again, there or in a block inside,
    is the name it got: a * b and b * a alike, exact in IEEE arithmetic)."""

    blocks: list[list[Statement]] = field(default_factory=lambda: [[]])
    names: Iterator[int] = field(default_factory=itertools.count)
    known: list[dict] = field(default_factory=lambda: [{}])

    def fresh(self) -> str:
        return f"v{next(self.names)}"

    def emit(self, statement: Statement) -> None:
        self.blocks[-1].append(statement)

    def let(self, op: str, *args: Atom) -> Name:
        key = (op, tuple(sorted(args, key=repr)) if op in "+*" else args)
        for known in reversed(self.known):
            if key in known:
                return known[key]
        name = Name(self.fresh())
        self.emit(Let(name.name, op, args))
        self.known[-1][key] = name
        return name

    def push(self) -> None:
        self.blocks.append([])
        self.known.append({})

    def pop(self) -> list[Statement]:
        self.known.pop()
        return self.blocks.pop()

    def negation(self, a: Name) -> Name:
        """The name of -a, recorded where it is first needed."""
        return self.let("neg", a)

    @contextmanager
    def roots(self, helper: str, args: tuple, count: int):
        atoms = tuple(atom(a) for a in args)
        names = tuple(self.fresh() for _ in range(count))
        self.push()
        yield tuple(X(self, Name(n)) for n in names)
        body = self.pop()
        self.emit(Roots(helper, atoms, names, tuple(body)))

    def store(self, helper: str, args: tuple, count: int) -> tuple[str, int]:
        """The roots of ``helper(args)`` found here, for :meth:`stored` further in."""
        name = self.fresh()
        self.emit(Store(name, helper, tuple(atom(a) for a in args), count))
        return name, count

    @contextmanager
    def stored(self, store: tuple[str, int]):
        """A loop over the roots :meth:`store` found."""
        with self.roots("stored", (Name(store[0]),), store[1]) as names:
            yield names

    @contextmanager
    def guard(self, residuals):
        atoms = tuple(atom(v) for v in residuals)
        self.push()
        yield
        body = self.pop()
        self.emit(Guard(atoms, tuple(body)))

    @contextmanager
    def when(self, cond):
        a = atom(cond)
        self.push()
        yield
        body = self.pop()
        self.emit(When(a, tuple(body)))

    def angle(self, y, x, free) -> tuple[X, X, X]:
        names = (self.fresh(), self.fresh(), self.fresh())
        self.emit(Angle(names, atom(y), atom(x), atom(free)))  # type: ignore[arg-type]
        return tuple(X(self, Name(n)) for n in names)  # type: ignore[return-value]


def atom(v) -> Atom:
    """The atom of a scalar (a negated name's negation recorded once), or an atom."""
    if isinstance(v, (Num, Name)):
        return v
    if isinstance(v, X):
        if not v.n:
            return v.a
        return v.r.negation(v.a)  # type: ignore[arg-type]
    return Num(float(v))


class X:
    """A recorded scalar: arithmetic on it records statements, constants folded; a sign
    rides along (``n``: the value is minus the name) and costs nothing until a statement
    needs the value itself (a + -b is a - b, -a * -b is a * b: exact in IEEE arithmetic)."""

    __slots__ = ("a", "n", "r")

    def __init__(self, r: _Recorder, a: Atom, n: bool = False):
        if isinstance(a, Num) and n:
            a, n = Num(-a.value), False
        self.r, self.a, self.n = r, a, n

    def _num(self) -> float | None:
        return self.a.value if isinstance(self.a, Num) else None

    def __add__(self, other):
        return _binary(self.r, "+", self, other)

    def __radd__(self, other):
        return _binary(self.r, "+", other, self)

    def __sub__(self, other):
        return _binary(self.r, "-", self, other)

    def __rsub__(self, other):
        return _binary(self.r, "-", other, self)

    def __mul__(self, other):
        return _binary(self.r, "*", self, other)

    def __rmul__(self, other):
        return _binary(self.r, "*", other, self)

    def __truediv__(self, other):
        return _binary(self.r, "/", self, other)

    def __neg__(self):
        return X(self.r, self.a, not self.n)


def _value(v) -> float | None:
    if isinstance(v, X):
        return v._num()
    return float(v)


_ARITHMETIC = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv}


def _signed(r: _Recorder, v) -> tuple[Atom, bool]:
    if isinstance(v, X):
        return v.a, v.n
    return Num(float(v)), False


def _binary(r: _Recorder, op: str, a, b) -> X:
    """a op b, folded: numbers computed here (IEEE doubles, as at run time), x * 0 and
    0 * x are 0, x * 1, x + 0, x - 0 and x / 1 are x, signs carried (x * -1 is -x,
    a - -b is a + b)."""
    va, vb = _value(a), _value(b)
    if va is not None and vb is not None:
        return X(r, Num(_ARITHMETIC[op](va, vb)))
    (ta, na), (tb, nb) = _signed(r, a), _signed(r, b)
    if op in "*/":
        if (op == "*" and (va == 0.0 or vb == 0.0)) or (op == "/" and va == 0.0):
            return X(r, Num(0.0))
        neg = na != nb
        if vb is not None and vb < 0:
            tb, neg = Num(-vb), not neg
        if va is not None and va < 0:
            ta, neg = Num(-va), not neg
        if isinstance(tb, Num) and tb.value == 1.0:
            return X(r, ta, neg)
        if op == "*" and isinstance(ta, Num) and ta.value == 1.0:
            return X(r, tb, neg)
        return X(r, r.let(op, ta, tb), neg)
    if op == "-":
        nb = not nb
    if vb == 0.0:
        return X(r, ta, na)
    if va == 0.0:
        return X(r, tb, nb)
    if isinstance(ta, Num) and ta.value < 0:
        ta, na = Num(-ta.value), not na
    if isinstance(tb, Num) and tb.value < 0:
        tb, nb = Num(-tb.value), not nb
    if na == nb:  # a + b or -(a + b)
        return X(r, r.let("+", ta, tb), na)
    if nb:  # a - b
        return X(r, r.let("-", ta, tb))
    return X(r, r.let("-", tb, ta))  # b - a


# -- vectors and rotations ----------------------------------------------------------------

Vec = tuple
Mat = tuple


def dot(a: Vec, b: Vec):
    out = _mul(a[0], b[0])
    for i in (1, 2):
        out = _add(out, _mul(a[i], b[i]))
    return out


def _mul(a, b):
    if isinstance(a, X) or isinstance(b, X):
        r = a.r if isinstance(a, X) else b.r
        return _binary(r, "*", a, b)
    return a * b


def _add(a, b):
    if isinstance(a, X) or isinstance(b, X):
        r = a.r if isinstance(a, X) else b.r
        return _binary(r, "+", a, b)
    return a + b


def _sub(a, b):
    if isinstance(a, X) or isinstance(b, X):
        r = a.r if isinstance(a, X) else b.r
        return _binary(r, "-", a, b)
    return a - b


def _div(a, b):
    if isinstance(a, X) or isinstance(b, X):
        r = a.r if isinstance(a, X) else b.r
        return _binary(r, "/", a, b)
    return a / b


def cross(a: Vec, b: Vec) -> Vec:
    return (
        _sub(_mul(a[1], b[2]), _mul(a[2], b[1])),
        _sub(_mul(a[2], b[0]), _mul(a[0], b[2])),
        _sub(_mul(a[0], b[1]), _mul(a[1], b[0])),
    )


def vadd(a: Vec, b: Vec) -> Vec:
    return tuple(_add(x, y) for x, y in zip(a, b, strict=True))


def vsub(a: Vec, b: Vec) -> Vec:
    return tuple(_sub(x, y) for x, y in zip(a, b, strict=True))


def scale(s, a: Vec) -> Vec:
    return tuple(_mul(s, x) for x in a)


def mv(m: Mat, v: Vec) -> Vec:
    return tuple(dot(row, v) for row in m)


def mtv(m: Mat, v: Vec) -> Vec:
    return mv(tr(m), v)


def tr(m: Mat) -> Mat:
    return tuple(tuple(m[j][i] for j in range(3)) for i in range(3))


def mm(a: Mat, b: Mat) -> Mat:
    bt = tr(b)
    return tuple(tuple(dot(row, col) for col in bt) for row in a)


IDENTITY: Mat = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def rot(k: Vec, c, s) -> Mat:
    """Rodrigues' rotation about the constant unit axis k with cos c and sin s; a
    diagonal entry of an axis component +-1 is 1 (c + 1 (1 - c)), and 1 - c is
    recorded only where a component multiplies it."""
    x, y, z = k
    one_minus_c: list = []

    def v(u: float):
        if u == 0.0:
            return 0.0
        if not one_minus_c:
            one_minus_c.append(_sub(1.0, c))
        return _mul(u, one_minus_c[0])

    def diag(u):
        return 1.0 if u * u == 1.0 else _add(c, v(u * u))

    return (
        (diag(x), _sub(v(x * y), _mul(z, s)), _add(v(x * z), _mul(y, s))),
        (_add(v(x * y), _mul(z, s)), diag(y), _sub(v(y * z), _mul(x, s))),
        (_sub(v(x * z), _mul(y, s)), _add(v(y * z), _mul(x, s)), diag(z)),
    )


def unit_normal(k: Vec) -> Vec:
    """A unit vector normal to the unit vector k (a constant)."""
    a = (1.0, 0.0, 0.0) if abs(k[0]) < 0.9 else (0.0, 1.0, 0.0)
    n = cross(k, a)
    s = math.sqrt(dot(n, n))
    return (n[0] / s, n[1] / s, n[2] / s)


# -- the subproblems ------------------------------------------------------------------------


@dataclass(frozen=True)
class _Joint:
    """A solved joint's value and its motion: (t, cos t, sin t), or a slide d."""

    t: X
    c: X | None = None
    s: X | None = None


def _neg(j: tuple) -> _Joint:
    """The joint at minus the found angle (the solvers find -t1, -t4)."""
    t, c, s = j
    return _Joint(-t, c, -s)


def _trig(r: _Recorder, a, b, c, free, half: bool = False):
    """Every (t, cos t, sin t) with a cos t + b sin t = c: ``arc`` when a and b are
    constants (their radius, angle, cosine and sine computed here), else ``trig``;
    ``half``: the first root only, with a fourth value not 0 when there is a second."""
    return r.roots(*_trig_call(r, a, b, c, free, half))


def _trig_call(r: _Recorder, a, b, c, free, half: bool = False) -> tuple[str, tuple, int]:
    """(helper, args, size) of ``_trig``."""
    va, vb = _value(a), _value(b)
    prefix, size = ("half", 4) if half else ("", 3)
    if va is not None and vb is not None:
        rad = math.sqrt(va * va + vb * vb)
        if rad > EPS:
            ratio = _binary(r, "/", c, rad)
            return prefix + "arc", (ratio, math.atan2(vb, va), va / rad, vb / rad), size
    return prefix + "trig", (a, b, c, free), size


def _sp4(r, h, k, p, d, free, half: bool = False):
    """Every t with h . rot(k, t) p = d (SP4): a cos t + b sin t = c."""
    kp = dot(k, p)
    hk = dot(h, k)
    a = _sub(dot(h, p), _mul(hk, kp))
    b = dot(cross(h, k), p)
    return _trig(r, a, b, _sub(d, _mul(hk, kp)), free, half)


def _sp3(r, k, p, q, dd, free=0.0):
    """Every t with |rot(k, t) p - q|^2 = dd (SP3), as SP4 over q (``free`` where every
    t is one: p's circle about k all at q's distance, a family)."""
    return _sp4(r, q, k, p, _mul(0.5, _sub(_add(dot(p, p), dot(q, q)), dd)), free)


def _sp3_store(r, k, p, q, dd) -> tuple[str, int]:
    """``_sp3``'s roots found here (:meth:`_Recorder.store`), for a loop further in."""
    h, kp = q, dot(k, p)
    hk = dot(h, k)
    a = _sub(dot(h, p), _mul(hk, kp))
    b = dot(cross(h, k), p)
    d = _mul(0.5, _sub(_add(dot(p, p), dot(q, q)), dd))
    helper, args, size = _trig_call(r, a, b, _sub(d, _mul(hk, kp)), 0.0)
    return r.store(helper, args, size)


def _sp1(r, k, p, q, free):
    """(t, cos t, sin t) with rot(k, t) p = q (SP1): y = k . (p x q), x = p . q -
    (k . p)(k . q), which for k = +-e_i (exactly, as numbers) is the sum of p_j q_j over
    j != i (the same number without the product added and taken away)."""
    y = dot(k, cross(p, q))
    i = _coordinate(k)
    if i is None:
        x = _sub(dot(p, q), _mul(dot(k, p), dot(k, q)))
    else:
        j, m = (j for j in range(3) if j != i)
        x = _add(_mul(p[j], q[j]), _mul(p[m], q[m]))
    return r.angle(y, x, free)


def _coordinate(k: Vec) -> int | None:
    """i when the axis k is +-e_i exactly (numbers), else None."""
    if any(isinstance(v, X) for v in k):
        return None
    ones = [i for i in range(3) if abs(k[i]) == 1.0]
    zeros = [i for i in range(3) if k[i] == 0.0]
    return ones[0] if len(ones) == 1 and len(zeros) == 2 else None


@contextmanager
def _sp2(r, k1, p1, k2, p2, free, half: bool = False):
    """Each (t1, t2) with rot(k1, t1) p1 = rot(k2, t2) p2 (k1, k2 constant, not
    parallel), as joints; t1 = ``free`` where p1 lies on k1 (a family). ``half``: only
    the first, with a third value, not 0 when the cones meet in a second point too."""
    c12 = dot(k1, k2)
    a1, a2 = dot(k1, p1), dot(k2, p2)
    det = 1.0 - c12 * c12
    x = _div(_sub(a1, _mul(c12, a2)), det)
    y = _div(_sub(a2, _mul(c12, a1)), det)
    base = vadd(scale(x, k1), scale(y, k2))
    n = cross(k1, k2)
    size = _mul(0.5, _add(dot(p1, p1), dot(p2, p2)))
    gap = _sub(size, dot(base, base))
    if half:
        with r.roots("halfcone", (gap, size, dot(n, n)), 2) as (z, pair):
            v = vadd(base, scale(z, n))
            yield _sp1(r, k1, p1, v, free), _sp1(r, k2, p2, v, 0.0), pair
        return
    with r.roots("cone", (gap, size, dot(n, n)), 1) as (z,):
        v = vadd(base, scale(z, n))
        yield _sp1(r, k1, p1, v, free), _sp1(r, k2, p2, v, 0.0)


# -- the forward kinematics of a candidate, in pieces ---------------------------------------


@dataclass(frozen=True)
class _Chain:
    """The chain the solver reads: the geometry's axes ``H``, offsets ``P``, tip rotation
    ``R`` and a unit normal of each axis, constants, or with a held joint in the middle
    those of one side turned by its rotation (recorded values: :func:`_chain`)."""

    g: IkGeometry
    H: tuple
    P: tuple
    R: Mat
    normals: tuple

    def rot(self, k: int, j: _Joint) -> Mat:
        return rot(self.H[k], j.c, j.s)

    def head(self, k: int, j: _Joint, A: Mat, pos: Vec) -> tuple[Mat, Vec]:
        """The base-side product after joint k: A rot_k, pos + A rot_k P_{k+1}."""
        if self.g.slide[k]:
            return A, vadd(pos, mv(A, vadd(scale(j.t, self.H[k]), self.P[k + 1])))
        A = mm(A, self.rot(k, j))
        return A, vadd(pos, mv(A, self.P[k + 1]))

    def tail(self, k: int, j: _Joint, S: Mat, w: Vec) -> tuple[Mat, Vec]:
        """The tip-side product from joint k: rot_k S, rot_k (P_{k+1} + w)."""
        if self.g.slide[k]:
            return S, vadd(scale(j.t, self.H[k]), vadd(self.P[k + 1], w))
        R = self.rot(k, j)
        return mm(R, S), mv(R, vadd(self.P[k + 1], w))

    def start(self) -> tuple[Mat, Vec]:
        """The empty tip side: the tip's rotation, no offset."""
        return self.R, (0.0, 0.0, 0.0)


def _rotation_residuals(R: Mat, T) -> list:
    return [_sub(R[i][j], T[i][j]) for i in range(3) for j in range(3)]


def _keep(
    r: _Recorder,
    joints: list[_Joint],
    A: Mat,
    pos: Vec,
    S: Mat | None,
    u: Vec,
    T,
    twin=None,
    distinct: bool = False,
):
    """The candidate ``joints`` with its pose (A S, pos + A u: the base side A, pos of
    the joints before the tip side S, u) against T's rows (``S`` None: the rotation was
    checked by a guard around it); ``twin``: (its flipped twin's joints, the pair flag);
    ``distinct``: see :class:`Keep`; its residuals."""
    res = [] if S is None else _rotation_residuals(mm(A, S), T)
    p = vadd(pos, mv(A, u))
    res += [_sub(p[i], T[i][3]) for i in range(3)]
    atoms = tuple(atom(v) for v in res)
    values = tuple(atom(j.t) for j in joints)
    if twin is None:
        r.emit(Keep(values, atoms))
    else:
        twins = tuple(atom(j.t) for j in twin[0])
        r.emit(Keep(values, atoms, twins, atom(twin[1]), distinct))
    return atoms


def _twin(j4: _Joint, j5: _Joint, j6: _Joint) -> tuple[_Joint, _Joint, _Joint]:
    """(t4 + pi, -t5, t6 + pi): the flipped twin of three joints (``_flips``,
    ``_t5_flips``), with the same rotation rot4 rot5 rot6."""
    return (
        _Joint(j4.t + math.pi, -j4.c, -j4.s),
        _Joint(-j5.t, j5.c, -j5.s),
        _Joint(j6.t + math.pi, -j6.c, -j6.s),
    )


# -- the classes ------------------------------------------------------------------------------


def _wrist(
    r, ch: _Chain, arm: list[_Joint], A3: Mat, pos3: Vec, R06: Mat, hint, T, roots=False
) -> None:
    """Every (t4, t5, t6) of a spherical wrist after the arm: rot4 rot5 rot6 = R03^T R06.
    ``roots``: the arms differ by construction (each another root of an arc function):
    with a flipped twin, so do the candidates (:class:`Keep`'s ``distinct``)."""
    H = ch.H
    M = mm(tr(A3), R06)
    target = mv(M, H[5])
    x = ch.normals[5]

    def keep(J4, J5, J6, twin=None):
        S, u = ch.start()
        for k, j in ((5, J6), (4, J5), (3, J4)):
            S, u = ch.tail(k, j, S, u)
        return _keep(r, [*arm, J4, J5, J6], A3, pos3, S, u, T, twin, roots and twin is not None)

    if not _flips(H[3], H[4], H[5]):
        with _sp2(r, H[3], target, H[4], H[5], -hint[3]) as (j4, j5):
            J4, J5 = _neg(j4), _Joint(*j5)
            N = mm(tr(mm(ch.rot(3, J4), ch.rot(4, J5))), M)
            keep(J4, J5, _Joint(*_sp1(r, H[5], x, mv(N, x), 0.0)))
        return
    with _sp2(r, H[3], target, H[4], H[5], -hint[3], half=True) as (j4, j5, pair):
        J4, J5 = _neg(j4), _Joint(*j5)
        N = mm(tr(mm(ch.rot(3, J4), ch.rot(4, J5))), M)
        J6 = _Joint(*_sp1(r, H[5], x, mv(N, x), 0.0))
        # the other wrist, the same pose: kept with its twin
        keep(J4, J5, J6, ((*arm, *_twin(J4, J5, J6)), pair))


def _flips(h4: Vec, h5: Vec, h6: Vec) -> bool:
    """Whether a wrist's second solution is its first flipped, (t4 + pi, -t5, t6 + pi):
    axis 5 normal to axes 4 and 6, axes 4 and 6 the same line's direction (exactly, as
    numbers), so rot(h4, pi) rot(h5, -t5) rot(h6, pi) = rot(h5, t5)."""
    return dot(h4, h5) == 0.0 and dot(h5, h6) == 0.0 and _same_axis(h4, h6)


def _arm_head(ch: _Chain, joints: list[_Joint]) -> tuple[Mat, Vec]:
    A, pos = IDENTITY, ch.P[0]
    for k, j in enumerate(joints):
        A, pos = ch.head(k, j, A, pos)
    return A, pos


def _sw_parallel(r, ch, R06, w, hint, T) -> None:
    """Spherical wrist, axes 2 and 3 parallel: SP4 (t1), SP3 (t3), SP1 (t2), the wrist."""
    H, P = ch.H, ch.P
    w1 = vsub(w, P[0])
    d = dot(H[1], vadd(vadd(P[1], P[2]), P[3]))
    shared = _shared_elbow(H[0], P[1])
    if shared:
        g0 = vsub(w1, P[1])
        elbows = _sp3_store(r, H[2], P[3], scale(-1.0, P[2]), dot(g0, g0))
    with _sp4(r, H[1], H[0], w1, d, -hint[0]) as a:
        J1 = _neg(a)
        g = vsub(mtv(ch.rot(0, J1), w1), P[1])
        elbow = r.stored(elbows) if shared else _sp3(r, H[2], P[3], scale(-1.0, P[2]), dot(g, g))
        with elbow as j3:
            J3 = _Joint(*j3)
            v = vadd(P[2], mv(ch.rot(2, J3), P[3]))
            J2 = _Joint(*_sp1(r, H[1], v, g, 0.0))
            A3, pos3 = _arm_head(ch, [J1, J2, J3])
            # t1 and t3 are roots of arc functions (SP4, SP3), t2 one angle of them
            _wrist(r, ch, [J1, J2, J3], A3, pos3, R06, hint, T, roots=True)


def _shared_elbow(h1: Vec, p2: Vec) -> bool:
    """Whether an arm's elbow (SP3 of |rot1^T w1 - P2|) is the same for every shoulder:
    P2 along axis 1 (or 0), exactly as numbers, so that rot1^T w1 - P2 = rot1^T (w1 - P2),
    whose length is |w1 - P2| whatever t1 (a Puma's, a KUKA's with no shoulder offset)."""
    return cross(h1, p2) == (0.0, 0.0, 0.0)


def _sw_intersecting(r, ch, R06, w, hint, T) -> None:
    """Spherical wrist, axes 1 and 2 intersecting: SP3 (t3), SP2 (t1, t2), the wrist."""
    H, P = ch.H, ch.P
    w1 = vsub(w, P[0])
    with _sp3(r, H[2], P[3], scale(-1.0, P[2]), dot(w1, w1), hint[2]) as j3:
        J3 = _Joint(*j3)
        v = vadd(P[2], mv(ch.rot(2, J3), P[3]))
        with _sp2(r, H[0], w1, H[1], v, -hint[0]) as (a, j2):
            J1, J2 = _neg(a), _Joint(*j2)
            A3, pos3 = _arm_head(ch, [J1, J2, J3])
            _wrist(r, ch, [J1, J2, J3], A3, pos3, R06, hint, T)


def _sw_prismatic(r, ch, R06, w, hint, T) -> None:
    """Spherical wrist, axes 1 and 2 intersecting, joint 3 prismatic (Stanford arm): the
    slide from the distance to the shoulder (a quadratic), SP2 (t1, t2), the wrist."""
    H, P = ch.H, ch.P
    u = vadd(P[2], P[3])
    w1 = vsub(w, P[0])
    ww = dot(w1, w1)
    b = dot(H[2], u)
    with r.roots("slide", (b, _sub(dot(u, u), ww), ww), 1) as (d,):
        J3 = _Joint(d)
        v = vadd(u, scale(d, H[2]))
        with _sp2(r, H[0], w1, H[1], v, -hint[0]) as (a, j2):
            J1, J2 = _neg(a), _Joint(*j2)
            A3, pos3 = _arm_head(ch, [J1, J2, J3])
            _wrist(r, ch, [J1, J2, J3], A3, pos3, R06, hint, T)


def _three_parallel(r, ch, R06, e, hint, T) -> None:
    """Axes 2, 3, 4 parallel and axes 5, 6 intersecting (UR): SP4 (t1), SP4 (t5), SP1
    (t6), SP1 (t2 + t3 + t4), SP3 (t3), SP1 (t2)."""
    H, P = ch.H, ch.P
    # the sense of axes 3 and 4 along axis 2 (at the reference: parallel at every held value)
    s3 = 1.0 if dot(ch.g.H[1], ch.g.H[2]) > 0 else -1.0
    s4 = 1.0 if dot(ch.g.H[1], ch.g.H[3]) > 0 else -1.0
    e1 = vsub(e, P[0])
    x = ch.normals[1]
    d = dot(H[1], vadd(vadd(vadd(P[1], P[2]), P[3]), P[4]))
    with _sp4(r, H[1], H[0], e1, d, -hint[0]) as a:
        J1 = _neg(a)
        R1 = ch.rot(0, J1)
        A1, pos1 = ch.head(0, J1, IDENTITY, P[0])
        M = mm(tr(R1), R06)  # rot2 rot3 rot4 rot5 rot6
        d5 = dot(H[1], mv(M, H[5]))

        def wrist(J5, J6, total, checked=None):
            """The elbows of (t1, t5, t6, t2 + s3 t3 + s4 t4 = total); the rotation's
            residuals of its guard (``checked``: a twin's, the same rotation)."""
            N = mm(M, tr(mm(ch.rot(4, J5), ch.rot(5, J6))))  # rot2 rot3 rot4
            g = vsub(vsub(mtv(R1, e1), P[1]), mv(N, P[4]))
            S, u = ch.start()
            for k, j in ((5, J6), (4, J5)):
                S, u = ch.tail(k, j, S, u)
            if not (_same_axis(H[1], H[2]) and _same_axis(H[1], H[3])):
                _elbows(r, ch, g, total, (s3, s4), (A1, pos1), (J1, J5, J6), (S, u), T)
                return None
            # rot2 rot3 rot4 is rot(h2, total): the candidates' rotation, checked once
            if checked is None:
                rotation = mm(mm(R1, ch.rot(1, total)), S)
                checked = tuple(atom(v) for v in _rotation_residuals(rotation, T))
            with r.guard(checked):
                _elbows(r, ch, g, total, (s3, s4), (A1, pos1), (J1, J5, J6), (None, u), T)
            return checked

        def first(j5) -> tuple[_Joint, _Joint, _Joint]:
            J5 = _Joint(*j5)
            R5 = ch.rot(4, J5)
            J6 = _Joint(*_sp1(r, H[5], mtv(M, H[1]), mtv(R5, H[1]), hint[5]))
            N = mm(M, tr(mm(R5, ch.rot(5, J6))))
            return J5, J6, _Joint(*_sp1(r, H[1], x, mv(N, x), 0.0))

        if not _t5_flips(H[1], H[4], H[5]):
            with _sp4(r, H[1], H[4], H[5], d5, 0.0) as j5:
                wrist(*first(j5))
            return
        # axis 5 normal to axis 2, axis 6 along it: the other t5 is -t5, with t6 + pi and
        # the total + pi (rot(h5, -t5) = rot(h2, pi) rot(h5, t5) rot(h2, -pi))
        with _sp4(r, H[1], H[4], H[5], d5, 0.0, half=True) as (t5, c5, s5, pair):
            J5, J6, total = first((t5, c5, s5))
            checked = wrist(J5, J6, total)
            with r.when(pair):  # the same rotation as its twin's: checked with it
                total2, J5b, J6b = _twin(total, J5, J6)
                wrist(J5b, J6b, total2, checked)


def _t5_flips(h2: Vec, h5: Vec, h6: Vec) -> bool:
    """Whether a three-parallel arm's second t5 is its first flipped, (-t5, t6 + pi, the
    total + pi): axis 5 normal to axis 2, axis 6 along it (exactly, as numbers)."""
    return dot(h2, h5) == 0.0 and _same_axis(h2, h6)


def _same_axis(a: Vec, b: Vec) -> bool:
    """Whether b is a or -a exactly (as numbers)."""
    return tuple(a) == tuple(b) or tuple(a) == tuple(-v for v in b)


def _elbows(r, ch, g, total, senses, head, joints, tail, T) -> None:
    """The elbows (t3, t2) of a three-parallel arm and the t4 that completes the total,
    each a candidate with its forward kinematics (the tip side ``tail`` from joint 5;
    its rotation None: checked by a guard, the product of joints 2-4 is rot(h2, total))."""
    H, P = ch.H, ch.P
    s3, s4 = senses
    J1, J5, J6 = joints
    S, u = tail
    with _sp3(r, H[2], P[3], scale(-1.0, P[2]), dot(g, g)) as j3:
        J3 = _Joint(*j3)
        v = vadd(P[2], mv(ch.rot(2, J3), P[3]))
        J2 = _Joint(*_sp1(r, H[1], v, g, 0.0))
        # t4 = s4 (total - t2 - s3 t3), its cosine and sine by the angle sums
        ca = total.c * J2.c + total.s * J2.s
        sa = total.s * J2.c - total.c * J2.s
        cb = ca * J3.c + sa * (s3 * J3.s)
        sb = sa * J3.c - ca * (s3 * J3.s)
        J4 = _Joint((total.t - J2.t - s3 * J3.t) * s4, cb, s4 * sb)
        for k, j in ((3, J4), (2, J3), (1, J2)):
            S, u = ch.tail(k, j, S, u) if S is not None else (None, ch.tail(k, j, IDENTITY, u)[1])
        _keep(r, [J1, J2, J3, J4, J5, J6], *head, S, u, T)


def _position_parallel(r, ch, w, hint, finish) -> None:
    """Joints 1-3 putting their last point at w, axes 2 and 3 parallel: SP4 (t1), SP3
    (t3), SP1 (t2) (``_sw_parallel``'s arm, w for the wrist centre); each arm, with its
    base side (rotation and point), to ``finish``."""
    H, P = ch.H, ch.P
    w1 = vsub(w, P[0])
    d = dot(H[1], vadd(vadd(P[1], P[2]), P[3]))
    with _sp4(r, H[1], H[0], w1, d, -hint[0]) as a:
        J1 = _neg(a)
        g = vsub(mtv(ch.rot(0, J1), w1), P[1])
        with _sp3(r, H[2], P[3], scale(-1.0, P[2]), dot(g, g)) as j3:
            J3 = _Joint(*j3)
            v = vadd(P[2], mv(ch.rot(2, J3), P[3]))
            J2 = _Joint(*_sp1(r, H[1], v, g, 0.0))
            finish([J1, J2, J3], *_arm_head(ch, [J1, J2, J3]))


def _position_intersecting(r, ch, w, hint, finish) -> None:
    """Joints 1-3 putting their last point at w, axes 1 and 2 meeting: SP3 (t3), SP2 (t1,
    t2); each arm to ``finish``."""
    H, P = ch.H, ch.P
    w1 = vsub(w, P[0])
    with _sp3(r, H[2], P[3], scale(-1.0, P[2]), dot(w1, w1), hint[2]) as j3:
        J3 = _Joint(*j3)
        v = vadd(P[2], mv(ch.rot(2, J3), P[3]))
        with _sp2(r, H[0], w1, H[1], v, -hint[0]) as (a, j2):
            J1, J2 = _neg(a), _Joint(*j2)
            finish([J1, J2, J3], *_arm_head(ch, [J1, J2, J3]))


def _tip_only(r, ch, R06, hint, T):
    """A 3-joint chain's candidate: the tip's position alone."""
    return lambda arm, A, pos: _keep(r, arm, A, pos, None, (0.0, 0.0, 0.0), T)


def _roll(r, ch, R06, hint, T):
    """A 4-joint chain's: t4 from rot4 = A3^T R06 (SP1 on a normal of axis 4), the pose."""

    def finish(arm, A, pos):
        M = mm(tr(A), R06)
        x = ch.normals[3]
        J4 = _Joint(*_sp1(r, ch.H[3], x, mv(M, x), hint[3]))
        S, u = ch.tail(3, J4, *ch.start())
        _keep(r, [*arm, J4], A, pos, S, u, T)

    return finish


def _wrist2(r, ch, R06, hint, T):
    """A 5-joint chain's: rot4 rot5 = A3^T R06 = M, t4 from rot4 h5 = M h5 (SP1), t5 from
    a normal of axis 5 (SP1), the pose."""

    def finish(arm, A, pos):
        J4, J5, S, u = _last_two(r, ch, 3, mm(tr(A), R06), hint)
        _keep(r, [*arm, J4, J5], A, pos, S, u, T)

    return finish


def _last_two(r, ch, a, M, hint):
    """The chain's last two joints a, a + 1 (axes not parallel) from their rotation
    rot_a rot_a+1 = M: t_a from rot_a h_a+1 = M h_a+1 (SP1), t_a+1 from a normal of its
    axis (SP1); their joints and the tail from joint a (``ch.tail``)."""
    H, b = ch.H, a + 1
    Ja = _Joint(*_sp1(r, H[a], H[b], mv(M, H[b]), hint[a]))
    x = ch.normals[b]
    Jb = _Joint(*_sp1(r, H[b], x, mtv(ch.rot(a, Ja), mv(M, x)), hint[b]))
    S, u = ch.start()
    for k, j in ((b, Jb), (a, Ja)):
        S, u = ch.tail(k, j, S, u)
    return Ja, Jb, S, u


def _one_axis(r, ch, R06, p, hint, T) -> None:
    """One joint: rot1 = R06 (SP1 on a normal of axis 1), the pose."""
    x = ch.normals[0]
    J1 = _Joint(*_sp1(r, ch.H[0], x, mv(R06, x), hint[0]))
    S, u = ch.tail(0, J1, *ch.start())
    _keep(r, [J1], IDENTITY, ch.P[0], S, u, T)


def _two_axes(r, ch, R06, p, hint, T) -> None:
    """Two joints, axes not parallel: rot1 rot2 = R06, t1 from rot1 h2 = R06 h2 (SP1), t2
    from a normal of axis 2 (SP1), the pose."""
    J1, J2, S, u = _last_two(r, ch, 0, R06, hint)
    _keep(r, [J1, J2], IDENTITY, ch.P[0], S, u, T)


def _two_parallel(r, ch, R06, p, hint, T) -> None:
    """Two parallel joints (a planar arm): |P1 + rot2 P2| = |p - P0| (SP3, t2), then
    rot1 (P1 + rot2 P2) = p - P0 (SP1, t1), the pose."""
    H, P = ch.H, ch.P
    w1 = vsub(p, P[0])
    with _sp3(r, H[1], P[2], scale(-1.0, P[1]), dot(w1, w1)) as j2:
        J2 = _Joint(*j2)
        v = vadd(P[1], mv(ch.rot(1, J2), P[2]))
        J1 = _Joint(*_sp1(r, H[0], v, w1, hint[0]))
        S, u = ch.start()
        for k, j in ((1, J2), (0, J1)):
            S, u = ch.tail(k, j, S, u)
        _keep(r, [J1, J2], IDENTITY, P[0], S, u, T)


_ARMS = {"parallel": _position_parallel, "intersecting": _position_intersecting}
_FINISH = {"position": _tip_only, "roll": _roll, "wrist2": _wrist2}
"""The chains of 3-5 joints: joints 1-3 (``_ARMS``, by the class's second word) for a
point, then what the class's first word adds (``_FINISH``)."""
_ONE_TWO = {"one_axis": _one_axis, "two_axes": _two_axes, "two_parallel": _two_parallel}


_SOLVERS = {
    "spherical_wrist_parallel": _sw_parallel,
    "spherical_wrist_intersecting": _sw_intersecting,
    "three_parallel": _three_parallel,
    "spherical_wrist_prismatic": _sw_prismatic,
}


def ik_program(g: IkGeometry) -> IkProgram:
    """The solver of ``g``'s class with its constants, as a program (dead operations
    dropped)."""
    r = _Recorder()
    rows = (
        ("T00", "T01", "T02", "T03"),
        ("T10", "T11", "T12", "T13"),
        ("T20", "T21", "T22", "T23"),
    )
    hints = tuple(f"h{k}" for k in range(len(g.H)))
    T = tuple(tuple(X(r, Name(n)) for n in row) for row in rows)
    hint = tuple(X(r, Name(n)) for n in hints)
    pivot = ("T30", "T31") if g.pivot is not None else ()
    ch, T = _chain(r, g, T, tuple(X(r, Name(n)) for n in pivot))
    p = tuple(row[3] for row in T)
    n = len(g.H)
    if n < 6:
        R06 = None if n == 3 else mm(tuple(row[:3] for row in T), tr(ch.R))
        if g.ik_class in _ONE_TWO:
            _ONE_TWO[g.ik_class](r, ch, R06, p, hint, T)
        else:
            first, second = g.ik_class.split("_")
            w = p if n == 3 else vsub(p, mv(R06, ch.P[n]))  # where T puts the arm's point
            _ARMS[second](r, ch, w, hint, _FINISH[first](r, ch, R06, hint, T))
    else:
        R06 = mm(tuple(row[:3] for row in T), tr(ch.R))
        _SOLVERS[g.ik_class](r, ch, R06, vsub(p, mv(R06, ch.P[6])), hint, T)
    inputs = {n for row in rows for n in row} | set(hints) | set(pivot)
    return IkProgram(rows, hints, _hoist(_live(tuple(r.blocks[0])), inputs), g, pivot)


def turns_before(split: int, n: int) -> bool:
    """Whether a held middle joint after ``split`` of ``n`` solved joints turns the joints
    before it (fewer than after it) rather than those after it."""
    return split < n - split


def _chain(r: _Recorder, g: IkGeometry, T, turn: tuple) -> tuple[_Chain, tuple]:
    """The chain the solver reads, and the pose it solves. With a held joint in the
    middle (``g.pivot``; ``turn``: the cosine and sine of its value, from the pose's last
    row) the side with fewer solved joints turns: the joints after it about its line by
    the held value (their axes, offsets and the tip's rotation rotated: T as it is), or
    those before it by minus the value with the pose (T taken to the frame after the held
    joint's motion, G^-1 T), so that the other side's axes stay constants."""
    normals = tuple(unit_normal(h) for h in g.H)
    if g.pivot is None:
        return _Chain(g, g.H, g.P, g.R, normals), T
    pv, (c, s) = g.pivot, turn
    n, k = len(g.H), pv.split
    Rt = rot(pv.axis, c, s)
    if turns_before(k, n):  # the joints before it turn back: rot^T, the pose too
        Rt = tr(Rt)
        turned = range(k)
        P = [vadd(pv.point, mv(Rt, pv.first)), *(mv(Rt, g.P[j]) for j in range(1, k))]
        P += [vadd(pv.after, mv(Rt, pv.before)), *g.P[k + 1 :]]
        rows = mm(Rt, tuple(row[:3] for row in T))
        p = vadd(pv.point, mv(Rt, vsub(tuple(row[3] for row in T), pv.point)))
        T = tuple((*rows[i], p[i]) for i in range(3))
        R = g.R
    else:
        turned = range(k, n)
        P = [*g.P[:k], vadd(pv.before, mv(Rt, pv.after))]
        P += [mv(Rt, g.P[j]) for j in range(k + 1, n + 1)]
        R = mm(Rt, g.R)
    H = tuple(mv(Rt, h) if j in turned else h for j, h in enumerate(g.H))
    normals = tuple(mv(Rt, v) if j in turned else v for j, v in enumerate(normals))
    return _Chain(g, H, tuple(P), R, normals), T


def _pure(s: Let) -> bool:
    """Whether ``s`` may run where its loop did not (no exception, no NaN of its own)."""
    if s.op in ("+", "-", "*", "neg"):
        return True
    return s.op == "/" and isinstance(s.args[1], Num) and s.args[1].value != 0.0


def _hoist(body: tuple[Statement, ...], bound: set[str]) -> tuple[Statement, ...]:
    """``body`` with each pure operation of a loop whose arguments are bound before the
    loop (loop-invariant: a t1-only product inside the t3 loop) moved in front of it, in
    order, so that it runs once per outer iteration (the same operation on the same
    values: the same number). ``bound``: the names bound before ``body`` (updated)."""
    out: list[Statement] = []
    for s in body:
        if isinstance(s, Roots):
            inner = _hoist(s.body, bound | set(s.names))
            kept: list[Statement] = []
            for t in inner:
                if (
                    isinstance(t, Let)
                    and _pure(t)
                    and all(not isinstance(a, Name) or a.name in bound for a in t.args)
                ):
                    out.append(t)
                    bound.add(t.name)
                else:
                    kept.append(t)
            s = Roots(s.helper, s.args, s.names, tuple(kept))
            bound.update(s.names)
        elif isinstance(s, Guard):
            s = Guard(s.residuals, _hoist(s.body, set(bound)))
        elif isinstance(s, When):
            s = When(s.cond, _hoist(s.body, set(bound)))
        elif isinstance(s, Let):
            bound.add(s.name)
        elif isinstance(s, Angle):
            bound.update(s.names)
        elif isinstance(s, Store):
            bound.add(s.name)
        out.append(s)
    return tuple(out)


def _live(body: tuple[Statement, ...]) -> tuple[Statement, ...]:
    """``body`` without the operations nothing reads (names are bound once)."""
    used: set[str] = set()

    def reads(atoms) -> None:
        used.update(a.name for a in atoms if isinstance(a, Name))

    def mark(block) -> None:
        for s in reversed(block):
            if isinstance(s, (Let, Store)):
                if s.name in used:
                    reads(s.args)
            elif isinstance(s, Angle):
                if used.intersection(s.names):
                    reads((s.y, s.x, s.free))
            elif isinstance(s, Roots):
                mark(s.body)
                reads(s.args)
            elif isinstance(s, Guard):
                mark(s.body)
                reads(s.residuals)
            elif isinstance(s, When):
                mark(s.body)
                reads((s.cond,))
            else:
                reads(s.reads())

    def prune(block) -> tuple[Statement, ...]:
        out: list[Statement] = []
        for s in block:
            if isinstance(s, (Let, Store)) and s.name not in used:
                continue
            if isinstance(s, Angle) and not used.intersection(s.names):
                continue
            if isinstance(s, Roots):
                s = Roots(s.helper, s.args, s.names, prune(s.body))
            elif isinstance(s, Guard):
                s = Guard(s.residuals, prune(s.body))
            elif isinstance(s, When):
                s = When(s.cond, prune(s.body))
            out.append(s)
        return tuple(out)

    mark(body)
    return prune(body)
