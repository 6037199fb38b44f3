"""The ``derivatives`` kind on floating bases and ball joints: derivatives by q in the
tangent space (NV columns, along ``integrate(q, e_k t)``), as Pinocchio's.

Against Pinocchio: ``computeRNEADerivatives``, ``computeGeneralizedGravityDerivatives``,
``computeABADerivatives`` (models without mimic joints; with them, ``-M^-1 dtau`` from
Pinocchio's own RNEA derivatives) and ``getFrameKinematicHessian`` (LOCAL_WORLD_ALIGNED)
on random floating trees (free-flyer: prismatic and mimic joints, a payload, armature)
and on an arm with two ball joints read by Pinocchio from its MJCF (spherical joints,
armature; on the world and on a free-flyer trunk); every function against central
differences of the module's own functions along ``integrate``; batches equal single
calls; the C backend equals the Python one and its wide batches its single calls.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.helpers import REPO, require
from tests.helpers.ball_joints import (
    ball_arm_request,
    pinocchio_ball_arm,
    unit_quaternions,
)
from tests.helpers.dynamics import kinematic_hessian, with_payload
from tests.helpers.floating import (
    PinocchioFloating,
    random_floating_request,
    random_state,
    tangent_central,
)
from tests.helpers.robots import python_module

TOL = 1e-9
KINDS = frozenset({"kinematics", "dynamics", "derivatives"})
LOAD, COM = 0.7, (0.05, -0.02, 0.1)
require("pinocchio")

TREES = {  # prismatic and mimic joints; no mimic joints and armature (for aba's derivatives)
    "mimic": lambda: random_floating_request(
        3, 3, 2, "fdm3", KINDS, gravity_vector=(0.3, -0.2, -9.81)
    ),
    "armature": lambda: random_floating_request(
        11, 3, 2, "fda11", KINDS, mimic=False, armature=(0.1, 0.2, 0.3)
    ),
}


@pytest.fixture(scope="module", params=["mimic", pytest.param("armature", marks=pytest.mark.seeds)])
def tree(request, tmp_path_factory):
    """(request, module) of a random floating tree with derivatives."""
    req = TREES[request.param]()
    return req, python_module(req, tmp_path_factory.mktemp(req.name))


@pytest.fixture(
    scope="module",
    params=[
        pytest.param(False, id="fixed"),
        pytest.param(True, id="floating", marks=pytest.mark.seeds),
    ],
)
def balls(request, tmp_path_factory):
    """(module, Pinocchio model, (request, derivation)) of the arm with two ball joints, a
    hinge and a slide."""
    from hatch_kinmodels.derive import derive

    folder = tmp_path_factory.mktemp("dball")
    name = f"dball{int(request.param)}"
    req = ball_arm_request(request.param, name, KINDS)
    d = derive(req)
    mod = python_module(req, folder, name, d)
    return mod, pinocchio_ball_arm(folder, request.param), (req, d)


def parts(result) -> tuple:
    return result if isinstance(result, tuple) else (result,)


def assert_close(got, want, what, tol=TOL):
    """Entries within ``tol`` of ``max(1, |want|)``."""
    scale = max(1.0, float(np.abs(want).max()))
    np.testing.assert_allclose(got, want, rtol=0, atol=tol * scale, err_msg=what)


def assert_like(mod, q, v, a, ref: dict, payload=(), tip_hessian=True) -> None:
    """Every derivative of ``mod`` at (q, v, a) against the reference's ``ref``."""
    dq, dv = mod.inverse_dynamics_derivatives(q, v, a, *payload)
    assert dq.shape == dv.shape == (mod.NV, mod.NV)
    assert_close(dq, ref["dtau_dq"], "dtau/dq")
    assert_close(dv, ref["dtau_dqd"], "dtau/dv")
    assert_close(mod.gravity_derivative(q, *payload), ref["dg_dq"], "dg/dq")
    tau = mod.inverse_dynamics(q, v, a, *payload)
    got = mod.forward_dynamics_derivatives(q, v, tau, *payload)
    for key, value in zip(("dqdd_dq", "dqdd_dqd", "minv"), got, strict=True):
        assert_close(value, ref[key], key)
    if tip_hessian:
        H = mod.kinematic_hessian(q)
        assert H.shape == (6, mod.NV, mod.NV)
        assert_close(H, ref["H"], "kinematic Hessian")


def assert_like_differences(mod, q, v, a, payload=()) -> None:
    """Every derivative against central differences of the module's own functions, by q
    along ``integrate`` (truncation ~h^4, rounding ~1e-16/h: 1e-8 of the scale)."""

    def by_q(f):
        return tangent_central(f, mod.integrate, q, mod.NV)

    def by_x(f, x):
        return np.stack(list(_central(f, x)), axis=-1)

    dq, dv = mod.inverse_dynamics_derivatives(q, v, a, *payload)
    assert_close(dq, by_q(lambda x: mod.inverse_dynamics(x, v, a, *payload)), "dtau/dq", 1e-8)
    assert_close(dv, by_x(lambda x: mod.inverse_dynamics(q, x, a, *payload), v), "dtau/dv", 1e-8)
    g = mod.gravity_derivative(q, *payload)
    assert_close(g, by_q(lambda x: mod.gravity(x, *payload)), "dg/dq", 1e-8)
    tau = mod.inverse_dynamics(q, v, a, *payload)
    fq, fv, minv = mod.forward_dynamics_derivatives(q, v, tau, *payload)
    fd = mod.forward_dynamics
    assert_close(fq, by_q(lambda x: fd(x, v, tau, *payload)), "dqdd/dq", 1e-8)
    assert_close(fv, by_x(lambda x: fd(q, x, tau, *payload), v), "dqdd/dv", 1e-8)
    assert_close(minv, by_x(lambda x: fd(q, v, x, *payload), tau), "dqdd/dtau", 1e-8)
    assert_close(minv @ mod.mass_matrix(q, *payload), np.eye(mod.NV), "minv M")
    H = mod.kinematic_hessian(q)
    assert_close(H, by_q(mod.jacobian), "dJ/dq", 1e-8)
    assert_close(H @ v, mod.jacobian_dot(q, v), "H v = J-dot")


def _central(f, x, h=1e-3):
    """Columns of ``d f / d x`` (plain coordinates) by fourth-order central differences."""
    for e in np.eye(len(x)) * h:
        yield (8 * (f(x + e) - f(x - e)) - (f(x + 2 * e) - f(x - 2 * e))) / (12 * h)


def test_random_floating_trees_like_pinocchio(tree):
    req, mod = tree
    ref = PinocchioFloating(
        with_payload(req.model, req.tip, LOAD, COM), mod.JOINT_NAMES, req.gravity_vector
    )
    if req.armature:
        ref.m.armature = ref.G @ np.concatenate([np.zeros(6), req.armature])
    mimic = any(j.mimic for j in req.model.joints)
    rng = np.random.default_rng(5)
    for _ in range(2):
        q, v, a = random_state(rng, mod.NJ, mod.NV)
        r = ref.derivatives(q, v, a, mod.TIP)
        assert_like(mod, q, v, a, r, (LOAD, COM))
        if not mimic:  # and computeABADerivatives itself
            tau = mod.inverse_dynamics(q, v, a, LOAD, COM)
            aba = ref.aba_derivatives(q, v, tau)
            got = mod.forward_dynamics_derivatives(q, v, tau, LOAD, COM)
            for key, value in zip(("dqdd_dq", "dqdd_dqd", "minv"), got, strict=True):
                assert_close(value, aba[key], f"aba: {key}")
        assert_like_differences(mod, q, v, a, (LOAD, COM))


def pinocchio_derivatives(pin, m, q, v, a, tau, tip: str) -> dict[str, np.ndarray]:
    """Pinocchio's derivatives on a model whose q and v are the module's (unit
    quaternions in ``q``)."""
    d = m.createData()
    dq, dv, _ = (np.array(x, copy=True) for x in pin.computeRNEADerivatives(m, d, q, v, a))
    out = {"dtau_dq": dq, "dtau_dqd": dv}
    out["dg_dq"] = np.array(pin.computeGeneralizedGravityDerivatives(m, d, q), copy=True)
    pin.computeABADerivatives(m, d, q, v, tau)
    out["dqdd_dq"], out["dqdd_dqd"] = np.array(d.ddq_dq), np.array(d.ddq_dv)
    out["minv"] = np.triu(d.Minv) + np.triu(d.Minv, 1).T
    out["H"] = kinematic_hessian(pin, m, d, q, m.getFrameId(tip), np.eye(m.nv))
    return out


def test_ball_joints_like_pinocchios_spherical_joints(balls):
    """The arm's MJCF read by Pinocchio (spherical joints, armature, a free-flyer): the
    module's world (fixed) or world frame (floating) is Pinocchio's."""
    pin = require("pinocchio")
    mod, m, _ = balls
    assert (m.nq, m.nv) == (mod.NQ, mod.NV)
    m.gravity.linear = np.asarray(mod.GRAVITY, dtype=float)
    rng = np.random.default_rng(6)
    for _ in range(2):
        q = rng.uniform(-1.0, 1.0, mod.NQ)  # unnormalised quaternions: normalised here
        v, a = rng.normal(size=mod.NV), rng.normal(size=mod.NV)
        tau = mod.inverse_dynamics(q, v, a)
        r = pinocchio_derivatives(pin, m, unit_quaternions(mod, q), v, a, tau, mod.TIP)
        assert_like(mod, q, v, a, r)
        assert_like_differences(mod, q, v, a)


@pytest.mark.seeds
def test_the_quadruped_like_pinocchio(tmp_path):
    """The example project's quadruped (MJCF, a free joint on the trunk) with derivatives,
    against Pinocchio's model of the same MJCF."""
    import dataclasses

    pin = require("pinocchio")
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    example = REPO / "example_project"
    req = build_request(load_spec_file(example / "robot_specs" / "quadruped.toml", root=example))
    req = dataclasses.replace(req, kinds=frozenset(req.kinds | {"derivatives"}))
    mod = python_module(req, tmp_path, "quadd")
    m = pin.buildModelFromMJCF(str(example / "descriptions" / "quadruped.xml"))
    assert (m.nq, m.nv) == (mod.NQ, mod.NV)
    m.gravity.linear = np.asarray(mod.GRAVITY, dtype=float)
    rng = np.random.default_rng(8)
    for _ in range(2):
        q, v, a = random_state(rng, mod.NJ, mod.NV)
        tau = mod.inverse_dynamics(q, v, a)
        r = pinocchio_derivatives(pin, m, unit_quaternions(mod, q), v, a, tau, mod.TIP)
        assert_like(mod, q, v, a, r)
        assert_like_differences(mod, q, v, a)


def test_batches_equal_single_calls_and_say_the_tangent_space(balls):
    mod, _, _ = balls
    rng = np.random.default_rng(7)
    Q = rng.uniform(-1.0, 1.0, (3, mod.NQ))
    V, A = rng.normal(size=(3, mod.NV)), rng.normal(size=(3, mod.NV))
    for f, args in (
        (mod.inverse_dynamics_derivatives, (Q, V, A, 0.4, (0.0, 0.1, 0.0))),
        (mod.forward_dynamics_derivatives, (Q, V, A)),
        (mod.gravity_derivative, (Q,)),
        (mod.kinematic_hessian, (Q,)),
    ):
        batch = parts(f(*args))
        for i in range(3):
            single = parts(f(*(x[i] if isinstance(x, np.ndarray) else x for x in args)))
            for b, s in zip(batch, single, strict=True):
                assert b.shape[1:] == s.shape
                np.testing.assert_array_equal(b[i], s, err_msg=f.__name__)
        assert "integrate(q, e_k t)" in f.__doc__ and "quaternion" in f.__doc__


def test_c_batches_run_wide_kernels(balls):
    """A module with ball joints asks the C backend for the derivatives' wide kernels, as a
    fixed base's does (the floating docstrings keep ``wide``)."""
    from hatch_kinmodels.routines.model import ModelFunction, model_module

    module = model_module(*balls[2])
    wide = {f.single.name for f in module.functions if isinstance(f, ModelFunction) and f.wide}
    assert wide == {
        "inverse_dynamics_derivatives",
        "forward_dynamics_derivatives",
        "gravity_derivative",
        "kinematic_hessian",
        *("gravity", "mass_matrix", "bias", "inverse_dynamics", "forward_dynamics"),
    }
    assert "quaternion" in module.functions[0].single.doc.parameters[0].text[0]


@pytest.mark.compiler
def test_c_backend_equals_python_and_its_batches_its_single_calls(tmp_path):
    """The floating arm with ball joints: C against Python to 1e-12, and every row of a C
    batch (wide kernels over KM_LANES rows, the kernel for the rest) the C single call bit
    for bit, for batch lengths 1 to 6."""
    from tests.helpers.compiled import both

    py, c = both(ball_arm_request(True, "dballc", KINDS), tmp_path)
    rng = np.random.default_rng(9)
    for count in range(1, 7):
        Q = rng.uniform(-1.0, 1.0, (count, py.NQ))
        V, A = rng.normal(size=(count, py.NV)), rng.normal(size=(count, py.NV))
        for name, args in (
            ("inverse_dynamics_derivatives", (Q, V, A, 0.4, (0.02, -0.01, 0.03))),
            ("forward_dynamics_derivatives", (Q, V, A)),
            ("gravity_derivative", (Q,)),
            ("kinematic_hessian", (Q,)),
        ):
            batch = parts(getattr(c, name)(*args))
            for want, got in zip(parts(getattr(py, name)(*args)), batch, strict=True):
                scale = max(1.0, float(np.abs(want).max()))
                np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale, err_msg=name)
            for i in range(count):
                row = (x[i] if isinstance(x, np.ndarray) else x for x in args)
                one = parts(getattr(c, name)(*row))
                for b, s in zip(batch, one, strict=True):
                    np.testing.assert_array_equal(b[i], s, err_msg=f"{name} {count} {i}")
