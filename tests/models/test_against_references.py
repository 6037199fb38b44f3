"""Generated model modules against MuJoCo, Pinocchio and finite differences.

Robots: a Panda-like arm, random trees built as RobotModels (arbitrary axes,
prismatic, mimic, pivots and references, branches carried by chain joints, links
past the tip), random URDF and MJCF files read by the loaders, and DH tables.

Every reference check also compares the Jacobian with finite differences and the
batch functions with single calls. The random robots of a parametrised test run in
the inner loop for their first two seeds and all of them (``seeds``) in the full
suite; modules that several tests read (the Panda, one random arm with and without a
tool) are generated once per module.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.describe.mjcf import load_mjcf
from hatch_kinmodels.describe.urdf import load_urdf
from hatch_kinmodels.emit import emit_module
from hatch_kinmodels.model.transforms import as_matrix4, make_transform, rpy_to_matrix
from tests.helpers.random_files import random_mjcf, random_urdf, write_files
from tests.helpers.robots import (
    KINEMATICS,
    MujocoRef,
    PinocchioRef,
    dh_robot,
    dh_standard_product,
    fd_jacobian,
    import_source,
    panda_model,
    random_model,
    seeds,
)

TOL = 1e-12
BATCH_TOL = 1e-14


def generate(tmp_path, model, base, tip, name="robot", **kwargs):
    request = ModelRequest(name=name, model=model, base=base, tip=tip, **kwargs)
    source = emit_module(request)
    return import_source(source, tmp_path / f"{name}_model.py", name=f"gen_{name}")


def assert_gravity_close(g, ref):
    np.testing.assert_allclose(g, ref, rtol=1e-12, atol=1e-10)


def configurations(mod, seed, count=4):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2.0, 2.0, size=(count, mod.NJ))


def assert_batch_is_single_calls(mod, Q, load=0.0, com=(0.0, 0.0, 0.0)):
    """The vectorised results for the batch ``Q`` against one call per configuration."""
    T, J = mod.fk_jacobian(Q)
    G = mod.gravity(Q, load, com) if hasattr(mod, "gravity") else None
    for k in range(len(Q)):
        T1, J1 = mod.fk_jacobian(Q[k])
        np.testing.assert_allclose(T[k], T1, rtol=0, atol=BATCH_TOL)
        np.testing.assert_allclose(J[k], J1, rtol=0, atol=BATCH_TOL)
        if G is not None:
            np.testing.assert_allclose(G[k], mod.gravity(Q[k], load, com), rtol=0, atol=1e-12)


def check_against(mod, refs, seed, count=4):
    """Pose, Jacobian and gravity against each reference; the Jacobian also against
    finite differences of the module's own pose; the batch functions against the
    single calls."""
    Q = configurations(mod, seed, count)
    assert_batch_is_single_calls(mod, Q)
    for q in Q:
        T, J = mod.fk_jacobian(q)
        g = mod.gravity(q)
        np.testing.assert_allclose(J, fd_jacobian(mod.fk, q), rtol=0, atol=1e-8)
        for ref in refs:
            T_ref, J_ref = ref.fk_jacobian(q)
            np.testing.assert_allclose(T, T_ref, rtol=0, atol=TOL)
            np.testing.assert_allclose(J, J_ref, rtol=0, atol=TOL)
            assert_gravity_close(g, ref.gravity_torques(q))


# -- references -----------------------------------------------------------------------


@pytest.fixture(scope="module")
def panda(tmp_path_factory):
    """The Panda-like arm and its generated module (``kinmodel_panda``)."""
    model, base, tip = panda_model()
    mod = generate(tmp_path_factory.mktemp("panda"), model, base, tip, name="panda")
    return model, base, tip, mod


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    """A random 6-joint tree, its module ``r``, a tool frame and the module ``rt`` of the
    same arm with that tool (``tcp``)."""
    model, base, tip = random_model(11, n=6)
    T_tool = make_transform(rpy_to_matrix((0.3, -0.2, 1.1)), (0.05, 0.02, 0.12))
    folder = tmp_path_factory.mktemp("arm")
    plain = generate(folder, model, base, tip, name="r")
    with_tool = generate(folder, model, base, tip, name="rt", tcp=as_matrix4(T_tool))
    return plain, with_tool, T_tool


def test_panda_against_pinocchio_and_mujoco(panda):
    model, base, tip, mod = panda
    refs = [
        PinocchioRef(model, base, tip, mod.JOINT_NAMES),
        MujocoRef(model, base, tip, mod.JOINT_NAMES),
    ]
    check_against(mod, refs, seed=1, count=6)
    assert tuple(f"panda_joint{i}" for i in range(1, 8)) == mod.JOINT_NAMES
    assert mod.Q_MIN[3] == -3.0718 and mod.Q_MAX[5] == 3.7525


@pytest.mark.parametrize("seed", seeds(2, 6))
def test_random_tree_against_pinocchio_and_mujoco(tmp_path, seed):
    model, base, tip = random_model(seed, n=3 + seed % 5, branches=3)
    mod = generate(tmp_path, model, base, tip)
    refs = [
        PinocchioRef(model, base, tip, mod.JOINT_NAMES),
        MujocoRef(model, base, tip, mod.JOINT_NAMES),
    ]
    check_against(mod, refs, seed)


@pytest.mark.parametrize("seed", seeds(2, 6))
def test_pivots_and_references_against_mujoco(tmp_path, seed):
    model, base, tip = random_model(100 + seed, n=4 + seed % 3, pivots=True)
    mod = generate(tmp_path, model, base, tip)
    check_against(mod, [MujocoRef(model, base, tip, mod.JOINT_NAMES)], seed)


@pytest.mark.parametrize("seed", seeds(2, 6))
def test_random_urdf_files(tmp_path, seed):
    text, base, tip = random_urdf(seed, n_joints=3 + seed % 5, mimic_on_chain=seed % 2 == 1)
    path = write_files(tmp_path, {"robot.urdf": text})
    model = load_urdf(path)
    mod = generate(tmp_path, model, base, tip)
    refs = [
        PinocchioRef(model, base, tip, mod.JOINT_NAMES, xml=text),
        MujocoRef(model, base, tip, mod.JOINT_NAMES, xml=text),
    ]
    check_against(mod, refs, seed)


@pytest.mark.parametrize("seed", seeds(2, 8))
def test_random_mjcf_files(tmp_path, seed):
    text, base, tip = random_mjcf(seed, n_bodies=2 + seed % 5)
    path = write_files(tmp_path, {"robot.xml": text})
    model = load_mjcf(path)
    mod = generate(tmp_path, model, base, tip)
    check_against(mod, [MujocoRef(model, base, tip, mod.JOINT_NAMES, xml=text)], seed)


def test_base_below_the_root_and_gravity_vector(tmp_path):
    model, _, tip = random_model(7, n=6, fixed=False)
    chain = model.chain("world", tip)
    base = model.joint(chain.variables[1]).child  # start after the second joint
    gvec = (1.5, -2.0, -9.0)
    mod = generate(tmp_path, model, base, tip, gravity_vector=gvec)
    assert gvec == mod.GRAVITY
    refs = [
        PinocchioRef(model, base, tip, mod.JOINT_NAMES, gravity=gvec),
        MujocoRef(model, base, tip, mod.JOINT_NAMES, gravity=gvec),
    ]
    check_against(mod, refs, seed=7)


def test_dh_robot_closed_form_and_finite_differences(tmp_path):
    a = (0.0, -0.425, -0.39225, 0.0, 0.0, 0.0)
    alpha = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
    d = (0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823)
    theta = (0.0, 0.1, 0.0, -0.2, 0.0, 0.0)
    model = dh_robot(dict(a=a, alpha=alpha, d=d, theta=theta), name="ur5")
    mod = generate(tmp_path, model, "base", "tool", name="ur5", kinds=KINEMATICS)
    for q in configurations(mod, 3):
        np.testing.assert_allclose(mod.fk(q), dh_standard_product(a, alpha, d, theta, q), atol=TOL)
        np.testing.assert_allclose(mod.jacobian(q), fd_jacobian(mod.fk, q), atol=1e-8)
    assert not hasattr(mod, "gravity") and "gravity" not in mod.__all__


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_dh_robot_with_masses_and_prismatic_against_pinocchio(tmp_path, convention):
    rng = np.random.default_rng(len(convention))
    n = 5
    table = dict(
        a=tuple(rng.uniform(-0.4, 0.4, n)),
        alpha=tuple(rng.choice([0.0, math.pi / 2, -math.pi / 2, 0.3], n)),
        d=tuple(rng.uniform(-0.3, 0.3, n)),
        theta=tuple(rng.uniform(-1, 1, n)),
        joints="RRPRR",
        convention=convention,
        masses=tuple(rng.uniform(0.5, 3.0, n)),
        coms=tuple(tuple(rng.uniform(-0.1, 0.1, 3)) for _ in range(n)),
    )
    model = dh_robot(table, name="dh")
    mod = generate(tmp_path, model, "base", "tool", name="dh")
    check_against(mod, [PinocchioRef(model, "base", "tool", mod.JOINT_NAMES)], seed=4)


@pytest.mark.parametrize("seed", seeds(0, 4))  # check_against compares with them too
def test_jacobian_against_finite_differences(tmp_path, seed):
    model, base, tip = random_model(200 + seed, n=5, pivots=seed % 2 == 0)
    mod = generate(tmp_path, model, base, tip)
    for q in configurations(mod, seed):
        np.testing.assert_allclose(mod.jacobian(q), fd_jacobian(mod.fk, q), atol=1e-8)


# -- payload, tcp, seed API -------------------------------------------------------------


def test_payload_matches_the_jacobian_transpose(panda):
    mod = panda[3]
    load, com = 2.5, (0.01, -0.02, 0.1)
    gvec = np.array(mod.GRAVITY)
    for q in configurations(mod, 5):
        _, J_com = mod.kinmodel_panda(q, tcp=com, out="p")
        expected = mod.gravity(q) - load * J_com[:3].T @ gvec
        assert_gravity_close(mod.gravity(q, load, com), expected)
        assert_gravity_close(mod.gravmodel_panda(q, load, np.array(com)), expected)
        assert_gravity_close(mod.gravmodel_panda(q), mod.gravity(q))


def test_payload_lives_in_the_tool_frame(arm):
    plain, tool, T_tool = arm
    load, com = 1.7, np.array([0.03, 0.01, -0.02])
    point = T_tool[:3, :3] @ com + T_tool[:3, 3]  # the payload in the tip frame
    for q in configurations(plain, 12):
        _, J_point = plain.kinmodel_r(q, tcp=point, out="p")
        expected = plain.gravity(q) - load * J_point[:3].T @ np.array(plain.GRAVITY)
        assert_gravity_close(tool.gravity(q, load, com), expected)
        assert_gravity_close(tool.gravity(q), plain.gravity(q))


def test_load_only_model(tmp_path, panda):
    model, base, tip, full = panda
    mod = generate(tmp_path, model, base, tip, name="p0", include_link_masses=False)
    for q in configurations(mod, 6):
        np.testing.assert_array_equal(mod.gravity(q), np.zeros(7))
        assert_gravity_close(
            mod.gravity(q, 1.2, (0.0, 0.1, 0.0)),
            full.gravity(q, 1.2, (0.0, 0.1, 0.0)) - full.gravity(q),
        )


def _tool_forms(T_tool):
    from hatch_kinmodels.model.transforms import matrix_to_quat, matrix_to_rpy

    p = T_tool[:3, 3]
    return [
        T_tool,
        np.concatenate([p, matrix_to_quat(T_tool[:3, :3])]),
        np.concatenate([p, matrix_to_rpy(T_tool[:3, :3])]),
    ]


def test_kinmodel_outputs_and_tcp_forms(arm):
    mod, with_tool, T_tool = arm
    for q in configurations(mod, 8):
        T, J = mod.fk_jacobian(q)
        p, R, J1 = mod.kinmodel_r(q, out="pR")
        np.testing.assert_array_equal(p, T[:3, 3])
        np.testing.assert_array_equal(R, T[:3, :3])
        np.testing.assert_array_equal(J1, J)
        T2, _ = mod.kinmodel_r(q, out="T")
        np.testing.assert_array_equal(T2, T)
        x, _ = mod.kinmodel_r(q)
        w, xyz = x[3], x[4:]
        assert x.shape == (7,) and w >= 0 and math.isclose(np.linalg.norm(x[3:]), 1.0)
        R_from_quat = (
            (w * w - xyz @ xyz) * np.eye(3)
            + 2 * np.outer(xyz, xyz)
            + 2 * w * np.array([[0, -xyz[2], xyz[1]], [xyz[2], 0, -xyz[0]], [-xyz[1], xyz[0], 0]])
        )
        np.testing.assert_allclose(R_from_quat, R, atol=1e-14)
        T_ref, J_ref = with_tool.fk_jacobian(q)
        for form in _tool_forms(T_tool):
            Tt, Jt = mod.kinmodel_r(q, tcp=form, out="T")
            np.testing.assert_allclose(Tt, T_ref, atol=TOL)
            np.testing.assert_allclose(Jt, J_ref, atol=TOL)
        p3, J3 = mod.kinmodel_r(q, tcp=T_tool[:3, 3], out="p")
        np.testing.assert_allclose(p3, T_ref[:3, 3], atol=TOL)
        np.testing.assert_allclose(J3[:3], J_ref[:3], atol=TOL)
        R4, _ = mod.kinmodel_r(q, out="R")
        np.testing.assert_array_equal(R4, R)
    with pytest.raises(ValueError, match="out must be one of"):
        mod.kinmodel_r(q, out="bad")
    with pytest.raises(ValueError, match="tcp must be"):
        mod.kinmodel_r(q, tcp=(1.0, 2.0))


# -- batches, shapes, inputs --------------------------------------------------------------


@pytest.fixture(params=["arm", pytest.param("pivots", marks=pytest.mark.seeds)])
def batch_module(request, tmp_path):
    """The module arm's ``r``; under seeds also a 7-joint random tree with pivots."""
    if request.param == "arm":
        return request.getfixturevalue("arm")[0]
    model, base, tip = random_model(21, n=7, pivots=True)
    return generate(tmp_path, model, base, tip)


def test_batches_match_single_calls(batch_module):
    """A batch larger than one vectorised pass (4096): shapes, layout, chunk edges."""
    mod = batch_module
    Q = configurations(mod, 9, count=5000)
    T, J = mod.fk_jacobian(Q)
    assert T.shape == (5000, 4, 4) and J.shape == (5000, 6, mod.NJ)
    assert T.flags.c_contiguous and J.flags.c_contiguous
    np.testing.assert_array_equal(mod.fk(Q), T)
    np.testing.assert_array_equal(mod.jacobian(Q), J)
    assert_batch_is_single_calls(mod, Q[[0, 1, 4095, 4096, 4999]], 0.7, (0.1, 0.0, -0.1))
    G = mod.gravity(Q, 0.7, (0.1, 0.0, -0.1))
    assert G.shape == (5000, mod.NJ)
    for k in (0, 4095, 4096, 4999):
        np.testing.assert_allclose(T[k], mod.fk(Q[k]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(J[k], mod.jacobian(Q[k]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(G[k], mod.gravity(Q[k], 0.7, (0.1, 0.0, -0.1)), atol=1e-13)
    assert mod.fk(Q[:0]).shape == (0, 4, 4)


def test_inputs_and_shape_errors(panda):
    mod = panda[3]
    q = [0.1, -0.2, 0.3, -1.0, 0.5, 1.0, 0.2]
    T = mod.fk(np.array(q))
    np.testing.assert_array_equal(mod.fk(q), T)
    np.testing.assert_array_equal(mod.fk(tuple(q)), T)
    # the seed's function inlines other values (its outputs differ): same to rounding
    np.testing.assert_allclose(mod.kinmodel_panda(q, out="T")[0], T, rtol=0, atol=1e-15)
    for bad in ([0.0] * 6, np.zeros((2, 6)), np.zeros((2, 7, 1)), 0.5):
        for f in (mod.fk, mod.jacobian, mod.fk_jacobian, mod.gravity):
            with pytest.raises(ValueError, match=r"q must have shape \(7,\) or \(N, 7\)"):
                f(bad)
        with pytest.raises(ValueError, match=r"q must have shape \(7,\)"):
            mod.kinmodel_panda(bad)
        with pytest.raises(ValueError, match=r"q must have shape \(7,\)"):
            mod.gravmodel_panda(bad)
    with pytest.raises(ValueError, match=r"com must have shape \(3,\)"):
        mod.gravity(q, 1.0, (0.0, 0.0))


def test_mimic_follower_on_the_chain(tmp_path):
    for seed in range(40):
        model, base, tip = random_model(seed, n=6, mimic=True)
        chain = model.chain(base, tip)
        if any(j.mimic for j in chain.movable):
            break
    else:  # pragma: no cover - the seeds above contain one
        pytest.fail("no random robot with a mimic joint on the chain")
    mod = generate(tmp_path, model, base, tip)
    assert mod.NJ == len(chain.variables) < len(chain.movable)
    check_against(mod, [MujocoRef(model, base, tip, mod.JOINT_NAMES)], seed)
