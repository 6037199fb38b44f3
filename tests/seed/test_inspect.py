"""Seed-compatible inspection helpers: names, parameters, documented behaviour, errors."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest
import sympy as sp
import yourdfpy

from hatch_kinmodels import gen_models
from hatch_kinmodels.describe.mjcf import load_mjcf
from hatch_kinmodels.describe.urdf import load_urdf
from hatch_kinmodels.errors import DescriptionError
from hatch_kinmodels.model import Joint, Link, RobotModel
from hatch_kinmodels.model.transforms import make_transform, quat_to_matrix, rpy_to_matrix
from hatch_kinmodels.model.views import format_joint_table, format_tree
from hatch_kinmodels.seed import inspect as seed_inspect
from hatch_kinmodels.seed.inspect import (
    dh_transform,
    get_joint_chain,
    infer_joint_type,
    joint_transform,
    replace_trig_expressions,
    show_mjcf,
    show_mjcf_tree,
    show_urdf,
    show_urdf_tree,
    subsincos,
    symbolic_origin_matrix,
)
from tests.helpers.random_files import random_urdf
from tests.helpers.robots import dh_robot
from tests.helpers.urdfs import INSPECT_URDF

SEED_SIGNATURES = {
    "show_urdf": ["urdf_path"],
    "show_urdf_tree": ["urdf_path", "start_link", "max_depth"],
    "show_mjcf": ["xml_path"],
    "show_mjcf_tree": ["xml_path", "start_body", "max_depth"],
    "dh_transform": ["a", "alpha", "d", "theta"],
    "subsincos": ["s", "n"],
    "replace_trig_expressions": ["expr_str", "nq", "na"],
    "symbolic_origin_matrix": [
        "origin_np", "pos_prefix", "pos_index", "angle_prefix", "angle_index"
    ],
    "joint_transform": ["joint_type", "q"],
    "get_joint_chain": ["robot", "start_link", "end_link"],
    "infer_joint_type": ["joint_type", "axis"],
}  # fmt: skip

MJCF = """<mujoco model="m"><worldbody>
  <body name="a"><joint name="h" type="hinge"/><geom size="0.1"/>
    <body name="b"><joint name="sl" type="slide"/><geom size="0.1"/></body></body>
</worldbody></mujoco>
"""


@pytest.fixture
def urdf_path(tmp_path):
    path = tmp_path / "r.urdf"
    path.write_text(INSPECT_URDF, encoding="utf-8")
    return path


@pytest.fixture
def mjcf_path(tmp_path):
    path = tmp_path / "m.xml"
    path.write_text(MJCF, encoding="utf-8")
    return path


def test_names_and_parameters_are_the_seeds():
    assert sorted(seed_inspect.__all__) == sorted(SEED_SIGNATURES)
    for name, params in SEED_SIGNATURES.items():
        func = getattr(gen_models, name)
        assert func is getattr(seed_inspect, name)
        assert list(inspect.signature(func).parameters) == params, name
    sig = inspect.signature(symbolic_origin_matrix).parameters
    assert [sig[k].default for k in ("pos_prefix", "pos_index", "angle_prefix", "angle_index")] == [
        "p", 0, "a", 0,
    ]  # fmt: skip
    assert inspect.signature(show_urdf_tree).parameters["start_link"].default is None


# -- show_* ------------------------------------------------------------------------------
def test_show_urdf_prints_joint_table(urdf_path, capsys):
    assert show_urdf(urdf_path) is None
    out = capsys.readouterr().out.splitlines()
    assert out[0].split() == ["#", "type", "name", "parent", "child"]
    assert [line.split() for line in out[1:]] == [
        ["0", "revolute", "j1", "base", "l1"],
        ["1", "prismatic", "j2", "l1", "l2"],
        ["2", "fixed", "s", "base", "side"],
    ]


def test_show_urdf_tree(urdf_path, capsys):
    show_urdf_tree(urdf_path)
    assert capsys.readouterr().out == (
        "base\n|-- j1 (revolute) -> l1\n|   `-- j2 (prismatic) -> l2\n`-- s (fixed) -> side\n"
    )
    show_urdf_tree(urdf_path, start_link="l1")
    assert capsys.readouterr().out == "l1\n`-- j2 (prismatic) -> l2\n"
    show_urdf_tree(urdf_path, max_depth=1)
    assert capsys.readouterr().out == "base\n|-- j1 (revolute) -> l1\n`-- s (fixed) -> side\n"
    show_urdf_tree(urdf_path, max_depth=0)
    assert capsys.readouterr().out == "base\n"
    with pytest.raises(DescriptionError, match=r"link 'nope' is not in the description; links"):
        show_urdf_tree(urdf_path, start_link="nope")


def test_show_mjcf_and_tree(mjcf_path, capsys):
    show_mjcf(mjcf_path)
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[1:]]
    assert rows == [["0", "continuous", "h", "world", "a"], ["1", "prismatic", "sl", "a", "b"]]
    show_mjcf_tree(mjcf_path, start_body="a")
    assert capsys.readouterr().out == "a\n`-- sl (prismatic) -> b\n"
    show_mjcf_tree(mjcf_path)
    assert capsys.readouterr().out.startswith("world\n`-- h (continuous) -> a\n")


def test_format_tree_deep_chain_and_hostile_names():
    n = 1100  # deeper than Python's recursion limit
    model = dh_robot(dict(a=[0.1] * n, alpha=[0.0] * n, d=[0.0] * n))
    text = format_tree(model)
    assert text.count("\n") == len(model.joints)
    with pytest.raises(ValueError, match="max_depth"):
        format_tree(model, max_depth=-1)
    links = (Link("a"), Link("b\n'c"))
    odd = RobotModel("x", "<t>", links, (Joint(" j", "fixed", "a", "b\n'c"),))
    assert format_tree(odd) == "a\n`-- ' j' (fixed) -> \"b\\n'c\""
    assert "\n" not in format_joint_table(odd).splitlines()[1]


def test_held_joints_show_their_description_type(tmp_path):
    path = tmp_path / "b.xml"
    path.write_text(
        '<mujoco><worldbody><body name="a"><joint name="bj" type="ball"/><geom size="1"/>'
        "</body></worldbody></mujoco>"
    )
    assert format_joint_table(load_mjcf(path)).splitlines()[1].split() == [
        "0", "ball", "bj", "world", "a",
    ]  # fmt: skip


# -- sympy helpers -----------------------------------------------------------------------------
def test_dh_transform_matches_dh_robot():
    a, alpha, d, theta = sp.symbols("a alpha d theta")
    t = dh_transform(a, alpha, d, theta)
    assert isinstance(t, sp.MatrixBase) and t.shape == (4, 4)
    assert t[2, :].tolist() == [[0, sp.sin(alpha), sp.cos(alpha), d]]
    rng = np.random.default_rng(0)
    for _ in range(5):
        va, val, vd, vt = rng.uniform(-2, 2, 4)
        numeric = np.array(dh_transform(va, val, vd, vt).evalf(), dtype=float)
        model = dh_robot(dict(a=[va], alpha=[val], d=[vd], theta=[vt]))
        np.testing.assert_allclose(numeric, model.link_poses()["link1"], rtol=0, atol=1e-15)
        subs = np.array(t.subs({a: va, alpha: val, d: vd, theta: vt}).evalf(), dtype=float)
        np.testing.assert_allclose(subs, numeric, rtol=0, atol=1e-15)


def test_subsincos():
    s = "cos(q0)*sin(q1) + cos(alpha1)*sin(alpha0) + cos(q10) + cos(q2)"
    assert subsincos(s, 2) == "c0*s1 + ca1*sa0 + cos(q10) + cos(q2)"
    assert subsincos(s, 11) == "c0*s1 + ca1*sa0 + c10 + c2"
    assert subsincos(s, 0) == s


def test_replace_trig_expressions():
    s = "cos(q1)*sin(q2) - sin(a1)*cos(a2) + cos(q0) + cos(q12) + sin(a3)"
    assert replace_trig_expressions(s, 2, 2) == "c1*s2 - sa1*ca2 + cos(q0) + cos(q12) + sin(a3)"
    assert replace_trig_expressions(s, 12, 3) == "c1*s2 - sa1*ca2 + cos(q0) + c12 + sa3"


def _random_origins(rng, count):
    for k in range(count):
        if k % 4 == 0:
            r = rpy_to_matrix(rng.uniform(-3, 3, 3))
        elif k % 4 == 1:  # quarter turns and near gimbal lock
            r = rpy_to_matrix([rng.uniform(-3, 3), math.pi / 2 - 1e-7, rng.uniform(-3, 3)])
        elif k % 4 == 2:
            r = rpy_to_matrix(rng.choice([0.0, math.pi / 2, -math.pi / 2, math.pi], 3))
        else:
            r = quat_to_matrix(rng.normal(size=4))
        yield make_transform(r, rng.uniform(-1, 1, 3) * (rng.random(3) < 0.7))


def test_symbolic_origin_matrix_round_trip():
    rng = np.random.default_rng(3)
    for origin in _random_origins(rng, 60):
        t, pos_vars, pi, angle_vars, ai = symbolic_origin_matrix(origin)
        back = np.array(t.subs(dict(pos_vars + angle_vars)).evalf(), dtype=float)
        np.testing.assert_allclose(back, origin, rtol=0, atol=1e-15)
        assert pi == len(pos_vars) == np.count_nonzero(origin[:3, 3])
        assert ai == len(angle_vars)
        assert all(isinstance(v, float) for _, v in pos_vars + angle_vars)


def test_symbolic_origin_matrix_exact_quarter_turns_and_indices():
    origin = make_transform(rpy_to_matrix([math.pi / 2, 0.0, -math.pi / 2]), [0.0, 0.5, 0.0])
    t, pos_vars, pi, angle_vars, ai = symbolic_origin_matrix(origin, "d", 3, "th", 7)
    assert angle_vars == [] and ai == 7
    assert [str(s) for s, _ in pos_vars] == ["d3"] and pos_vars[0][1] == 0.5 and pi == 4
    assert t[:3, :3] == sp.Matrix(np.round(origin[:3, :3]).astype(int).tolist())
    near = make_transform(rpy_to_matrix([0.0, math.pi / 2 + 1e-9, 0.0]))  # not rounded
    t, _, _, angle_vars, _ = symbolic_origin_matrix(near)
    assert [abs(abs(v) - math.pi / 2) for _, v in angle_vars] == pytest.approx([1e-9], abs=1e-15)
    with pytest.raises(ValueError, match="finite 4x4"):
        symbolic_origin_matrix(np.eye(3))


@pytest.mark.parametrize(
    ("joint_type", "axis", "prismatic"),
    [
        ("Rx", (1, 0, 0), False), ("Ry", (0, 1, 0), False), ("Rz", (0, 0, 1), False),
        ("-Rx", (-1, 0, 0), False), ("-Ry", (0, -1, 0), False), ("-Rz", (0, 0, -1), False),
        ("R", (0, 0, 1), False), ("-R", (0, 0, -1), False),
        ("Px", (1, 0, 0), True), ("Py", (0, 1, 0), True), ("Pz", (0, 0, 1), True),
        ("-Px", (-1, 0, 0), True), ("-Py", (0, -1, 0), True), ("-Pz", (0, 0, -1), True),
        ("P", (0, 0, 1), True), ("-P", (0, 0, -1), True),
    ],
)  # fmt: skip
def test_joint_transform(joint_type, axis, prismatic):
    q = sp.Symbol("q")
    t = joint_transform(joint_type, q)
    joint = Joint("j", "prismatic" if prismatic else "revolute", "a", "b", axis=axis)
    for value in (0.3, -1.7):
        np.testing.assert_allclose(
            np.array(t.subs(q, value).evalf(), dtype=float), joint.transform(value), atol=1e-15
        )
    assert np.array(joint_transform(joint_type, 0.3).evalf(), dtype=float).shape == (4, 4)


def test_joint_transform_fixed_and_unknown():
    assert joint_transform("F", sp.Symbol("q")) == sp.eye(4)
    for bad in ("Rw", "rx", "", "PZ", "FF"):
        with pytest.raises(ValueError, match=r"unknown joint type"):
            joint_transform(bad, 0.1)


def test_get_joint_chain_matches_model(tmp_path):
    for seed in range(4):
        text, base, tip = random_urdf(seed, n_joints=4)
        path = tmp_path / f"r{seed}.urdf"
        path.write_text(text)
        robot = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
        model = load_urdf(path)
        expected = [j.name for j in model.path(base, tip)]
        assert get_joint_chain(robot, base, tip) == expected
        assert any(model.joint(n).type == "fixed" for n in get_joint_chain(robot, "root", tip))
        assert get_joint_chain(robot, tip, tip) == []
        with pytest.raises(ValueError, match=r"'base' is not below 'tip'"):
            get_joint_chain(robot, tip, base)
        with pytest.raises(ValueError, match=r"link 'nope' is not in the URDF"):
            get_joint_chain(robot, base, "nope")


@pytest.mark.parametrize(
    ("joint_type", "axis", "expected"),
    [
        ("revolute", [1, 0, 0], "Rx"), ("continuous", [0, -1, 0], "-Ry"),
        ("revolute", [0, 0, 2.0], "Rz"), ("prismatic", [0, 0, -1], "-Pz"),
        ("prismatic", np.array([0.0, 1.0, 0.0]), "Py"), ("fixed", [0.3, 0.2, 0.1], "F"),
    ],
)  # fmt: skip
def test_infer_joint_type(joint_type, axis, expected):
    assert infer_joint_type(joint_type, axis) == expected


def test_infer_joint_type_errors():
    with pytest.raises(ValueError, match="unknown joint type 'floating'"):
        infer_joint_type("floating", [1, 0, 0])
    with pytest.raises(ValueError, match=r"not a principal axis"):
        infer_joint_type("revolute", [1, 1, 0])
    with pytest.raises(ValueError, match=r"not a principal axis"):
        infer_joint_type("revolute", [1, 1e-9, 0])
    with pytest.raises(ValueError, match=r"not a 3-vector"):
        infer_joint_type("prismatic", [0, 0, 0])
