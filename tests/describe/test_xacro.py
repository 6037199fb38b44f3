"""xacro descriptions: inputs from what xacro read, fresh state per expansion, ROS packages,
hostile expressions and files, and one error line naming the file (and the argument)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from hatch_kinmodels.describe import format_for_path, format_of_file, get_format
from hatch_kinmodels.describe import xacro as xacro_module
from hatch_kinmodels.describe.base import Description
from hatch_kinmodels.describe.packages import find_in_environment
from hatch_kinmodels.describe.xacro import XACRO, XacroOptions, expand
from hatch_kinmodels.errors import DescriptionError, KinModelsWarning
from tests.helpers.xacro_files import copy_ur_package

HEAD = '<?xml version="1.0"?>\n<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
TAIL = "</robot>\n"
ARM = """  <link name="base"/><link name="l1">
    <inertial><mass value="1.0"/><origin xyz="0.1 0 0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 ${height}"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
"""


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def describe(root: Path, path: str, args: dict | None = None, packages=()) -> Description:
    options = XacroOptions(args=tuple(sorted((args or {}).items())), packages=tuple(packages))
    return Description("xacro", path, root, options=options)


def ur(tmp_path: Path, ur_type: str = "ur5e", name: str = "ur") -> Description:
    """The UR-style package copied into ``tmp_path/pkg`` (the project root is tmp_path)."""
    if not (tmp_path / "pkg").exists():
        copy_ur_package(tmp_path / "pkg")
    return describe(
        tmp_path,
        "pkg/urdf/ur.urdf.xacro",
        {"name": name, "ur_type": ur_type},
        (("ur_style_description", "pkg"),),
    )


def joint_z(model, joint: str) -> float:
    return model.joint(joint).origin[2][3]


# -- registry -------------------------------------------------------------------------------


def test_a_urdf_path_ending_in_xacro_is_xacro(tmp_path):
    assert format_for_path("urdf", "a/arm.urdf.xacro") is XACRO
    assert format_for_path("urdf", "a/arm.XACRO") is XACRO
    assert format_for_path("urdf", "a/arm.urdf") is get_format("urdf")
    assert format_for_path("mjcf", "a/arm.xacro") is get_format("mjcf")
    assert get_format("xacro") is XACRO and XACRO.key == "urdf"
    loose = write(tmp_path / "arm.xml", HEAD + '<link name="a"/>' + TAIL)
    assert format_of_file(loose, "arm.xml") is XACRO  # a <robot> with the xacro namespace
    plain = write(tmp_path / "plain.xml", '<robot name="p"><link name="a"/></robot>')
    assert format_of_file(plain, "plain.xml") is get_format("urdf")


def test_requirements_name_xacro():
    assert any(r.startswith("xacro>=2.1") for r in XACRO.requirements)
    assert not any("xacro" in r for r in get_format("urdf").requirements)


# -- inputs: what xacro opened --------------------------------------------------------------


def test_inputs_are_what_xacro_read_for_the_arguments_given(tmp_path):
    five, ten = expand(ur(tmp_path, "ur5e")), expand(ur(tmp_path, "ur10e"))
    names = {p.relative_to(tmp_path).as_posix() for p, _ in five.inputs}
    assert names == {
        "pkg/urdf/ur.urdf.xacro",
        "pkg/urdf/ur_macro.xacro",
        "pkg/urdf/inc/ur_common.xacro",
        "pkg/config/ur5e/default_kinematics.yaml",
        "pkg/config/ur5e/physical_parameters.yaml",
        "pkg/config/ur5e/joint_limits.yaml",
    }
    assert five.inputs[0][0] == tmp_path / "pkg/urdf/ur.urdf.xacro"  # the main file first
    assert {p.name for p, _ in ten.inputs} == {p.name for p, _ in five.inputs}
    assert all("ur10e" in str(p) for p, _ in ten.inputs if p.suffix == ".yaml")
    assert five.packages == (("ur_style_description", tmp_path / "pkg"),)
    # the banner holds the absolute path; the inputs are hashed, the text is not
    assert str(tmp_path).encode() not in five.document


def test_yaml_tags_and_computed_paths(tmp_path):
    model = XACRO.load(ur(tmp_path, "ur10e"))
    assert joint_z(model, "shoulder_pan_joint") == 0.1807
    assert model.joint("shoulder_pan_joint").upper == pytest.approx(2 * 3.141592653589793)
    assert model.joint("shoulder_lift_joint").origin[1][1] == pytest.approx(0.0, abs=1e-15)


def test_canonical_has_arguments_and_packages_relative_to_the_root(tmp_path):
    canonical = XACRO.canonical(ur(tmp_path, "ur5e", "arm"))
    assert canonical == {
        "urdf": "pkg/urdf/ur.urdf.xacro",
        "xacro": {"args": {"name": "arm", "ur_type": "ur5e"}},
        "packages": {"ur_style_description": "pkg"},
    }
    assert str(tmp_path) not in repr(canonical)


def test_editing_any_file_read_changes_the_expansion(tmp_path):
    description = ur(tmp_path)
    first = XACRO.load(description)
    assert expand(description) is expand(description)  # reused while nothing changed
    kinematics = tmp_path / "pkg/config/ur5e/default_kinematics.yaml"
    kinematics.write_text(kinematics.read_text().replace("d: 0.1625", "d: 0.2"))
    second = XACRO.load(description)
    assert joint_z(first, "shoulder_pan_joint") == 0.1625
    assert joint_z(second, "shoulder_pan_joint") == 0.2
    common = tmp_path / "pkg/urdf/inc/ur_common.xacro"
    common.write_text(common.read_text().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 -1"/>'))
    assert XACRO.load(description).joint("elbow_joint").axis == (0.0, 0.0, -1.0)


def test_two_robots_in_one_process_share_no_state(tmp_path):
    """Alternating expansions give what fresh ones give; xacro's module state is left as found;
    an expression that changes xacro's symbol table changes nothing for the next robot."""
    import xacro

    before = (list(xacro.all_includes), dict(xacro.substitution_args_context))
    five = XACRO.load(ur(tmp_path, "ur5e"))
    ten = XACRO.load(ur(tmp_path, "ur10e"))
    xacro_module._MEMO.clear()
    assert XACRO.load(ur(tmp_path, "ur10e")) == ten
    assert XACRO.load(ur(tmp_path, "ur5e")) == five
    assert (list(xacro.all_includes), dict(xacro.substitution_args_context)) == before
    spoil = write(
        tmp_path / "spoil.xacro",
        HEAD
        + "  <link name=\"${math.update(pi=3) or python.update(float=len) or 'a'}\"/>\n"
        + TAIL,
    )
    XACRO.load(describe(tmp_path, spoil.name))
    pi = write(tmp_path / "pi.xacro", HEAD + '  <link name="${pi}"/>\n' + TAIL)
    assert [link.name for link in XACRO.load(describe(tmp_path, pi.name)).links] == [
        "3.141592653589793"
    ]


def test_arguments_reach_the_description(tmp_path):
    main = write(
        tmp_path / "a.xacro",
        HEAD + '  <xacro:arg name="h" default="0.5"/>\n'
        '  <xacro:property name="height" value="$(arg h)"/>\n' + ARM + TAIL,
    )
    assert joint_z(XACRO.load(describe(tmp_path, main.name)), "j1") == 0.5
    assert joint_z(XACRO.load(describe(tmp_path, main.name, {"h": "0.25"})), "j1") == 0.25


def test_an_argument_never_read_is_a_warning(tmp_path):
    body = '<xacro:property name="height" value="1"/><xacro:arg name="h" default="1"/>\n'
    main = write(tmp_path / "a.xacro", HEAD + body + ARM + TAIL)
    with pytest.warns(KinModelsWarning, match=r"xacro argument\(s\) hh given but never read .*: h"):
        XACRO.load(describe(tmp_path, main.name, {"hh": "2"}))


def test_xacro_warnings_become_kinmodels_warnings(tmp_path):
    body = '<xacro:property name="height" value="1"/><xacro:property name="pi" value="3"/>\n'
    main = write(tmp_path / "a.xacro", HEAD + body + ARM + TAIL)
    with pytest.warns(KinModelsWarning, match=r"^a.xacro: xacro: redefining global symbol: pi$"):
        XACRO.load(describe(tmp_path, main.name))


# -- ROS packages -----------------------------------------------------------------------------


def test_ros_package_path_is_crawled_as_rospack_does(tmp_path, monkeypatch):
    src = tmp_path / "ws" / "src"
    write(src / "group" / "arm_folder" / "package.xml", "<package><name>arm_pkg</name></package>")
    write(
        src / "group" / "arm_folder" / "nested" / "package.xml", "<package><name>x</name></package>"
    )
    write(src / "ignored" / "CATKIN_IGNORE", "")
    write(src / "ignored" / "x" / "package.xml", "<package><name>hidden</name></package>")
    monkeypatch.setenv("ROS_PACKAGE_PATH", os.pathsep.join([str(tmp_path / "none"), str(src)]))
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    assert find_in_environment("arm_pkg") == src / "group" / "arm_folder"
    assert find_in_environment("arm_folder") is None  # named by its package.xml
    assert find_in_environment("x") is None  # not below another package
    assert find_in_environment("hidden") is None


def test_ament_prefix_path(tmp_path, monkeypatch):
    prefix = tmp_path / "install"
    write(prefix / "share" / "ament_index" / "resource_index" / "packages" / "arm_pkg", "")
    (prefix / "share" / "arm_pkg").mkdir(parents=True)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert find_in_environment("arm_pkg") == prefix / "share" / "arm_pkg"
    assert find_in_environment("other") is None


def test_mapping_wins_over_the_environment(tmp_path, monkeypatch):
    copy_ur_package(tmp_path / "pkg")
    elsewhere = copy_ur_package(tmp_path / "env" / "ur_style_description")
    kinematics = elsewhere / "config/ur5e/default_kinematics.yaml"
    kinematics.write_text(kinematics.read_text().replace("d: 0.1625", "d: 0.3"))
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "env"))
    found = describe(tmp_path, "pkg/urdf/ur.urdf.xacro", {"name": "a"})
    assert joint_z(XACRO.load(found), "shoulder_pan_joint") == 0.3
    assert XACRO.canonical(found)["packages"] == {
        "ur_style_description": "env/ur_style_description"
    }
    assert joint_z(XACRO.load(ur(tmp_path)), "shoulder_pan_joint") == 0.1625


def test_unknown_package_is_one_line_naming_it(tmp_path, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    copy_ur_package(tmp_path / "pkg")
    with pytest.raises(DescriptionError) as info:
        XACRO.load(describe(tmp_path, "pkg/urdf/ur.urdf.xacro", {"name": "a"}))
    message = str(info.value)
    assert message.startswith(
        "pkg/urdf/ur.urdf.xacro: $(find ur_style_description): ROS package "
        "'ur_style_description' is not known; map it"
    )
    assert "--package ur_style_description=DIR" in message and "\n" not in message


# -- errors: one line naming the file --------------------------------------------------------


def test_unset_argument_is_named(tmp_path):
    """<robot name="$(arg name)"> is read before the <xacro:arg> that declares a default."""
    copy_ur_package(tmp_path / "pkg")
    packages = (("ur_style_description", "pkg"),)
    description = describe(tmp_path, "pkg/urdf/ur.urdf.xacro", {"ur_type": "ur5e"}, packages)
    with pytest.raises(DescriptionError) as info:
        XACRO.load(description)
    assert str(info.value).startswith(
        "pkg/urdf/ur.urdf.xacro: xacro argument 'name' is not set ($(arg name)); give it in "
        "the spec's [xacro] table"
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("${1 +}", r"^main.xacro: xacro: invalid syntax .*when evaluating expression '1 \+'$"),
        ("<xacro:foo/>", r"^main.xacro: xacro: unknown macro name: xacro:foo$"),
        ("${undefined_thing}", r"^main.xacro: xacro: name 'undefined_thing' is not defined"),
        (
            '<xacro:include filename="missing.xacro"/>',
            r"^main.xacro: xacro: file missing.xacro does not exist$",
        ),
        (
            '<xacro:include filename="inc/broken.xacro"/>',
            r"^main.xacro: inc/broken.xacro: line 3: XML does not parse: mismatched tag$",
        ),
        (
            '<xacro:include filename="inc/bad_expr.xacro"/>',
            r"^main.xacro: in inc/bad_expr.xacro: xacro: name 'nope' is not defined",
        ),
        (
            "${xacro.load_yaml('nothere.yaml')}",
            r"^main.xacro: xacro.load_yaml: file nothere.yaml does not exist$",
        ),
        ("${xacro.load_yaml('bad.yaml')}", r"^main.xacro: bad.yaml: YAML does not parse: "),
        ("$(cwd)", r"^main.xacro: \$\(cwd\) is the folder the build runs in"),
        ("$(env HOME)", r"^main.xacro: \$\(env HOME\) / \$\(optenv HOME\) reads an environment"),
        ("$(optenv HOME x)", r"^main.xacro: \$\(env HOME\) / \$\(optenv HOME\) reads an environ"),
        (
            '<xacro:property name="p" value="optenv(\'HOME\')"/><link name="$(eval ${p})"/>',
            r"^main.xacro: \$\(env HOME\) / \$\(optenv HOME\) reads an environment",
        ),
    ],
)
def test_errors_are_one_line_naming_the_file(tmp_path, text, message):
    write(tmp_path / "inc" / "broken.xacro", '<?xml version="1.0"?>\n<robot>\n<link></robot>\n')
    write(tmp_path / "inc" / "bad_expr.xacro", HEAD + '<link name="${nope}"/>' + TAIL)
    write(tmp_path / "bad.yaml", "a: [1, 2\n")
    body = text if text.startswith("<") else f'<link name="{text}"/>'
    main = write(tmp_path / "main.xacro", HEAD + body + "\n" + TAIL)
    with pytest.raises(DescriptionError) as info:
        XACRO.load(describe(tmp_path, main.name))
    assert re.search(message, str(info.value)), str(info.value)
    assert "\n" not in str(info.value)


def test_optional_include_may_be_missing(tmp_path):
    body = '<xacro:include filename="no.xacro" optional="true"/>\n'
    body += '<xacro:property name="height" value="1"/>\n'
    main = write(tmp_path / "main.xacro", HEAD + body + ARM + TAIL)
    assert [p for p, _ in expand(describe(tmp_path, main.name)).inputs] == [main]


# -- hostile input ------------------------------------------------------------------------------

ESCAPES = {
    "eval_open": (
        "<xacro:property name=\"p\" value=\"open('{target}','w').write('x')\"/>"
        '<link name="$(eval ${{p}})"/>'
    ),
    "eval_exec": (
        '<xacro:property name="p" value="exec(\'import os; os.system(&quot;touch {target}'
        '&quot;)\')"/><link name="$(eval ${{p}})"/>'
    ),
    "generator_frames": (
        '<link name="${{[g := (g.gi_frame.f_back.f_back.f_globals for _ in [0]), list(g)]'
        "[1][0]['os'].system('touch {target}')}}\"/>"
    ),
    "vars_of_type": (
        "<link name=\"${{[c for c in python.vars(python.type)['__subclasses__']"
        "(python.type(0).mro()[-1]) if 'Popen' in str(c)][0](['touch', '{target}'])}}\"/>"
    ),
    "dunder": "<link name=\"${{''.__class__.__mro__[1].__subclasses__()}}\"/>",
    "private_attribute": '<link name="${{xacro._x}}"/>',
    "yaml_tag": "<link name=\"${{xacro.load_yaml('{yaml}')}}\"/>",
}


@pytest.mark.parametrize("attack", sorted(ESCAPES))
def test_expressions_cannot_run_python(tmp_path, attack):
    """What xacro 2.1 itself lets through (eval with open/exec, frames, vars()) is refused."""
    target = tmp_path / "pwned"
    yaml = write(
        tmp_path / "evil.yaml",
        f'a: !degrees "[g := (g.gi_frame.f_back.f_globals for _ in [0]), list(g)][1][0]'
        f"['os'].system('touch {target}')\"\n",
    )
    main = write(
        tmp_path / "main.xacro",
        HEAD + ESCAPES[attack].format(target=target, yaml=yaml) + "\n" + TAIL,
    )
    with pytest.raises(DescriptionError) as info:
        XACRO.load(describe(tmp_path, main.name))
    assert not target.exists()
    assert str(info.value).startswith("main.xacro: ") and "\n" not in str(info.value)
    assert "refused" in str(info.value) or "double underscore" in str(info.value)


def test_values_still_compute(tmp_path):
    """Ordinary expressions (math, lists, comprehensions, YAML, $(eval)) still work."""
    write(tmp_path / "v.yaml", "h: !degrees 90\nlist: [1, 2, 3]\n")
    main = write(
        tmp_path / "main.xacro",
        HEAD + '  <xacro:property name="y" value="${xacro.load_yaml(\'v.yaml\')}"/>\n'
        '  <xacro:property name="height" value="${python.sum([x for x in y[\'list\']]) * y.h / pi'
        ' + len(str(1)) + radians(0) + python.max(1, 2) - 3 + float(six) - 6}"/>\n'
        '  <xacro:property name="six" value="$(eval 2 * 3)"/>\n' + ARM + TAIL,
    )
    assert joint_z(XACRO.load(describe(tmp_path, main.name)), "j1") == pytest.approx(3.0)


YAML_BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [{', '.join([f'*{p}'] * 10)}]\n" for p, c in zip("abcdef", "bcdefg", strict=True)
)


@pytest.mark.parametrize(
    ("files", "message"),
    [
        (
            {"inc.xacro": '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY a "b">]>\n<robot/>'},
            r"^main.xacro: inc.xacro: line 2: a DOCTYPE with entity declarations",
        ),
        (
            {"inc.xacro": HEAD + '<xacro:include filename="inc.xacro"/>' + TAIL},
            r"^main.xacro: in inc.xacro: xacro recursed too deep",
        ),
        ({"b.yaml": YAML_BOMB}, r"^main.xacro: b.yaml: YAML expands to more than 1000000 values"),
        ({"c.yaml": "a: &a [1, *a]\n"}, r"^main.xacro: c.yaml: YAML refers to itself"),
    ],
)
def test_hostile_files_are_refused(tmp_path, files, message):
    for name, text in files.items():
        write(tmp_path / name, text)
    include = next(iter(files))
    body = (
        f"<link name=\"${{xacro.load_yaml('{include}')}}\"/>"
        if include.endswith(".yaml")
        else f'<xacro:include filename="{include}"/>'
    )
    main = write(tmp_path / "main.xacro", HEAD + body + "\n" + TAIL)
    with pytest.raises(DescriptionError, match=message):
        XACRO.load(describe(tmp_path, main.name))


@pytest.mark.parametrize("body", ["<link/>", "<link>" + "<a/>" * 20_000 + "</link>"])
def test_exponential_macros_stop(tmp_path, body):
    """Macros that double at each level stop at 10 000 expansions or 500 000 nodes."""
    levels = "".join(
        f'<xacro:macro name="m{i}"><xacro:m{i + 1}/><xacro:m{i + 1}/></xacro:macro>'
        for i in range(30)
    )
    leaf = f'<xacro:macro name="m30">{body}</xacro:macro><xacro:m0/>'
    main = write(tmp_path / "main.xacro", HEAD + levels + leaf + TAIL)
    with pytest.raises(DescriptionError, match=r"^main.xacro: xacro expanded more than 10000"):
        XACRO.load(describe(tmp_path, main.name))


def test_the_expanded_document_passes_the_xml_guard(tmp_path):
    """An expansion is parsed by the URDF loader's guarded parser (no DOCTYPE survives)."""
    body = '<xacro:property name="height" value="1"/>'
    main = write(tmp_path / "main.xacro", HEAD + body + ARM + TAIL)
    document = expand(describe(tmp_path, main.name)).document
    assert document.startswith(b"<?xml") and b"DOCTYPE" not in document
