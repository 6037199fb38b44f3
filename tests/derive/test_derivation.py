"""Symbolic derivation: closed forms, exact constants, compact growth."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from hatch_kinmodels.derive import ModelRequest, derive
from hatch_kinmodels.derive.passes import count_ops, full_expressions, prune
from hatch_kinmodels.errors import DescriptionError
from hatch_kinmodels.model import Joint, Link, Mimic, RobotModel
from hatch_kinmodels.model.transforms import as_matrix4, make_transform
from hatch_kinmodels.routines.passes import specialize
from hatch_kinmodels.seed.dh_runtime import derive_dh_runtime
from tests.helpers.robots import panda_model, random_model

L1, L2, LC1, LC2, M1, M2 = 0.7, 0.45, 0.3, 0.2, 2.0, 1.5


def planar_arm(mimic: bool = False) -> RobotModel:
    """Two revolute z joints in the x-y plane; masses on the x axis of each link."""
    links = (
        Link("base"),
        Link("l1", M1, (LC1, 0.0, 0.0)),
        Link("l2", M2, (LC2, 0.0, 0.0)),
        Link("tip"),
    )
    joints = (
        Joint("j1", "revolute", "base", "l1", axis=(0.0, 0.0, 1.0)),
        Joint(
            "j2",
            "revolute",
            "l1",
            "l2",
            origin=as_matrix4(make_transform(None, (L1, 0.0, 0.0))),
            axis=(0.0, 0.0, 1.0),
            mimic=Mimic("j1", 2.0, 0.25) if mimic else None,
        ),
        Joint("f", "fixed", "l2", "tip", origin=as_matrix4(make_transform(None, (L2, 0.0, 0.0)))),
    )
    return RobotModel("planar", "planar.urdf", links, joints)


def _numeric(matrix, symbols, values):
    subs = dict(zip(symbols, values, strict=True))
    subs.update({sp.Symbol(n): 0 for n in ("load", "com0", "com1", "com2")})
    return np.array(matrix.subs(subs).evalf(), dtype=float)


def test_planar_arm_closed_form():
    request = ModelRequest("planar", planar_arm(), "base", "tip", gravity_vector=(0.0, -9.81, 0.0))
    d = derive(request)
    T, J, G = full_expressions(d)
    q1, q2 = d.q
    expected_p = sp.Matrix(
        [L1 * sp.cos(q1) + L2 * sp.cos(q1 + q2), L1 * sp.sin(q1) + L2 * sp.sin(q1 + q2)]
    )
    g = 9.81
    expected_g = sp.Matrix(
        [
            M1 * g * LC1 * sp.cos(q1) + M2 * g * (L1 * sp.cos(q1) + LC2 * sp.cos(q1 + q2)),
            M2 * g * LC2 * sp.cos(q1 + q2),
        ]
    )
    for values in ((0.3, -1.1), (2.0, 0.5), (-2.5, 3.0)):
        np.testing.assert_allclose(
            _numeric(T[:2, 3], d.q, values), _numeric(expected_p, d.q, values), atol=1e-14
        )
        np.testing.assert_allclose(
            _numeric(G, d.q, values), _numeric(expected_g, d.q, values), atol=1e-13
        )
        Jv = _numeric(expected_p.jacobian(sp.Matrix(d.q)), d.q, values)
        np.testing.assert_allclose(_numeric(J[:2, :], d.q, values), Jv, atol=1e-14)
        np.testing.assert_allclose(_numeric(J[5, :], d.q, values), [[1.0, 1.0]], atol=0)


def test_mimic_chain_rule():
    request = ModelRequest("planar", planar_arm(mimic=True), "base", "tip")
    d = derive(request)
    assert d.variables == ("j1",)
    _, J, _ = full_expressions(d)
    (q,) = d.q
    # the follower turns by 2 q + 0.25, so the tip moves with d/dq of its position
    expected = sp.Matrix(
        [L1 * sp.cos(q) + L2 * sp.cos(3 * q + 0.25), L1 * sp.sin(q) + L2 * sp.sin(3 * q + 0.25)]
    )
    for value in (0.4, -1.3):
        np.testing.assert_allclose(
            _numeric(J[:2, :], d.q, [value]), _numeric(expected.diff(q), d.q, [value]), atol=1e-14
        )
        np.testing.assert_allclose(_numeric(J[5, :], d.q, [value]), [[3.0]], atol=0)


def test_constants_are_exact_and_snapped_only_when_exactly_given():
    x = 0.1234567890123456
    near = 1e-13  # not within "exactly 0": stays a float
    joints = (
        Joint(
            "j",
            "revolute",
            "a",
            "b",
            origin=as_matrix4(make_transform(None, (x, near, 0.0))),
            axis=(0.0, 1.0, 0.0),
        ),
    )
    model = RobotModel("m", "m.urdf", (Link("a"), Link("b", 1.0, (0.0, 0.0, 0.5))), joints)
    d = derive(ModelRequest("m", model, "a", "b"))
    floats = {float(f) for expr in d.pose for f in expr.atoms(sp.Float)}
    assert x in floats and near in floats
    integers = {int(i) for _, e in d.assignments for i in e.atoms(sp.Integer)}
    assert integers <= {0, 1, -1, 2}
    assert d.pose[3, :] == sp.Matrix([[0, 0, 0, 1]])


def test_every_joint_cos_and_sin_computed_once():
    model, base, tip = panda_model()
    d = derive(ModelRequest("p", model, base, tip))
    names = [str(s) for s, _ in d.assignments]
    assert len(names) == len(set(names))
    trig = [e for _, e in d.assignments if isinstance(e, (sp.cos, sp.sin))]
    assert len(trig) == 14 and len(set(trig)) == 14


@pytest.mark.seeds  # derives chains up to many joints
def test_growth_is_linear_in_the_number_of_joints():
    counts = {}
    for n in (5, 10, 20):
        model, base, tip = random_model(3, n=n, branches=2, mimic=False)
        d = derive(ModelRequest("r", model, base, tip))
        outputs = [*d.pose[:3, :], *d.jacobian, *d.gravity]
        counts[n] = count_ops(prune(d.assignments, outputs), outputs)
    # per joint the cost stays bounded (a Jacobian column and a recursion step each)
    assert counts[20] / 20 < 1.6 * counts[5] / 5
    assert counts[20] < 2.6 * counts[10]


def test_prune_and_specialize():
    x0, x1, x2, load = sp.symbols("x0 x1 x2 load")
    assignments = ((x0, load * 2 + 1), (x1, x0 * 3), (x2, load + sp.Symbol("q")))
    assert prune(assignments, [x1]) == assignments[:2]
    kept, outs = specialize(assignments, [x1 + x2], {load: 0})
    assert kept == () and outs == [3 + sp.Symbol("q")]


def test_derivation_errors_name_the_problem():
    with pytest.raises(DescriptionError, match="not below link"):
        derive(ModelRequest("planar", planar_arm(), "tip", "base"))


def test_dh_runtime_matches_numeric_table():
    d = derive_dh_runtime(3)
    T, _, _ = full_expressions(d)
    a, alpha, dd, theta = (0.1, 0.2, 0.3), (0.5, -1.0, 0.0), (0.3, 0.0, 0.1), (0.0, 0.2, 0.0)
    q = (0.7, -0.4, 1.2)
    subs = dict(zip(d.q, q, strict=True))
    for i in range(3):
        subs.update(
            {
                sp.Symbol(f"{k}{i}"): v[i]
                for k, v in zip(("a", "al", "d", "th"), (a, alpha, dd, theta), strict=True)
            }
        )
    expected = np.eye(4)
    for i in range(3):
        ct, st = math.cos(q[i] + theta[i]), math.sin(q[i] + theta[i])
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        expected = expected @ np.array(
            [
                [ct, -st * ca, st * sa, a[i] * ct],
                [st, ct * ca, -ct * sa, a[i] * st],
                [0, sa, ca, dd[i]],
                [0, 0, 0, 1],
            ]
        )
    np.testing.assert_allclose(np.array(T.subs(subs).evalf(), dtype=float), expected, atol=1e-14)
