"""The strict URDF reader against yourdfpy, the reference, on every URDF the tests have.

Each file is read by ``load_urdf`` (the standard library's XML parser, no yourdfpy) and by
``tests.helpers.yourdfpy_reference`` (yourdfpy and lxml, as the package read URDF before);
the two RobotModels must be identical, compared by ``repr`` (so even the sign of a zero
counts), and so must the warnings. Modules generated for the repository's URDF robots
must be the same bytes whichever reader read them. Malformed files give one line naming
the file and the link or joint.
"""

from __future__ import annotations

import importlib.metadata
import os
import warnings
from pathlib import Path

import pytest

import hatch_kinmodels.describe.urdf as urdf_module
from hatch_kinmodels.describe.urdf import load_urdf
from hatch_kinmodels.errors import DescriptionError, KinModelsWarning
from hatch_kinmodels.pipeline.generate import generate_one
from hatch_kinmodels.spec import load_spec_file
from tests.helpers import REPO, require
from tests.helpers.projects import ARM_URDF
from tests.helpers.random_files import random_urdf
from tests.helpers.robots import panda_model, random_model, to_urdf
from tests.helpers.yourdfpy_reference import load_urdf_yourdfpy

require("yourdfpy")


def read_both(path: Path) -> tuple[str, list[str]]:
    """repr of the model and the warnings, after checking both readers agree on them.

    A file the package refuses (one DescriptionError line) must be one the reference
    cannot read either; the message is returned in place of the repr.
    """
    with warnings.catch_warnings(record=True) as ours_warned:
        warnings.simplefilter("always")
        try:
            ours = load_urdf(path)
        except DescriptionError as exc:
            with pytest.raises(Exception):  # noqa: B017 - yourdfpy raises what it raises
                load_urdf_yourdfpy(path)
            return str(exc), []
    with warnings.catch_warnings(record=True) as ref_warned:
        warnings.simplefilter("always")
        ref = load_urdf_yourdfpy(path)
    messages = [str(w.message) for w in ours_warned]
    assert repr(ours) == repr(ref)
    assert messages == [str(w.message) for w in ref_warned if w.category is KinModelsWarning]
    return repr(ours), messages


@pytest.fixture
def write(tmp_path):
    def _write(text: str | bytes, name: str = "robot.urdf") -> Path:
        path = tmp_path / name
        path.write_bytes(text.encode("utf-8") if isinstance(text, str) else text)
        return path

    return _write


# -- the URDF files of this repository and of the tests ---------------------------------
REPO_URDFS = sorted(
    path.relative_to(REPO).as_posix()
    for folder in ("robot_specs", "example_project/descriptions")
    for path in (REPO / folder).rglob("*.urdf")
)


def test_repository_urdfs_are_found():
    assert {"robot_specs/ur5/ur5.urdf", "robot_specs/panda/panda.urdf"} <= set(REPO_URDFS)
    assert "example_project/descriptions/ur5_like.urdf" in REPO_URDFS


@pytest.mark.parametrize("relative", REPO_URDFS)
def test_repository_urdf(relative):
    read_both(REPO / relative)


def _test_module_urdfs() -> dict[str, str]:
    """URDF texts that other test modules and helpers write (imported, not copied)."""
    from tests.helpers.urdfs import INSPECT_URDF, ONE_JOINT_URDF, TWO_LINK_URDF

    texts = {
        "projects_arm": ARM_URDF,
        "test_inspect": INSPECT_URDF,
        "test_spec": ONE_JOINT_URDF,
        "test_pipeline": TWO_LINK_URDF.format(m1=2.0),
        "panda_model": to_urdf(panda_model()[0]),
    }
    for seed in range(8):
        model, _, _ = random_model(seed, n=3 + seed, general=seed % 2 == 0, mimic=False)
        texts[f"random_model{seed}"] = to_urdf(model)
    return texts


TEST_URDFS = _test_module_urdfs()


@pytest.mark.parametrize("name", sorted(TEST_URDFS))
def test_urdfs_of_the_tests(name, write):
    read_both(write(TEST_URDFS[name]))


@pytest.mark.parametrize(
    "seed", [*range(20), *(pytest.param(s, marks=pytest.mark.seeds) for s in range(20, 60))]
)
def test_random_urdfs(seed, write):
    text, _, _ = random_urdf(
        seed,
        n_joints=2 + seed % 9,
        branches=seed % 4,
        massless=(0.0, 0.3, 0.7)[seed % 3],
        mimic_on_chain=seed % 2 == 1,
        mujoco=seed % 5 != 0,
    )
    read_both(write(text))


# -- example-robot-data (the test extra installs it; skipped when absent) ----------------
def _example_robot_data() -> list[Path]:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return []
    robots = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    return sorted(robots.rglob("*.urdf"))


EXAMPLE_ROBOT_DATA = _example_robot_data()


@pytest.mark.skipif(not EXAMPLE_ROBOT_DATA, reason="example-robot-data is not installed")
@pytest.mark.parametrize(
    "path",
    # every 4th robot in the inner loop, all 69 in the full run
    [p if i % 4 == 0 else pytest.param(p, marks=pytest.mark.seeds)
     for i, p in enumerate(EXAMPLE_ROBOT_DATA)],
    ids=[p.name for p in EXAMPLE_ROBOT_DATA] or None,
)  # fmt: skip
def test_example_robot_data(path):
    read_both(path)


def test_example_robot_data_is_many_robots():
    if not EXAMPLE_ROBOT_DATA and not os.environ.get("CI"):  # in CI a missing one fails
        pytest.skip("example-robot-data is not installed")
    assert len(EXAMPLE_ROBOT_DATA) >= 50


# -- hand-written edge cases ------------------------------------------------------------
LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def two_links(joint: str = "", *, jtype: str = "revolute", links: str = "") -> str:
    return (
        f'<robot name="r"><link name="a">{links}</link><link name="b"/>'
        f'<joint name="j" type="{jtype}"><parent link="a"/><child link="b"/>{joint}</joint>'
        "</robot>"
    )


INERTIA = '<inertia ixx="1" ixy="0.1" ixz="0.2" iyy="2" iyz="0.3" izz="3"/>'
EDGE = {
    "limit_without_bounds": two_links('<limit effort="1" velocity="1"/>'),
    "limit_lower_only": two_links('<limit lower="-0.5" effort="1" velocity="1"/>'),
    "limit_upper_only": two_links('<limit upper="0.5" effort="1" velocity="1"/>'),
    "limit_empty_element": two_links("<limit/>"),
    "no_limit_prismatic": two_links("", jtype="prismatic"),
    "continuous_with_limit": two_links(LIMIT, jtype="continuous"),
    "no_axis": two_links(LIMIT),
    "axis_without_xyz": two_links(f"<axis/>{LIMIT}"),
    "axis_negative": two_links(f'<axis xyz="0 0 -1"/>{LIMIT}'),
    "axis_general": two_links(f'<axis xyz="0.6 0 -0.8"/>{LIMIT}'),
    "axis_non_unit": two_links(f'<axis xyz="0 3 4"/>{LIMIT}'),
    "axis_on_fixed_ignored": two_links('<axis xyz="0 0 0"/>', jtype="fixed"),
    "origin_xyz_only": two_links(f'<origin xyz="0.1 0.2 0.3"/>{LIMIT}'),
    "origin_rpy_only": two_links(f'<origin rpy="0.1 -0.2 0.3"/>{LIMIT}'),
    "origin_empty": two_links(f"<origin/>{LIMIT}"),
    "origin_quarter_turns": two_links(
        f'<origin rpy="1.5707963267948966 3.141592653589793 -1.5707963267948966"/>{LIMIT}'
    ),
    "origin_gimbal": two_links(f'<origin rpy="0.3 1.5707963267948966 -0.2"/>{LIMIT}'),
    "scientific_notation": two_links(
        '<origin xyz="1e-3 -2.5E+1 .5" rpy="1E-1 -0e0 +3.0e-2"/><axis xyz="0 1e0 0"/>'
        '<limit lower="-1.5e0" upper="2E0" effort="1e2" velocity="3.5E-1"/>'
    ),
    "negative_zero": two_links('<origin xyz="-0 -0.0 0" rpy="-0 0 -0.0"/><axis xyz="-0 0 1"/>'),
    "whitespace_in_numbers": two_links(
        '<origin xyz="  0.1\t0.2\n0.3  " rpy="\n0.1  0.2 0.3\t"/>'
        '<axis xyz=" 0  0  1 "/><limit lower=" -1 " upper="1 " effort="1" velocity="1"/>'
    ),
    "char_references_in_numbers": two_links('<origin xyz="0.1&#9;0.2&#10;0.3"/>' + LIMIT),
    "safety_calibration_dynamics": two_links(
        LIMIT + '<safety_controller soft_lower_limit="-0.9" soft_upper_limit="0.9" '
        'k_position="10" k_velocity="1"/><calibration rising="0.1" falling="0.2"/>'
        '<dynamics damping="0.5" friction="0.1"/>'
    ),
    "inertial_without_origin": two_links(
        LIMIT, links=f'<inertial><mass value="2"/>{INERTIA}</inertial>'
    ),
    "inertial_without_inertia": two_links(
        LIMIT,
        links='<inertial><origin xyz="0.1 0 0" rpy="0.2 0.3 0.4"/><mass value="2"/></inertial>',
    ),
    "inertial_rotated": two_links(
        LIMIT,
        links=f'<inertial><origin xyz="0.1 -0.2 0.3" rpy="0.4 0.2 -0.7"/><mass value="2.5"/>'
        f"{INERTIA}</inertial>",
    ),
    "inertial_zero_mass": two_links(
        LIMIT, links=f'<inertial><mass value="0"/>{INERTIA}</inertial>'
    ),
    "floating_and_planar": (
        '<robot name="r"><link name="w"/><link name="a"/><link name="b"/>'
        '<joint name="free" type="floating"><parent link="w"/><child link="a"/>'
        '<origin xyz="1 2 3" rpy="0.1 0.2 0.3"/></joint>'
        '<joint name="pl" type="planar"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    ),
    "mimic_defaults": (
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
        f'<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>'
        '<joint name="j2" type="continuous"><parent link="b"/><child link="c"/>'
        '<mimic joint="j1"/></joint></robot>'
    ),
    "mimic_chain": (
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>'
        f'<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>'
        '<joint name="j2" type="revolute"><parent link="b"/><child link="c"/>'
        f'{LIMIT}<mimic joint="j1"/></joint>'
        '<joint name="j3" type="prismatic"><parent link="c"/><child link="d"/>'
        f'{LIMIT}<mimic joint="j2" multiplier="-2.5e-1"/></joint></robot>'
    ),
    "mimic_offset_only": (
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
        f'<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>'
        '<joint name="j2" type="continuous"><parent link="b"/><child link="c"/>'
        '<mimic joint="j1" offset="0.5"/></joint></robot>'
    ),
    "everything_a_model_does_not_read": (
        '<?xml version="1.0" encoding="utf-8"?>\n<!-- a comment -->\n'
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro" version="1.0">'
        '<material name="red"><color rgba="1 0 0 1"/></material>'
        '<link name="a"><visual><origin xyz="0 0 1"/><geometry>'
        '<mesh filename="package://nothere/a.stl" scale="1 1 1"/></geometry>'
        '<material name="red"/></visual><collision><geometry><box size="1 2 3"/></geometry>'
        "</collision></link>"
        '<link name="b"><visual><geometry><cylinder radius="0.1" length="0.2"/></geometry>'
        '<material name="m2"><texture filename="t.png"/></material></visual></link>'
        '<xacro:property name="x" value="1"/>'
        f'<joint name="j" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>'
        '<transmission name="t"><type>transmission_interface/SimpleTransmission</type>'
        '<joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>'
        '<actuator name="m"><mechanicalReduction>1</mechanicalReduction></actuator>'
        '</transmission><gazebo reference="a"><material>Gazebo/Red</material></gazebo>'
        "<?some processing instruction?></robot>\n"
    ),
    "unicode_and_escaped_names": (
        '<robot name="r&#252;"><link name="a&amp;&lt;&quot;b"/><link name="l\u00fcnk \u4e2d"/>'
        '<joint name="j&#10;1" type="fixed"><parent link="a&amp;&lt;&quot;b"/>'
        '<child link="l\u00fcnk \u4e2d"/></joint></robot>'
    ),
    "joints_before_links": (
        '<robot name="r"><joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        f'{LIMIT}</joint><link name="b"/><link name="a"/></robot>'
    ),
    "single_link": '<robot name="r"><link name="only"/></robot>',
    "doctype_without_subset": '<!DOCTYPE robot>\n<robot name="r"><link name="a"/></robot>',
}


@pytest.mark.parametrize("name", sorted(EDGE))
def test_edge_case(name, write):
    _, messages = read_both(write(EDGE[name]))
    assert bool(messages) == (name == "axis_non_unit"), messages


@pytest.mark.parametrize(
    ("encoding", "bom"),
    [("utf-8", b"\xef\xbb\xbf"), ("utf-16-le", b"\xff\xfe"), ("iso-8859-1", b"")],
)
def test_encodings(encoding, bom, write):
    text = EDGE["unicode_and_escaped_names"].replace("\u4e2d", "x")
    declared = encoding if encoding != "utf-16-le" else "utf-16"
    data = bom + f'<?xml version="1.0" encoding="{declared}"?>\n{text}'.encode(encoding)
    ours, _ = read_both(write(data))
    assert "lünk x" in ours


def test_values_of_the_edge_cases(write):
    """What the mapping is (the reference agrees above): a few values spelled out."""
    model = load_urdf(write(EDGE["limit_lower_only"]))
    assert (model.joint("j").lower, model.joint("j").upper) == (-0.5, 0.0)
    model = load_urdf(write(EDGE["limit_empty_element"]))
    assert (model.joint("j").lower, model.joint("j").upper) == (0.0, 0.0)
    model = load_urdf(write(EDGE["axis_without_xyz"]))
    assert model.joint("j").axis == (1.0, 0.0, 0.0)
    model = load_urdf(write(EDGE["mimic_chain"]))
    assert model.joint("j3").mimic.multiplier == -0.25
    assert model.mimic_root(model.joint("j3")) == ("j1", -0.25, 0.0)
    model = load_urdf(write(EDGE["inertial_without_inertia"]))
    assert model.link("a").mass == 2.0 and model.link("a").com == (0.1, 0.0, 0.0)
    assert model.link("a").inertia == ((0.0, 0.0, 0.0),) * 3
    model = load_urdf(write(EDGE["scientific_notation"]))
    assert model.joint("j").origin[1][3] == -25.0 and model.joint("j").upper == 2.0
    model = load_urdf(write(EDGE["unicode_and_escaped_names"]))
    assert model.name == "rü" and model.root == 'a&<"b' and model.joints[0].name == "j\n1"


def test_multiline_tags_name_the_line_they_begin_on(write):
    text = (
        '<robot name="r">\n<link name="a"/>\n<link\n  name="b"/>\n<joint\n name="j"\n type="hinge">'
    )
    text += '<parent link="a"/><child link="b"/></joint></robot>'
    with pytest.raises(DescriptionError, match=r"joint 'j' \(line 5\) has type 'hinge'"):
        load_urdf(write(text))


# -- generated modules: the same bytes whichever reader read the description -------------
URDF_SPECS = sorted(
    path.relative_to(REPO).as_posix()
    for pattern in ("robot_specs/*.toml", "example_project/robot_specs/*.toml")
    for path in REPO.glob(pattern)
    if "urdf =" in path.read_text(encoding="utf-8")
)


def test_urdf_specs_are_found():
    assert {"robot_specs/ur5.toml", "robot_specs/panda.toml"} <= set(URDF_SPECS)
    assert "example_project/robot_specs/ur5_like.toml" in URDF_SPECS


@pytest.mark.parametrize(
    "relative",
    [r if r == "robot_specs/panda.toml" else pytest.param(r, marks=pytest.mark.seeds)
     for r in URDF_SPECS],
)  # fmt: skip
def test_generated_module_is_the_same_with_yourdfpy(relative, monkeypatch):
    path = REPO / relative
    root = REPO / "example_project" if relative.startswith("example_project/") else REPO
    ours = generate_one(load_spec_file(path, root=root)).text
    monkeypatch.setattr(urdf_module, "load_urdf", load_urdf_yourdfpy)
    theirs = generate_one(load_spec_file(path, root=root)).text
    assert ours == theirs


def _generate_both(folder: Path, text: str, base: str, tip: str, monkeypatch) -> tuple[str, str]:
    (folder / "r.urdf").write_text(text, encoding="utf-8")
    spec = folder / "r.toml"
    spec.write_text(f'urdf = "r.urdf"\nbase = "{base}"\ntip = "{tip}"\n', encoding="utf-8")
    ours = generate_one(load_spec_file(spec)).text
    with monkeypatch.context() as patch:
        patch.setattr(urdf_module, "load_urdf", load_urdf_yourdfpy)
        theirs = generate_one(load_spec_file(spec)).text
    return ours, theirs


@pytest.mark.parametrize(
    "seed", [1, *(pytest.param(s, marks=pytest.mark.seeds) for s in (0, 2, 3))]
)
def test_generated_module_of_random_robots_is_the_same_with_yourdfpy(seed, tmp_path, monkeypatch):
    text, base, tip = random_urdf(seed, n_joints=3 + seed, mimic_on_chain=seed % 2 == 1)
    ours, theirs = _generate_both(tmp_path, text, base, tip, monkeypatch)
    assert ours == theirs and "def gravity(" in ours


def test_generated_module_of_the_test_projects_arm_is_the_same_with_yourdfpy(tmp_path, monkeypatch):
    ours, theirs = _generate_both(tmp_path, ARM_URDF, "base", "hand", monkeypatch)
    assert ours == theirs


# -- malformed files: one line naming the file and the link or joint -----------------------
BAD = [
    (
        two_links(f'<axis xyz="0 1"/>{LIMIT}'),
        r"joint 'j' \(line 1\) has axis xyz='0 1'; expected 3",
    ),
    (two_links(f'<axis xyz=""/>{LIMIT}'), r"joint 'j' \(line 1\) has axis xyz=''; expected 3"),
    (
        two_links('<limit upper="1..2"/>'),
        r"joint 'j' \(line 1\) has limit upper='1..2'; expected 1",
    ),
    (two_links('<limit effort="x"/>'), r"joint 'j' \(line 1\) has limit effort='x'"),
    (
        two_links('<mimic joint="j" multiplier="two"/>' + LIMIT),
        r"joint 'j' \(line 1\) has mimic multiplier='two'; expected 1 number",
    ),
    (two_links('<mimic joint="j" offset="1 2"/>' + LIMIT), r"has mimic offset='1 2'"),
    (two_links(LIMIT, jtype=""), r"joint 'j' \(line 1\) has type ''; URDF joint types are"),
    (
        two_links(LIMIT).replace(' type="revolute"', ""),
        r"joint 'j' \(line 1\) has type None; URDF joint types are",
    ),
    (two_links(LIMIT).replace('<child link="b"/>', ""), r"joint 'j' \(line 1\) has no <child"),
    (two_links(LIMIT).replace('<child link="b"/>', "<child/>"), r"has no <child link=...>"),
    (
        two_links(LIMIT, links="<inertial><mass/></inertial>"),
        r"link 'a' \(line 1\) has mass value=None",
    ),
    (
        two_links(LIMIT, links='<inertial><mass value="1"/><origin rpy="0 0"/></inertial>'),
        r"link 'a' \(line 1\) has origin rpy='0 0'; expected 3 numbers",
    ),
    (
        two_links(
            LIMIT,
            links=INERTIA.replace('izz="3"', 'izz="big"').join(
                ['<inertial><mass value="1"/>', "</inertial>"]
            ),
        ),
        r"link 'a' \(line 1\) has inertia izz='big'; expected 1 number",
    ),
    (
        two_links(LIMIT, links='<inertial><mass value="inf"/></inertial>'),
        r"link 'a' has a non-finite",
    ),
    (
        two_links(LIMIT, links='<inertial><origin xyz="0 -inf 0"/><mass value="1"/></inertial>'),
        r"link 'a' \(line 1\) has a non-finite origin xyz='0 -inf 0'",
    ),
    (
        two_links(f'<origin rpy="0 inf 0"/>{LIMIT}'),
        r"joint 'j' \(line 1\) has a non-finite origin rpy='0 inf 0'",
    ),
    (two_links(f'<axis xyz="0 0 -0"/>{LIMIT}'), r"joint 'j' has axis \(0.0, 0.0, -0.0\)"),
    (
        '<robot name="r"><link name="a"/><joint name="a" type="fixed"><parent link="a"/>'
        '<child link="a"/></joint></robot>',
        r"(cycle|two parents|no parent)",
    ),
    (
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed">'
        '<parent link="a"/><child link="b"/></joint><joint name="j" type="fixed">'
        '<parent link="b"/><child link="a"/></joint></robot>',
        r"joint 'j' is defined twice",
    ),
    (
        '<robot name="r"><link name="a"/><x:link name="b"/></robot>',
        r"line 1: XML does not parse: unbound prefix",
    ),
    (
        '<robot name="r"><link name="a"/></robot><robot name="s"/>',
        r"XML does not parse: junk after",
    ),
    (b'<?xml version="1.0" encoding="bogus-8"?><robot name="r"/>', r"XML does not parse"),
    (b'<robot name="r\xff"/>', r"line 1: XML does not parse: not well-formed"),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_malformed_urdf_one_line(text, message, write):
    path = write(text)
    with pytest.raises(DescriptionError, match=message) as info:
        load_urdf(path, source="descriptions/robot.urdf")
    line = str(info.value)
    assert line.startswith("descriptions/robot.urdf: ") and "\n" not in line, line


def test_visual_and_material_errors_do_not_stop_a_model(write):
    """Meshes, materials and geometry are never read: a model needs none of them."""
    text = two_links(
        LIMIT,
        links='<visual><geometry><box size="a b c"/></geometry>'
        '<material name="m"><color rgba="x y z w"/></material></visual>',
    )
    assert load_urdf(write(text)).link("a").mass == 0.0
