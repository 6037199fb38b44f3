"""Seed-compatible generators: files with marked sections, DH models, symbolic results."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from hatch_kinmodels import gen_models
from hatch_kinmodels.describe.mjcf import load_mjcf
from hatch_kinmodels.describe.urdf import load_urdf, model_from_yourdfpy
from hatch_kinmodels.errors import KinModelsError
from hatch_kinmodels.seed.generate import read_sections
from tests.helpers.random_files import random_mjcf, random_urdf
from tests.helpers.robots import MujocoRef, PinocchioRef, dh_standard_product, import_source

UR5 = {
    "nj": 6,
    "a": [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0],
    "alpha": [math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0],
    "d": [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823],
    "theta": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    "name": "ur5",
    "description": 'UR5 \'quoted\' """ description',
}


def dh_forward(table, q):
    """The table's closed-form pose (``theta`` defaults to zeros, as the seed reads it)."""
    theta = table.get("theta") or [0.0] * len(q)
    return dh_standard_product(table["a"], table["alpha"], table["d"], theta, q)


def test_api_is_the_seeds():
    import inspect

    sig = inspect.signature
    expected = [
        "robot_name",
        "urdf_path",
        "description",
        "initial_link",
        "final_link",
        "prefix",
        "filename",
    ]
    assert list(sig(gen_models.gen_kinmodel_urdf).parameters) == expected
    assert list(sig(gen_models.gen_gravmodel_urdf).parameters) == expected
    mj = ["robot_name", "xml_path", *expected[2:]]
    assert list(sig(gen_models.gen_kinmodel_mjcf).parameters) == mj
    assert list(sig(gen_models.gen_gravmodel_mjcf).parameters) == [*mj, "load_only"]
    assert sig(gen_models.gen_gravmodel_mjcf).parameters["load_only"].default is False
    assert list(sig(gen_models.gen_kinmodel_dh).parameters) == ["robot", "filename"]
    assert list(sig(gen_models.gen_kinmodel_dh_all).parameters) == ["number_of_joints", "filename"]
    assert list(sig(gen_models.compute_gravity_model).parameters)[-1] == "include_link_masses"
    for name in ("gen_kinmodel_urdf", "compute_forward_kinematics", "compute_gravity_model"):
        assert name in gen_models.__all__


def test_urdf_models_with_defaults_sections_and_same_bytes(tmp_path, monkeypatch, capsys):
    text, _, _ = random_urdf(4, 5, mimic_on_chain=True)
    text = text.replace('"root"', '"world"').replace('"tip"', '"arm_flange"')
    (tmp_path / "arm.urdf").write_text(text)
    monkeypatch.chdir(tmp_path)
    gen_models.gen_kinmodel_urdf("arm", "arm.urdf")  # defaults: world -> arm_flange
    gen_models.gen_gravmodel_urdf("arm", "arm.urdf", prefix="my_")
    assert "kinmodel_arm written to robot_models.py" in capsys.readouterr().out
    target = tmp_path / "robot_models.py"
    first = target.read_bytes()
    assert set(read_sections(first.decode())) == {"kinmodel_arm", "gravmodel_my_arm"}
    gen_models.gen_gravmodel_urdf("arm", "arm.urdf", prefix="my_")
    gen_models.gen_kinmodel_urdf("arm", "arm.urdf")
    assert target.read_bytes() == first  # replaced in place, order independent
    mod = import_source(first.decode(), tmp_path / "robot_models_import.py", "seed_models")
    model = load_urdf(tmp_path / "arm.urdf")
    names = mod.kinmodel_arm.joint_names
    refs = [PinocchioRef(model, "world", "arm_flange", names, xml=text)]
    rng = np.random.default_rng(4)
    for q in rng.uniform(-2, 2, size=(3, len(names))):
        p, R, J = mod.kinmodel_arm(q, out="pR")
        T_ref, J_ref = refs[0].fk_jacobian(q)
        np.testing.assert_allclose(p, T_ref[:3, 3], atol=1e-12)
        np.testing.assert_allclose(R, T_ref[:3, :3], atol=1e-12)
        np.testing.assert_allclose(J, J_ref, atol=1e-12)
        np.testing.assert_allclose(
            mod.gravmodel_my_arm(q), refs[0].gravity_torques(q), rtol=1e-12, atol=1e-10
        )


def test_mjcf_models_and_load_only(tmp_path):
    text, base, tip = random_mjcf(3, n_bodies=4)
    (tmp_path / "robot.xml").write_text(text)
    out = tmp_path / "models.py"
    kw = {"initial_link": base, "final_link": tip, "filename": str(out)}
    gen_models.gen_kinmodel_mjcf("bot", str(tmp_path / "robot.xml"), **kw)
    gen_models.gen_gravmodel_mjcf("bot", str(tmp_path / "robot.xml"), **kw)
    gen_models.gen_gravmodel_mjcf("botload", str(tmp_path / "robot.xml"), load_only=True, **kw)
    mod = import_source(out.read_text(), tmp_path / "models_import.py", "mjcf_models")
    model = load_mjcf(tmp_path / "robot.xml")
    names = mod.kinmodel_bot.joint_names
    ref = MujocoRef(model, base, tip, names, xml=text)
    for q in np.random.default_rng(3).uniform(-1, 1, size=(3, len(names))):
        T, J = mod.kinmodel_bot(q, out="T")
        T_ref, J_ref = ref.fk_jacobian(q)
        np.testing.assert_allclose(T, T_ref, atol=1e-12)
        np.testing.assert_allclose(J, J_ref, atol=1e-12)
        g = mod.gravmodel_bot(q)
        np.testing.assert_allclose(g, ref.gravity_torques(q), rtol=1e-12, atol=1e-10)
        np.testing.assert_array_equal(mod.gravmodel_botload(q), np.zeros(len(names)))
        with_load = mod.gravmodel_bot(q, 2.0, [0.0, 0.1, 0.0]) - g
        np.testing.assert_allclose(
            mod.gravmodel_botload(q, 2.0, [0.0, 0.1, 0.0]), with_load, atol=1e-12
        )


def test_dh_models(tmp_path):
    out = tmp_path / "dh.py"
    gen_models.gen_kinmodel_dh(UR5, filename=str(out))
    gen_models.gen_kinmodel_dh_all(6, filename=str(out))
    gen_models.gen_kinmodel_dh_all(3, filename=str(out))
    mod = import_source(out.read_text(), tmp_path / "dh_import.py", "dh_models")
    assert set(read_sections(out.read_text())) == {
        "kinmodel_ur5",
        "kinmodel_dh_6dof",
        "kinmodel_dh_3dof",
    }
    assert mod.kinmodel_ur5.description == UR5["description"]
    rng = np.random.default_rng(5)
    for q in rng.uniform(-3, 3, size=(4, 6)):
        T_ref = dh_forward(UR5, q)
        T, J = mod.kinmodel_ur5(q, out="T")
        np.testing.assert_allclose(T, T_ref, atol=1e-12)
        T2, J2 = mod.kinmodel_dh_6dof(q, UR5, out="T")
        np.testing.assert_allclose(T2, T_ref, atol=1e-12)
        np.testing.assert_allclose(J2, J, atol=1e-12)
    table = {k: list(rng.uniform(-1, 1, 3)) for k in ("a", "alpha", "d", "theta")}
    q = rng.uniform(-3, 3, 3)
    np.testing.assert_allclose(
        mod.kinmodel_dh_3dof(q, table, out="T")[0], dh_forward(table, q), atol=1e-12
    )
    no_theta = {k: v for k, v in table.items() if k != "theta"}
    np.testing.assert_allclose(
        mod.kinmodel_dh_3dof(q, no_theta, out="T")[0], dh_forward(no_theta, q), atol=1e-12
    )
    with pytest.raises(ValueError, match=r"DH\['a'\] must have 3 values"):
        mod.kinmodel_dh_3dof(q, {**table, "a": [0.0]})


def test_dh_with_masses_writes_gravity_too(tmp_path):
    out = tmp_path / "dh.py"
    robot = {**UR5, "masses": [3.7, 8.4, 2.3, 1.2, 1.2, 0.2], "coms": [[0.0, 0.0, 0.01]] * 6}
    gen_models.gen_kinmodel_dh(robot, filename=str(out))
    assert set(read_sections(out.read_text())) == {"kinmodel_ur5", "gravmodel_ur5"}


def test_foreign_files_are_never_overwritten(tmp_path):
    out = tmp_path / "robot_models.py"
    out.write_text("def kinmodel_mine(q):\n    return q\n")
    with pytest.raises(KinModelsError, match="not written by hatch-kinmodels"):
        gen_models.gen_kinmodel_dh_all(2, filename=str(out))
    assert out.read_text() == "def kinmodel_mine(q):\n    return q\n"


def test_compute_functions_accept_yourdfpy_and_model(tmp_path):
    import yourdfpy

    text, base, tip = random_urdf(6, 3)
    (tmp_path / "r.urdf").write_text(text)
    urdf = yourdfpy.URDF.load(str(tmp_path / "r.urdf"))
    model = load_urdf(tmp_path / "r.urdf")
    converted = model_from_yourdfpy(urdf)
    assert [j.name for j in converted.joints] == [j.name for j in model.joints]
    rng = np.random.default_rng(1)
    values = {j.name: rng.uniform(-1, 1) for j in model.joints if j.movable}
    want, got = model.link_poses(values), converted.link_poses(values)
    for link in model.links:
        np.testing.assert_allclose(got[link.name], want[link.name], atol=1e-14)
        assert converted.link(link.name).mass == link.mass
        np.testing.assert_allclose(converted.link(link.name).com, link.com, atol=1e-15)
    p, R, Jp, Jr, Q, a_vars, p_vars = gen_models.compute_forward_kinematics(urdf, base, tip)
    assert a_vars == [] and p_vars == [] and Q.shape == (len(model.chain(base, tip).variables), 1)
    grav, Qg, *rest = gen_models.compute_gravity_model(model, base, tip)
    assert rest == [[], [], [], []] and grav.shape == (len(Qg), 1)
    ref = PinocchioRef(model, base, tip, model.chain(base, tip).variables, xml=text)
    for q in np.random.default_rng(6).uniform(-1, 1, size=(2, len(Qg))):
        subs = dict(zip(list(Q), q, strict=True))
        subs.update({sp.Symbol(n): 0 for n in ("load", "com0", "com1", "com2")})
        T_ref, J_ref = ref.fk_jacobian(q)
        np.testing.assert_allclose(
            np.array(p.subs(subs), dtype=float).ravel(), T_ref[:3, 3], atol=1e-9
        )
        np.testing.assert_allclose(np.array(R.subs(subs), dtype=float), T_ref[:3, :3], atol=1e-9)
        np.testing.assert_allclose(np.array(Jp.subs(subs), dtype=float), J_ref[:3], atol=1e-9)
        np.testing.assert_allclose(np.array(Jr.subs(subs), dtype=float), J_ref[3:], atol=1e-9)
        np.testing.assert_allclose(
            np.array(grav.subs(subs), dtype=float).ravel(),
            ref.gravity_torques(q),
            rtol=1e-9,
            atol=1e-9,
        )
