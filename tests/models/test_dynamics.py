"""The dynamics functions of generated modules against Pinocchio, MuJoCo and identities.

Every function (``mass_matrix``, ``coriolis_matrix``, ``bias``, ``inverse_dynamics``,
``forward_dynamics``, ``jacobian_dot``) on random robots (arbitrary axes, prismatic and
mimic joints, branches carried by the chain, bodies past the tip, payloads), MJCF
robots with pivots, references and armature, a DH robot with inertias, and a planar
arm's closed form; plus the identities a rigid-body model obeys: M symmetric positive
definite, ``dM/dt - 2C`` skew (finite differences), forward dynamics inverting
inverse dynamics, the bias at rest being gravity, batches equal to single calls.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import partial

import numpy as np
import pytest

from hatch_kinmodels.describe.mjcf import model_from_mujoco
from hatch_kinmodels.model import Joint, Link, RobotModel
from hatch_kinmodels.model.transforms import as_matrix4, make_transform
from tests.helpers import require
from tests.helpers.dynamics import (
    MujocoDynamics,
    PinocchioDynamics,
    mjcf_with_armature,
    with_payload,
)
from tests.helpers.robots import CORIOLIS, dh_robot, generate_module, random_model

TOL = 1e-9
require("pinocchio")


generate = partial(generate_module, kinds=CORIOLIS)


def rates(mod, seed):
    rng = np.random.default_rng(seed)
    n = mod.NJ
    return (rng.uniform(-1.5, 1.5, (3, n)), rng.uniform(-2, 2, (3, n)), rng.uniform(-2, 2, (3, n)))


def ours(mod, q, qd, qdd, load=0.0, com=(0.0, 0.0, 0.0)):
    return {
        "M": mod.mass_matrix(q, load, com),
        "bias": mod.bias(q, qd, load, com),
        "tau": mod.inverse_dynamics(q, qd, qdd, load, com),
        "C": mod.coriolis_matrix(q, qd, load, com),
        "g": mod.gravity(q, load, com),
        "Jdot": mod.jacobian_dot(q, qd),
    }


def assert_close(got, ref, what, tol=TOL):
    for key in ref.keys() & got.keys():
        np.testing.assert_allclose(got[key], ref[key], rtol=0, atol=tol, err_msg=f"{what}: {key}")


# -- Pinocchio -----------------------------------------------------------------------------

CASES = [  # (seed, joints, payload); the larger ones run under ``seeds``
    (3, 2, 0.7),
    (0, 3, 1.3),
    pytest.param(1, 4, 1.3, marks=pytest.mark.seeds),
    pytest.param(2, 3, 0.0, marks=pytest.mark.seeds),
]


@pytest.mark.parametrize(("seed", "n", "load"), CASES)
def test_random_robots_against_pinocchio(tmp_path, seed, n, load):
    """Random trees: axes in any direction, prismatic and mimic joints, branches off the
    chain, a finger past the tip; with and without a payload."""
    model, base, tip = random_model(seed, n=n)
    mod = generate(tmp_path, model, base, tip, f"r{seed}")
    com = (0.05, -0.02, 0.1)
    ref = PinocchioDynamics(with_payload(model, tip, load, com), base, tip, mod.JOINT_NAMES)
    for q, qd, qdd in zip(*rates(mod, seed), strict=True):
        got = ours(mod, q, qd, qdd, load, com)
        assert_close(got, ref(q, qd, qdd), f"seed {seed}")
        qdd_back = mod.forward_dynamics(q, qd, got["tau"], load, com)
        np.testing.assert_allclose(qdd_back, qdd, rtol=0, atol=1e-8)


@pytest.mark.seeds
@pytest.mark.parametrize("seed", range(10, 22))
def test_more_random_robots_against_pinocchio(tmp_path, seed):
    model, base, tip = random_model(seed, n=3 + seed % 4, branches=2 + seed % 3)
    mod = generate(tmp_path, model, base, tip, f"r{seed}")
    ref = PinocchioDynamics(model, base, tip, mod.JOINT_NAMES)
    for q, qd, qdd in zip(*rates(mod, seed), strict=True):
        assert_close(ours(mod, q, qd, qdd), ref(q, qd, qdd), f"seed {seed}")


def test_dh_robot_with_inertias_against_pinocchio(tmp_path):
    """A DH table with masses, centres of mass and inertias: a full dynamic model."""
    table = {
        "a": [0.0, 0.4318, 0.0203],
        "alpha": [math.pi / 2, 0.0, -math.pi / 2],
        "d": [0.0, 0.0, 0.15005],
        "joints": "RRP",
        "masses": [1.0, 17.4, 4.8],
        "coms": [[0.0, 0.0, 0.1], [-0.3638, 0.006, 0.2275], [-0.0203, -0.0141, 0.07]],
        "inertias": [
            [0.35, 0.35, 0.35, 0.0, 0.0, 0.0],
            [0.13, 0.524, 0.539, 0.01, -0.02, 0.0],
            [0.066, 0.086, 0.0125, 0.0, 0.0, 0.003],
        ],
    }
    model = dh_robot(table, name="dh3")
    assert model.link("link2").inertia[0][1] == 0.01
    mod = generate(tmp_path, model, "base", "tool", "dh3")
    ref = PinocchioDynamics(model, "base", "tool", mod.JOINT_NAMES)
    for q, qd, qdd in zip(*rates(mod, 5), strict=True):
        assert_close(ours(mod, q, qd, qdd), ref(q, qd, qdd), "dh")


def test_spec_armature_adds_to_the_diagonal(tmp_path):
    """``[dynamics] armature`` (URDF, DH): Pinocchio's model.armature does the same."""
    model, base, tip = random_model(4, n=3, mimic=False)
    n = len(model.chain(base, tip).variables)
    armature = tuple(0.1 * (i + 1) for i in range(n))
    mod = generate(tmp_path, model, base, tip, "arm", armature=armature)
    ref = PinocchioDynamics(model, base, tip, mod.JOINT_NAMES)
    ref.m.armature = ref.G @ np.asarray(armature)
    for q, qd, qdd in zip(*rates(mod, 4), strict=True):
        got = ours(mod, q, qd, qdd)
        r = ref(q, qd, qdd)
        np.testing.assert_allclose(got["M"], r["M"], rtol=0, atol=TOL)
        np.testing.assert_allclose(got["tau"], r["tau"], rtol=0, atol=TOL)  # rnea adds it too
        np.testing.assert_allclose(got["tau"], got["M"] @ qdd + got["bias"], rtol=0, atol=TOL)
        aba = ref.forward(q, qd, got["tau"], armature)
        np.testing.assert_allclose(mod.forward_dynamics(q, qd, got["tau"]), aba, atol=1e-8)
        np.testing.assert_allclose(aba, qdd, rtol=0, atol=1e-8)


# -- MuJoCo ---------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, pytest.param(1, marks=pytest.mark.seeds)])
def test_mjcf_pivots_references_and_armature_against_mujoco(tmp_path, seed):
    """MJCF joints with pivots (``pos``), references (``ref``) and ``armature``, read the
    way users' MJCF files are read (MuJoCo compiles them)."""
    mujoco = require("mujoco")
    robot, _base, tip = random_model(seed, n=3, pivots=True, mimic=False)
    joints = tuple(
        replace(j, armature=0.05 * (i % 3)) if j.movable else j for i, j in enumerate(robot.joints)
    )
    robot = replace(robot, joints=joints)
    xml = mjcf_with_armature(robot)
    model = model_from_mujoco(mujoco.MjModel.from_xml_string(xml), name="m", source="m.xml")
    assert any(j.armature for j in model.joints)
    mod = generate(tmp_path, model, "world", tip, f"mj{seed}")
    ref = MujocoDynamics(model, xml, "world", tip, mod.JOINT_NAMES)
    for q, qd, qdd in zip(*rates(mod, seed), strict=True):
        assert_close(ours(mod, q, qd, qdd), ref(q, qd, qdd), f"mjcf {seed}")


# -- closed forms and identities -----------------------------------------------------------

L1, LC1, LC2, M1, M2, I1, I2 = 0.7, 0.3, 0.2, 2.0, 1.5, 0.05, 0.03


def planar_arm() -> RobotModel:
    """Two revolute z joints in the x-y plane; masses on the x axis of each link."""
    links = (
        Link("base"),
        Link("l1", mass=M1, com=(LC1, 0.0, 0.0), inertia=((0.1, 0, 0), (0, 0.1, 0), (0, 0, I1))),
        Link("l2", mass=M2, com=(LC2, 0.0, 0.0), inertia=((0.1, 0, 0), (0, 0.1, 0), (0, 0, I2))),
    )
    joints = (
        Joint("j1", "revolute", "base", "l1", axis=(0.0, 0.0, 1.0)),
        Joint("j2", "revolute", "l1", "l2", origin=as_matrix4(make_transform(None, (L1, 0, 0))),
              axis=(0.0, 0.0, 1.0)),
    )  # fmt: skip
    return RobotModel(name="planar", source="planar", links=links, joints=joints)


def test_planar_arm_closed_form(tmp_path):
    """The textbook two-link arm: M, C (Christoffel) and gravity in closed form."""
    mod = generate(tmp_path, planar_arm(), "base", "l2", "planar", gravity_vector=(0, -9.81, 0))
    for q1, q2, d1, d2 in ((0.3, -1.1, 0.5, 2.0), (2.0, 0.5, -1.0, 0.3)):
        c2, s2 = math.cos(q2), math.sin(q2)
        a = M1 * LC1**2 + I1 + M2 * (L1**2 + LC2**2 + 2 * L1 * LC2 * c2) + I2
        b = M2 * (LC2**2 + L1 * LC2 * c2) + I2
        M = np.array([[a, b], [b, M2 * LC2**2 + I2]])
        h = -M2 * L1 * LC2 * s2
        C = np.array([[h * d2, h * (d1 + d2)], [-h * d1, 0.0]])
        g = 9.81 * np.array(
            [
                M1 * LC1 * math.cos(q1) + M2 * (L1 * math.cos(q1) + LC2 * math.cos(q1 + q2)),
                M2 * LC2 * math.cos(q1 + q2),
            ]
        )
        q, qd = np.array([q1, q2]), np.array([d1, d2])
        np.testing.assert_allclose(mod.mass_matrix(q), M, rtol=0, atol=1e-13)
        np.testing.assert_allclose(mod.coriolis_matrix(q, qd), C, rtol=0, atol=1e-13)
        np.testing.assert_allclose(mod.bias(q, qd), C @ qd + g, rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def tree_module(tmp_path_factory):
    model, base, tip = random_model(7, n=3, branches=3)
    return generate(tmp_path_factory.mktemp("tree"), model, base, tip, "tree")


def test_identities(tree_module):
    mod = tree_module
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(4):
        q, qd, qdd = (rng.uniform(-1.5, 1.5, mod.NJ) for _ in range(3))
        M = mod.mass_matrix(q)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0
        Mdot = (mod.mass_matrix(q + h * qd) - mod.mass_matrix(q - h * qd)) / (2 * h)
        skew = Mdot - 2 * mod.coriolis_matrix(q, qd)
        np.testing.assert_allclose(skew, -skew.T, rtol=0, atol=1e-7)
        tau = mod.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(tau, M @ qdd + mod.bias(q, qd), rtol=0, atol=1e-11)
        np.testing.assert_allclose(mod.forward_dynamics(q, qd, tau), qdd, rtol=0, atol=1e-9)
        np.testing.assert_allclose(mod.bias(q, 0 * qd), mod.gravity(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(mod.inverse_dynamics(q, qd, 0 * qd), mod.bias(q, qd), atol=1e-12)
        Jdot = (mod.jacobian(q + h * qd) - mod.jacobian(q - h * qd)) / (2 * h)
        np.testing.assert_allclose(mod.jacobian_dot(q, qd), Jdot, rtol=0, atol=1e-7)


def test_batches_equal_single_calls(tree_module):
    mod = tree_module
    rng = np.random.default_rng(4)
    N = 5000  # more than one chunk of 4096
    Q, QD, X = (rng.uniform(-1.5, 1.5, (N, mod.NJ)) for _ in range(3))
    payload = (0.8, (0.1, 0.0, -0.05))
    batches = {
        "mass_matrix": (mod.mass_matrix(Q, *payload), lambda k: mod.mass_matrix(Q[k], *payload)),
        "coriolis_matrix": (mod.coriolis_matrix(Q, QD), lambda k: mod.coriolis_matrix(Q[k], QD[k])),
        "bias": (mod.bias(Q, QD, *payload), lambda k: mod.bias(Q[k], QD[k], *payload)),
        "inverse_dynamics": (
            mod.inverse_dynamics(Q, QD, X),
            lambda k: mod.inverse_dynamics(Q[k], QD[k], X[k]),
        ),
        "forward_dynamics": (
            mod.forward_dynamics(Q, QD, X),
            lambda k: mod.forward_dynamics(Q[k], QD[k], X[k]),
        ),
        "jacobian_dot": (mod.jacobian_dot(Q, QD), lambda k: mod.jacobian_dot(Q[k], QD[k])),
    }
    for name, (batch, single) in batches.items():
        assert batch.shape == (N, *single(0).shape), name
        for k in (0, 4095, 4096, N - 1):
            np.testing.assert_allclose(batch[k], single(k), rtol=0, atol=1e-12, err_msg=name)


def test_argument_errors_name_the_argument(tree_module):
    mod = tree_module
    n = mod.NJ
    q = np.zeros(n)
    with pytest.raises(ValueError, match=rf"qd must have shape \({n},\) or \(N, {n}\)"):
        mod.bias(q, np.zeros(n + 1))
    with pytest.raises(ValueError, match=r"q and qdd must have the same shape"):
        mod.inverse_dynamics(np.zeros((3, n)), np.zeros((3, n)), np.zeros((2, n)))
    with pytest.raises(ValueError, match=rf"tau must have shape \({n},\)"):
        mod.forward_dynamics(q, q, [1.0])
    assert mod.bias([0.0] * n, (0,) * n).shape == (n,)  # lists and integers are accepted
    assert np.isnan(mod.mass_matrix(np.full(n, np.nan))).any()  # NaN propagates
