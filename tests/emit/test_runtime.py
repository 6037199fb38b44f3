"""The runtime helpers pasted into generated modules, tested as the code they are.

``emit/runtime/{arguments,payload,tool}.py`` are real modules: they are imported here
and their functions checked directly (``NJ``, which a generated module defines, is
set on the module), against ``hatch_kinmodels.model.transforms``, closed forms and
finite differences. ``helper()`` is checked for what it pastes and the imports it
records.
"""

from __future__ import annotations

import ast
import builtins
import math
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.emit import runtime
from hatch_kinmodels.emit.runtime import PASTE_MARK, arguments, helper, payload, tool
from hatch_kinmodels.model.transforms import (
    make_transform,
    matrix_to_quat,
    quat_to_matrix,
    rot_x,
    rot_y,
    rot_z,
    rpy_to_matrix,
)
from tests.helpers import write
from tests.helpers.robots import fd_jacobian

RUNTIME = Path(runtime.__file__).parent


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    return quat_to_matrix(q / np.linalg.norm(q))


# -- arguments: _vector, _array ------------------------------------------------------------


@pytest.fixture
def nj3(monkeypatch: pytest.MonkeyPatch) -> None:
    """``arguments`` as pasted into a module with 3 joint variables."""
    monkeypatch.setattr(arguments, "NQ", 3)
    monkeypatch.setattr(arguments, "NV", 3)


@pytest.mark.parametrize("q", [[1, 2, 3], (1.0, 2.0, 3.0), np.array([1, 2, 3])])
def test_vector_gives_a_float_array(nj3: None, q: object) -> None:
    a = arguments._vector(q)
    assert type(a) is np.ndarray and a.dtype == np.float64
    np.testing.assert_array_equal(a, [1.0, 2.0, 3.0])


@pytest.mark.parametrize(
    ("q", "shape"), [([1, 2], "(2,)"), (np.zeros((2, 3)), "(2, 3)"), (0.5, "()"), ([], "(0,)")]
)
def test_vector_names_the_expected_shape(nj3: None, q: object, shape: str) -> None:
    with pytest.raises(ValueError) as info:
        arguments._vector(q)
    assert str(info.value) == f"q must have shape (3,), got shape {shape}"


@pytest.mark.parametrize("q", [[0, 1, 2], np.zeros((5, 3)), np.zeros((0, 3)), [[1, 2, 3]]])
def test_array_takes_one_configuration_or_a_batch(nj3: None, q: object) -> None:
    a = arguments._array(q)
    assert a.dtype == np.float64
    np.testing.assert_array_equal(a, np.asarray(q, dtype=float))


@pytest.mark.parametrize(
    ("q", "shape"),
    [
        ([1, 2], "(2,)"),
        (np.zeros((5, 2)), "(5, 2)"),
        (np.zeros((2, 3, 1)), "(2, 3, 1)"),
        (np.zeros((3, 1)), "(3, 1)"),
        (1.0, "()"),
    ],
)
def test_array_names_both_shapes(nj3: None, q: object, shape: str) -> None:
    with pytest.raises(ValueError) as info:
        arguments._array(q)
    assert str(info.value) == f"q must have shape (3,) or (N, 3), got shape {shape}"


def test_arguments_read_nj_of_the_module(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(arguments, "NQ", 7)
    assert arguments._vector(range(7)).shape == (7,)
    with pytest.raises(ValueError, match=r"^q must have shape \(7,\), got shape \(3,\)$"):
        arguments._vector([1, 2, 3])


# -- payload: _com3 ---------------------------------------------------------------------------


@pytest.mark.parametrize("com", [(0.1, 0.2, 0.3), (1, 2, 3)])
def test_com3_passes_a_3_tuple_through_unchanged(com: tuple) -> None:
    assert payload._com3(com) is com  # the fast path: the numbers are used as they are


@pytest.mark.parametrize("com", [[0.1, 0.2, 0.3], np.array([0.1, 0.2, 0.3]), [1, 2, 3]])
def test_com3_gives_three_floats(com: object) -> None:
    c = payload._com3(com)
    assert len(c) == 3 and all(isinstance(v, float) for v in c)
    assert list(c) == [float(v) for v in np.asarray(com, dtype=float)]


@pytest.mark.parametrize(
    ("com", "shape"),
    [((0.1, 0.2), "(2,)"), ([0.0] * 4, "(4,)"), (np.zeros((3, 1)), "(3, 1)"), (1.0, "()")],
)
def test_com3_names_the_shape(com: object, shape: str) -> None:
    with pytest.raises(ValueError) as info:
        payload._com3(com)
    assert str(info.value) == f"com must have shape (3,), got shape {shape}"


# -- tool: rotations, tool frames, quaternions, output forms -----------------------------------


def test_rotation_rpy_is_urdfs_rz_ry_rx() -> None:
    rng = np.random.default_rng(1)
    for roll, pitch, yaw in rng.uniform(-math.pi, math.pi, size=(20, 3)):
        R = tool._rotation_rpy(roll, pitch, yaw)
        np.testing.assert_allclose(R, rot_z(yaw) @ rot_y(pitch) @ rot_x(roll), atol=1e-15)
        np.testing.assert_allclose(R, rpy_to_matrix((roll, pitch, yaw)), atol=1e-15)


def test_rotation_quat_normalises_and_matches_the_model() -> None:
    rng = np.random.default_rng(2)
    for quat in rng.normal(size=(20, 4)):
        unit = quat / np.linalg.norm(quat)
        R = tool._rotation_quat(*(3.0 * quat).tolist())  # not unit: normalised
        np.testing.assert_allclose(R, quat_to_matrix(unit), atol=1e-15)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)
    # a half turn about z: (w, x, y, z) = (0, 0, 0, 1)
    np.testing.assert_allclose(tool._rotation_quat(0.0, 0.0, 0.0, 1.0), rot_z(math.pi), atol=1e-15)


@pytest.mark.parametrize("quat", [(0.0, 0.0, 0.0, 0.0), (math.nan, 0.0, 0.0, 1.0)])
def test_rotation_quat_refuses_no_direction(quat: tuple[float, ...]) -> None:
    with pytest.raises(ValueError, match=r"^tcp quaternion must not be zero$"):
        tool._rotation_quat(*quat)


def tool_forms(T: np.ndarray) -> dict[str, object]:
    """The ways a tool frame can be given, from its 4x4 matrix."""
    p = T[:3, 3]
    return {
        "4x4": T,
        "4x4 list": T.tolist(),
        "7-vector": np.concatenate([p, matrix_to_quat(T[:3, :3])]),
        "7-vector, quaternion not unit": np.concatenate(
            [p, 2.0 * np.array(matrix_to_quat(T[:3, :3]))]
        ),
        "6-vector": np.concatenate([p, _rpy(T[:3, :3])]),
    }


def _rpy(R: np.ndarray) -> np.ndarray:
    from hatch_kinmodels.model.transforms import matrix_to_rpy

    return np.array(matrix_to_rpy(R))


def test_tool_reads_every_form() -> None:
    T = make_transform(rpy_to_matrix((0.3, -0.2, 1.1)), (0.05, 0.02, 0.12))
    for form, tcp in tool_forms(T).items():
        R, p = tool._tool(tcp)
        np.testing.assert_allclose(R, T[:3, :3], atol=1e-15, err_msg=form)
        np.testing.assert_allclose(p, T[:3, 3], atol=0, err_msg=form)
    for offset in ([0.1, 0.2, 0.3], np.array([[0.1], [0.2], [0.3]]), (0.1, 0.2, 0.3)):
        R, p = tool._tool(offset)
        np.testing.assert_array_equal(R, np.eye(3))
        np.testing.assert_array_equal(p, [0.1, 0.2, 0.3])


@pytest.mark.parametrize(
    ("tcp", "shape"),
    [((1.0, 2.0), "(2,)"), (np.zeros((3, 3)).tolist(), "(9,)"), ([0.0] * 5, "(5,)")],
)
def test_tool_names_what_it_takes(tcp: object, shape: str) -> None:
    with pytest.raises(ValueError) as info:
        tool._tool(tcp)
    assert str(info.value) == (
        f"tcp must be a 3-vector, a 4x4 matrix, a 7-vector or a 6-vector, got shape {shape}"
    )


def spatial_arm(q, T_tool: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A 3R arm in closed form, ``Rz(q0) Tz(0.3) Ry(q1) Tx(0.4) Rx(q2) Tx(0.2) T_tool``:
    the pose and the geometric Jacobian, columns ``a_i x (p - o_i)`` over ``a_i``."""
    R0 = rot_z(q[0])
    o1 = np.array([0.0, 0.0, 0.3])
    R1 = R0 @ rot_y(q[1])
    o2 = o1 + R1 @ np.array([0.4, 0.0, 0.0])
    R2 = R1 @ rot_x(q[2])
    T = make_transform(R2, o2 + R2 @ np.array([0.2, 0.0, 0.0]))
    if T_tool is not None:
        T = T @ T_tool
    p = T[:3, 3]
    axes = [np.array([0.0, 0.0, 1.0]), R0 @ np.array([0.0, 1.0, 0.0]), R1 @ np.array([1.0, 0, 0])]
    origins = [np.zeros(3), o1, o2]
    J = np.array([[*np.cross(a, p - o), *a] for a, o in zip(axes, origins, strict=True)]).T
    return T, J


def test_with_tool_is_the_pose_and_jacobian_of_the_tool_point() -> None:
    """Against the tool frame composed in closed form, and finite differences of its pose."""
    rng = np.random.default_rng(4)
    T_tool = make_transform(random_rotation(rng), (0.05, -0.03, 0.11))
    for q in rng.uniform(-2.0, 2.0, size=(5, 3)):
        T, J = spatial_arm(q)
        np.testing.assert_allclose(J, fd_jacobian(lambda x: spatial_arm(x)[0], q), atol=1e-8)
        want_T, want_J = spatial_arm(q, T_tool)
        fd_J = fd_jacobian(lambda x: spatial_arm(x, T_tool)[0], q)
        for form, tcp in tool_forms(T_tool).items():
            p, R, Jt = tool._with_tool(T[:3, 3], T[:3, :3], J, tcp)
            np.testing.assert_allclose(p, want_T[:3, 3], atol=1e-15, err_msg=form)
            np.testing.assert_allclose(R, want_T[:3, :3], atol=1e-15, err_msg=form)
            np.testing.assert_allclose(Jt, want_J, atol=1e-15, err_msg=form)
            np.testing.assert_allclose(Jt, fd_J, atol=1e-8, err_msg=form)
            np.testing.assert_array_equal(Jt[3:], J[3:])  # the angular rows do not change
        # a pure offset moves the point, not the rotation
        p, R, Jt = tool._with_tool(T[:3, 3], T[:3, :3], J, T_tool[:3, 3])
        np.testing.assert_allclose(p, want_T[:3, 3], atol=1e-15)
        np.testing.assert_array_equal(R, T[:3, :3])
        np.testing.assert_allclose(Jt, want_J, atol=1e-15)


def test_with_tool_on_a_batch_shaped_jacobian_column_by_column() -> None:
    """J may have any number of columns: each moves as v + w x r."""
    rng = np.random.default_rng(5)
    R = random_rotation(rng)
    J = rng.normal(size=(6, 7))
    offset = np.array([0.1, -0.2, 0.3])
    _, _, Jt = tool._with_tool(np.zeros(3), R, J, offset)
    r = R @ offset
    for k in range(7):
        np.testing.assert_allclose(Jt[:3, k], J[:3, k] + np.cross(J[3:, k], r), atol=1e-15)


def rotations_for_every_branch() -> list[tuple[str, np.ndarray]]:
    """Rotations whose trace is positive, or whose largest diagonal entry is x, y or z."""
    return [
        ("trace > 0", rpy_to_matrix((0.2, -0.3, 0.4))),
        ("x largest", quat_to_matrix((0.05, 1.0, 0.1, 0.05))),
        ("y largest", quat_to_matrix((0.05, 0.1, 1.0, 0.05))),
        ("z largest", quat_to_matrix((0.05, 0.1, 0.05, 1.0))),
        ("half turn about x", rot_x(math.pi)),
        ("half turn about y", rot_y(math.pi)),
        ("half turn about z", rot_z(math.pi)),
        ("identity", np.eye(3)),
    ]


@pytest.mark.parametrize(("case", "R"), rotations_for_every_branch())
def test_quaternion_is_the_models_with_w_non_negative(case: str, R: np.ndarray) -> None:
    w, x, y, z = tool._quaternion(R)
    assert w >= 0.0
    assert math.isclose(w * w + x * x + y * y + z * z, 1.0, rel_tol=0, abs_tol=1e-15)
    np.testing.assert_allclose(quat_to_matrix((w, x, y, z)), R, atol=1e-15)
    np.testing.assert_allclose((w, x, y, z), matrix_to_quat(R), atol=1e-15)


def test_quaternion_of_random_rotations_round_trips() -> None:
    rng = np.random.default_rng(6)
    for _ in range(200):
        R = random_rotation(rng)
        quat = tool._quaternion(R)
        assert quat[0] >= 0.0
        np.testing.assert_allclose(tool._rotation_quat(*quat), R, atol=1e-14)


def test_select_every_output_form() -> None:
    rng = np.random.default_rng(7)
    R = random_rotation(rng)
    p, J = rng.normal(size=3), rng.normal(size=(6, 4))
    for out, want in (("pR", (p, R, J)), ("p", (p, J)), ("R", (R, J))):
        got = tool._select(p, R, J, out)
        assert len(got) == len(want) and all(a is b for a, b in zip(got, want, strict=True))
    T, J_T = tool._select(p, R, J, "T")
    np.testing.assert_array_equal(T, make_transform(R, p))
    assert J_T is J
    x, J_x = tool._select(p, R, J, "x")
    assert x.shape == (7,) and J_x is J
    np.testing.assert_array_equal(x[:3], p)
    np.testing.assert_array_equal(x[3:], tool._quaternion(R))
    with pytest.raises(ValueError) as info:
        tool._select(p, R, J, "xyz")
    assert str(info.value) == "out must be one of 'x', 'pR', 'T', 'p', 'R', got 'xyz'"


# -- helper(): what is pasted and what it imports ---------------------------------------------


@pytest.mark.parametrize(
    ("name", "imports"),
    [
        ("arguments", (("numpy", "_np"),)),
        ("floating", (("numpy", "_np"),)),
        ("payload", (("numpy", "_np"),)),
        ("tool", (("math", "_math"), ("numpy", "_np"))),
    ],
)
def test_helper_pastes_what_follows_the_mark(name: str, imports: tuple) -> None:
    h = helper(name)
    source = (RUNTIME / f"{name}.py").read_text(encoding="utf-8")
    head, after = source.split(PASTE_MARK + "\n")
    assert h.name == name and h.imports == imports
    assert h.text == after.strip("\n") + "\n"
    assert PASTE_MARK not in h.text
    # the pasted text defines only functions, and uses no name it does not get from the
    # module it is pasted into (its imports' aliases and NJ)
    tree = ast.parse(h.text)
    assert all(isinstance(node, ast.FunctionDef) for node in tree.body)
    defined = {node.name for node in tree.body}
    loaded = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)
    }
    assigned = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)
    }
    args = {a.arg for node in tree.body for a in node.args.args}
    args |= {node.args.vararg.arg for node in tree.body if node.args.vararg}
    free = loaded - defined - assigned - args - set(dir(builtins))
    given = {"NQ", "NV", "FLOATING", "_BALLS", "_LINEAR_Q", "_LINEAR_V", "_array"}
    assert free <= {alias for _, alias in imports} | given, free
    # the linting stand-ins for the module's NQ and NV stay above the mark
    stand_in = "NQ = NV = 1"
    assert (stand_in in head) == (name in ("arguments", "floating")) and stand_in not in h.text


def test_helper_of_another_package_and_a_file_without_mark(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    package = tmp_path / "rt_pkg_for_helper"
    write(package / "__init__.py", "")
    write(
        package / "good.py",
        f"import os as _os\nimport sys\n\n{PASTE_MARK}\n\n\ndef f():\n    return _os\n",
    )
    write(package / "bad.py", "def f():\n    return 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    h = helper("good", "rt_pkg_for_helper")
    assert h.imports == (("os", "_os"), ("sys", "sys"))
    assert h.text == "def f():\n    return _os\n"
    with pytest.raises(ValueError, match=r"^runtime helper bad\.py has no paste mark$"):
        helper("bad", "rt_pkg_for_helper")


def test_the_c_runtime_is_read_by_its_named_sections(tmp_path, monkeypatch):
    """extension.c is cut at its section lines, not at a #define: the includes open the
    extension, the stand-ins are the file's own, the runtime is pasted; a file without
    the sections is refused."""
    from hatch_kinmodels.emit.runtime import c_helper, c_sections

    source = (Path(runtime.__file__).parent / "extension.c").read_text(encoding="utf-8")
    sections = c_sections(source)
    assert list(sections) == ["includes", "stand-ins", "runtime"]
    assert "#define KM_NJ 1\n" in sections["stand-ins"]
    extension = c_helper("extension")
    assert extension.head.startswith("#define PY_SSIZE_T_CLEAN\n") and "KM_NJ" not in extension.head
    assert "#define KM_NJ" not in extension.text and "km_dispatch" in extension.text
    package = tmp_path / "rt_c_pkg"
    write(package / "__init__.py", "")
    write(package / "plain.c", "#define PY_SSIZE_T_CLEAN\n#define KM_NJ 1\nint x;\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(ValueError, match=r"^runtime file plain\.c has no section includes, run"):
        c_helper("plain", "rt_c_pkg")
