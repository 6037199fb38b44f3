"""The ik solver as a recorded program (``routines/ik.py``) and its printers
(``emit/ik.py``): constants folded exactly, signs carried for free, an operation asked
for twice recorded once where that is valid, dead operations dropped, the printed
wrap equal to remainder()'s, and the printed Python solver run on its own."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hatch_kinmodels.derive import derive
from hatch_kinmodels.derive.kinds import closure
from hatch_kinmodels.emit.ik import c_solver, py_wrap, python_solver
from hatch_kinmodels.emit.runtime import helper
from hatch_kinmodels.routines import ik
from hatch_kinmodels.routines.ik import Let, Name, Num, Roots, X, _live, _Recorder
from tests.helpers.ik import ik_module, spec_request


def _names(r: _Recorder, *names: str) -> list[X]:
    return [X(r, Name(n)) for n in names]


def _lets(r: _Recorder) -> list[Let]:
    return [s for s in r.blocks[-1] if isinstance(s, Let)]


def test_products_with_exact_zeros_and_ones_and_constants_fold_to_nothing():
    r = _Recorder()
    (a,) = _names(r, "a")
    assert (a * 0.0).a == Num(0.0) and (0.0 * a).a == Num(0.0)
    assert (a * 1.0).a == Name("a") and (a + 0.0).a == Name("a") and (a - 0.0).a == Name("a")
    assert (X(r, Num(0.1)) * 3.0).a == Num(0.1 * 3.0)  # computed here, as IEEE doubles
    assert not _lets(r)
    rot = ik.rot((0.0, 0.0, 1.0), a, X(r, Name("s")))
    assert [ik.atom(v) for v in rot[2]] == [Num(0.0), Num(0.0), Num(1.0)]  # about z
    assert all(v.a == Name("a") and not v.n for v in (rot[0][0], rot[1][1]))  # c, -s; s, c
    assert [type(v) for v in rot[0][:2]] == [X, X] and rot[0][1].n
    assert not _lets(r)  # no operation recorded for a rotation about a coordinate axis


def test_signs_ride_along_until_a_value_is_needed():
    r = _Recorder()
    a, b = _names(r, "a", "b")
    na = -a
    assert na.a == Name("a") and na.n and not _lets(r)
    s = b - na  # b - -a = a + b
    assert [(x.op, x.args) for x in _lets(r)] == [("+", (Name("b"), Name("a")))]
    p = na * -b  # -a * -b = a * b
    assert not p.n and _lets(r)[-1].op == "*"
    q = na * b
    assert q.n and q.a == Name(_lets(r)[-1].name)
    assert ik.atom(na) == Name(_lets(r)[-1].name) and _lets(r)[-1].op == "neg"
    assert s.a != p.a


def test_an_operation_asked_twice_is_one_name_in_its_block_and_blocks_inside():
    r = _Recorder()
    a, b = _names(r, "a", "b")
    ab = a * b
    assert (b * a).a == ab.a  # a * b is b * a in IEEE arithmetic
    assert (a - b).a != (b - a).a
    with r.roots("cone", (a, b, 1.0), 1) as (z,):
        inside = a * b
        zz = z * a
    assert inside.a == ab.a
    with r.roots("cone", (a, b, 1.0), 1) as (w,):
        again = w * a  # a sibling block does not see the first one's operations
        assert again.a != zz.a
    loops = [s for s in r.blocks[0] if isinstance(s, Roots)]
    assert len(loops) == 2 and all(len(s.body) == 1 for s in loops)


def test_operations_nothing_reads_are_dropped():
    r = _Recorder()
    a, b = _names(r, "a", "b")
    _ = a * b
    kept = a + b
    with r.roots("cone", (kept, 1.0, 1.0), 1) as (z,):
        _ = z * z
    body = _live(tuple(r.blocks[0]))
    assert [s.op for s in body if isinstance(s, Let)] == ["+"]
    assert body[-1].body == ()


@pytest.mark.parametrize("scale", [1.0, 3.0, 1e3])
def test_the_printed_wrap_is_remainders_with_minus_pi_as_pi(scale):
    namespace = {"_PI": math.pi, "_TWO_PI": 2 * math.pi, "_remainder": math.remainder}
    code = "\n".join(["q = x", *py_wrap("q")])
    rng = np.random.default_rng(int(scale))
    values = [*rng.uniform(-10 * scale, 10 * scale, 2000), math.pi, -math.pi, 3 * math.pi]
    values += [-3 * math.pi, 9.0, -9.0, 0.0, -0.0, np.nextafter(math.pi, 4.0)]
    for x in values:
        exec(code, namespace, local := {"x": float(x)})
        expected = math.remainder(x, 2 * math.pi)
        expected = math.pi if expected <= -math.pi else expected
        assert local["q"] == expected and -math.pi < local["q"] <= math.pi, x


def test_the_printed_solver_runs_with_the_runtime_alone():
    """A UR-like chain's printed ``_ik_solve`` with only the pasted runtime: the pose
    of each solution is T, and the configuration that made T is among them."""
    module = ik_module("ur5")
    request = dataclasses.replace(spec_request("ur5"), kinds=closure({"kinematics", "ik"}))
    g = derive(request).output("ik")
    source = python_solver(ik.ik_program(g), g)
    namespace: dict = {"math": math}
    head = "import itertools as _itertools\nimport math as _math\n"
    exec(head + helper("ik").text + "\n" + source, namespace)
    q = np.array([0.3, -1.1, 1.4, -0.2, 0.9, 2.1])
    T = module.fk(q)
    found = namespace["_ik_solve"](T.tolist(), (0.0,) * 6, False)
    assert len(found) == 8
    assert max(float(np.abs(module.fk(np.array(s)) - T).max()) for s in found) <= 1e-12
    assert min(float(np.abs(np.array(s) - q).max()) for s in found) <= 1e-12


def test_a_loop_invariant_operation_runs_before_its_loop():
    """An operation inside a loop that reads only names bound before it is moved in
    front of the loop (once per outer iteration), the loop's own operations stay."""
    r = _Recorder()
    a, b = _names(r, "a", "b")
    with r.roots("cone", (a, 1.0, 1.0), 1) as (z,):
        outer = a * b
        inner = z * a
        both = outer + inner
    keep = ik.Keep((ik.atom(both),), ())
    r.emit(keep)
    body = ik._hoist(_live(tuple(r.blocks[0])), {"a", "b"})
    assert isinstance(body[0], Let) and body[0].op == "*" and body[0].args == (Name("a"), Name("b"))
    loop = body[1]
    assert isinstance(loop, Roots) and [s.op for s in loop.body if isinstance(s, Let)] == ["*", "+"]


def _loop_invariants(body, bound: set[str]) -> list[str]:
    """The names of pure operations inside loops that read only names bound before them."""
    found: list[str] = []
    bound = set(bound)
    for s in body:
        if isinstance(s, Roots):
            outside = set(bound)
            for t in s.body:
                if (
                    isinstance(t, Let)
                    and t.op in "+-*neg"
                    and all(not isinstance(x, Name) or x.name in outside for x in t.args)
                ):
                    found.append(t.name)
            found += _loop_invariants(s.body, bound | set(s.names))
            bound.update(s.names)
        elif isinstance(s, Let):
            bound.add(s.name)
        elif isinstance(s, ik.Angle):
            bound.update(s.names)
        elif hasattr(s, "body"):
            found += _loop_invariants(s.body, bound)
    return found


@pytest.mark.parametrize("name", ["puma560", "ur5"])
def test_the_printed_programs_compute_nothing_loop_invariant_inside_a_loop(name):
    request = dataclasses.replace(spec_request(name), kinds=closure({"kinematics", "ik"}))
    program = ik.ik_program(derive(request).output("ik"))
    inputs = {n for row in program.rows for n in row} | set(program.hints)
    assert _loop_invariants(program.body, inputs) == []


def test_a_pumas_flipped_wrist_is_kept_with_its_twin_without_a_second_check():
    """The Puma's candidates differ by construction (arc roots, a twin pi apart): the
    printed Python appends them without the duplicate loop, and the twin is kept under
    its candidate's test, not tested again."""
    request = dataclasses.replace(spec_request("puma560"), kinds=closure({"kinematics", "ik"}))
    g = derive(request).output("ik")
    program = ik.ik_program(g)
    keeps: list = []

    def walk(body):
        for s in body:
            if isinstance(s, ik.Keep):
                keeps.append(s)
            walk(getattr(s, "body", ()))

    walk(program.body)
    assert len(keeps) == 1 and keeps[0].twin and keeps[0].distinct
    source = python_solver(program, g)
    assert "for o in found" not in source
    assert source.count("-1e-09 <= ") == 12  # one test of the 12 residuals
    # an angle's cosine and sine: one division for both (the C solver's too)
    assert "n = 1.0 / _sqrt(" in source and "n = 1.0 / sqrt(" in c_solver(program)


def test_a_pumas_elbow_is_solved_once_for_both_shoulders():
    """The Puma's P2 is along axis 1: the elbow's SP3 does not depend on t1, its roots
    are found once (a Store) and looped over inside the shoulder's loop."""
    request = dataclasses.replace(spec_request("puma560"), kinds=closure({"kinematics", "ik"}))
    g = derive(request).output("ik")
    program = ik.ik_program(g)
    stores = [s for s in program.body if isinstance(s, ik.Store)]  # before any loop
    assert len(stores) == 1 and stores[0].helper == "arc"
    loops: list[str] = []

    def walk(body):
        for s in body:
            if isinstance(s, Roots):
                loops.append(s.helper)
            walk(getattr(s, "body", ()))

    walk(program.body)
    assert loops == ["trig", "stored", "halfcone"]


@pytest.mark.parametrize("axis", [(0.0, 0.0, 1.0), (0.0, -1.0, 0.0), (0.6, 0.8, 0.0)])
def test_sp1_of_a_coordinate_axis_reads_the_two_other_components(axis):
    """SP1's x = p . q - (k . p)(k . q): for k = +-e_i, the two products off i and their
    sum (no product added and taken away); any other axis, the general formula. Either
    gives the angle of rot(k, t) p = q."""
    r = _Recorder()
    p = tuple(_names(r, "p0", "p1", "p2"))
    q = tuple(_names(r, "q0", "q1", "q2"))
    ik._sp1(r, axis, p, q, 0.0)
    (angle,) = [s for s in r.blocks[0] if isinstance(s, ik.Angle)]
    need = {a.name for a in (angle.y, angle.x) if isinstance(a, Name)}
    x_ops = []
    for s in reversed([s for s in r.blocks[0] if isinstance(s, Let)]):  # what the angle reads
        if s.name in need:
            x_ops.insert(0, s)
            need.update(a.name for a in s.args if isinstance(a, Name))
    k = np.array(axis)
    rng = np.random.default_rng(1)
    pv = rng.normal(size=3)
    t = 0.7
    K = np.array(((0.0, -k[2], k[1]), (k[2], 0.0, -k[0]), (-k[1], k[0], 0.0)))
    qv = (np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * K @ K) @ pv
    values = {f"p{i}": pv[i] for i in range(3)} | {f"q{i}": qv[i] for i in range(3)}
    for s in x_ops:  # evaluate the recorded operations
        a = [values[v.name] if isinstance(v, Name) else v.value for v in s.args]
        values[s.name] = {"+": a[0] + a[-1], "-": a[0] - a[-1], "*": a[0] * a[-1]}.get(s.op, -a[0])
    get = lambda v: values[v.name] if isinstance(v, Name) else v.value  # noqa: E731
    assert math.isclose(math.atan2(get(angle.y), get(angle.x)), t, abs_tol=1e-12)
    if axis[2] == 1.0:  # e_z: x = p0 q0 + p1 q1, y = p0 q1 - p1 q0
        assert [s.op for s in x_ops].count("*") == 4 and len(x_ops) == 6
