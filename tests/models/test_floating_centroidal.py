"""The ``centroidal`` kind on floating bases and ball joints.

``TOTAL_MASS``, ``com`` (world), ``com_jacobian`` (3 x NV), ``centroidal_momentum_matrix``
(6 x NV, world axes, about the centre of mass) and ``centroidal_bias`` against
Pinocchio's free-flyer model (``computeTotalMass``, ``centerOfMass``,
``jacobianCenterOfMass``, ``ccrba``, ``computeCentroidalMomentumTimeVariation`` with
a = 0) on random floating trees (prismatic and mimic joints, a payload); against MuJoCo's
subtree centre of mass and momentum on the example project's quadruped and an arm with
ball joints (fixed and floating); against the module's own functions along
``integrate`` (d com = ``com_jacobian`` v, d/dt (A v) at constant v = ``centroidal_bias``);
batches equal single calls; the C backend equals the Python one.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from tests.helpers import require
from tests.helpers.ball_joints import ball_arm as build_ball_arm
from tests.helpers.dynamics import with_payload
from tests.helpers.floating import (
    PinocchioFloating,
    pinocchio_centroidal,
    random_floating_request,
    random_state,
)
from tests.helpers.robots import (
    assert_batch_is_its_rows,
    python_module,
    random_model,
)

TOL = 1e-9
REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "example_project"
KINDS = frozenset({"kinematics", "centroidal"})
FUNCTIONS = ("com", "com_jacobian", "centroidal_momentum_matrix")


def floating_request(seed: int, n: int, branches: int, **kw) -> ModelRequest:
    return random_floating_request(seed, n, branches, f"fc{seed}", KINDS, **kw)


REQUESTS = {
    "mimic": lambda: floating_request(3, 4, 2),
    "plain": lambda: floating_request(11, 3, 2, mimic=False),
}


@pytest.fixture(scope="module", params=["mimic", pytest.param("plain", marks=pytest.mark.seeds)])
def floating(request, tmp_path_factory):
    """(request, module) of a random floating tree with the centroidal kind (the inner
    loop's the first)."""
    req = REQUESTS[request.param]()
    return req, python_module(req, tmp_path_factory.mktemp(req.name))


def assert_close(got, want, what, tol=TOL):
    scale = max(1.0, float(np.abs(want).max()))
    np.testing.assert_allclose(got, want, rtol=0, atol=tol * scale, err_msg=what)


def check_pinocchio(mod, ref, q, v, load=0.0, com=(0.0, 0.0, 0.0)):
    r = pinocchio_centroidal(ref, q, v)
    assert abs(mod.TOTAL_MASS + load - r["total_mass"]) < 1e-12
    assert_close(mod.com(q, load, com), r["com"], "com")
    assert_close(mod.com_jacobian(q, load, com), r["com_jacobian"], "com_jacobian")
    A = mod.centroidal_momentum_matrix(q, load, com)
    assert_close(A, r["A"], "centroidal_momentum_matrix")
    assert_close(A @ v, r["h"], "A v = hg")
    assert_close(mod.centroidal_bias(q, v, load, com), r["dh"], "centroidal_bias")


def check_along_integrate(mod, q, v, h=1e-3):
    """d com/dt = com_jacobian v and d/dt (A v) = centroidal_bias along q(t) =
    integrate(q, v, t) (v constant: zero acceleration), fourth-order differences."""

    def rate(f):
        at = [f(mod.integrate(q, v, k * h)) for k in (-2, -1, 1, 2)]
        return (8 * (at[2] - at[1]) - (at[3] - at[0])) / (12 * h)

    assert_close(mod.com_jacobian(q) @ v, rate(mod.com), "d com/dt", 1e-8)
    want = rate(lambda x: mod.centroidal_momentum_matrix(x) @ v)
    assert_close(mod.centroidal_bias(q, v), want, "d/dt (A v)", 1e-8)


def test_random_floating_trees_like_pinocchio(floating):
    require("pinocchio")
    req, mod = floating
    assert mod.FLOATING and mod.com_jacobian(mod.neutral()).shape == (3, mod.NV)
    assert "World axes" in mod.centroidal_momentum_matrix.__doc__
    ref = PinocchioFloating(req.model, mod.JOINT_NAMES)
    rng = np.random.default_rng(7)
    for _ in range(3):
        q, v, _ = random_state(rng, mod.NJ, mod.NV)
        check_pinocchio(mod, ref, q, v)
        check_along_integrate(mod, q, v)


def test_a_payload_like_pinocchio(tmp_path):
    require("pinocchio")
    model, base, tip = random_model(5, 4, 2, mimic=False)
    req = ModelRequest(name="fcp", model=model, base=base, tip=tip, kinds=KINDS, floating=True)
    mod = python_module(req, tmp_path, "fcp")
    load, com = 0.9, (0.05, -0.02, 0.1)
    ref = PinocchioFloating(with_payload(model, tip, load, com), mod.JOINT_NAMES)
    q, v, _ = random_state(np.random.default_rng(2), mod.NJ, mod.NV)
    check_pinocchio(mod, ref, q, v, load, com)


def test_a_batch_equals_its_rows(floating):
    _, mod = floating
    rng = np.random.default_rng(5)
    rows = [random_state(rng, mod.NJ, mod.NV) for _ in range(3)]
    Q, V = np.array([r[0] for r in rows]), np.array([r[1] for r in rows])
    assert_batch_is_its_rows(mod, [*((f, (Q,)) for f in FUNCTIONS), ("centroidal_bias", (Q, V))])


@pytest.fixture(scope="module")
def quadruped(tmp_path_factory):
    """The example project's quadruped (MJCF, floating), with the centroidal kind."""
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    spec = load_spec_file(EXAMPLE / "robot_specs" / "quadruped.toml", root=EXAMPLE)
    req = build_request(spec)
    assert "centroidal" in req.kinds, "the example's quadruped asks for the centroidal kind"
    req = dataclasses.replace(req, kinds=KINDS)
    folder = tmp_path_factory.mktemp("quadruped")
    return req, python_module(req, folder, "quadruped")


def test_the_quadruped_like_mujoco_subtrees(quadruped):
    mujoco = require("mujoco")
    _, mod = quadruped
    m = mujoco.MjModel.from_xml_path(str(EXAMPLE / "descriptions" / "quadruped.xml"))
    check_mujoco_subtree(mujoco, m, mod, np.random.default_rng(3))


@pytest.fixture(scope="module", params=[False, True], ids=["fixed", "floating"])
def ball_arm(request, tmp_path_factory):
    """(MuJoCo model, module) of the arm with two ball joints, a hinge and a slide."""
    name = "ballcf" if request.param else "ballc"
    return build_ball_arm(tmp_path_factory.mktemp(name), request.param, name, KINDS)


def check_mujoco_subtree(mujoco, m, mod, rng):
    """MuJoCo's subtree of the first body (every moving body): its mass, centre of mass
    and momentum (``mj_subtreeVel``: linear velocity, angular momentum about the centre
    of mass, world axes); qvel from ``to_mujoco`` (a free joint's linear velocity is the
    world's)."""
    d = mujoco.MjData(m)
    assert abs(mod.TOTAL_MASS - m.body_subtreemass[1]) < 1e-12
    for _ in range(3):
        q = rng.uniform(-1.0, 1.0, mod.NQ)
        v = rng.normal(size=mod.NV)
        qpos, qvel = mod.to_mujoco(q, v)
        for at in [3] * mod.FLOATING + [b[0] for b in getattr(mod, "_BALLS", ())]:
            qpos[at : at + 4] /= np.linalg.norm(qpos[at : at + 4])
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(m, d)
        mujoco.mj_subtreeVel(m, d)
        h = np.concatenate([mod.TOTAL_MASS * d.subtree_linvel[1], d.subtree_angmom[1]])
        assert_close(mod.com(q), d.subtree_com[1], "com")
        assert_close(mod.centroidal_momentum_matrix(q) @ v, h, "A v")
        assert_close(mod.com_jacobian(q) @ v, d.subtree_linvel[1], "com_jacobian v")
        check_along_integrate(mod, q, v)


def test_ball_joints_like_mujoco_subtrees(ball_arm):
    mujoco = require("mujoco")
    m, mod = ball_arm
    check_mujoco_subtree(mujoco, m, mod, np.random.default_rng(4))


@pytest.mark.compiler
def test_c_backend_equals_python(tmp_path):
    from tests.helpers.compiled import both

    req = dataclasses.replace(REQUESTS["mimic"](), name="fcc")
    py, c = both(req, tmp_path)
    rng = np.random.default_rng(9)
    rows = [random_state(rng, py.NJ, py.NV) for _ in range(3)]
    Q, V = np.array([r[0] for r in rows]), np.array([r[1] for r in rows])
    assert c.TOTAL_MASS == py.TOTAL_MASS
    for name, args in [*((f, (Q,)) for f in FUNCTIONS), ("centroidal_bias", (Q, V))]:
        np.testing.assert_allclose(
            getattr(c, name)(*args), getattr(py, name)(*args), rtol=0, atol=1e-12, err_msg=name
        )
