"""Specs of xacro robots: [xacro] args, [packages] (spec, inline, hook), paths outside the root."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hatch_kinmodels.describe.xacro import XACRO, XacroOptions
from hatch_kinmodels.errors import SpecError
from hatch_kinmodels.spec import HookConfig, hook_packages, load_hook_config, load_spec_file
from tests.helpers.xacro_files import copy_ur_package

URDF = '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed">'
URDF += '<parent link="a"/><child link="b"/></joint></robot>\n'
SPEC = 'name = "ur"\nurdf = "../vendor/ur/urdf/ur.urdf.xacro"\ntip = "tool0"\n'
XACRO_TABLE = '[xacro]\nargs = { ur_type = "ur5e", name = "ur" }\n'
PACKAGES = '[packages]\nur_style_description = "../vendor/ur"\n'


@pytest.fixture
def project(tmp_path: Path) -> Path:
    copy_ur_package(tmp_path / "vendor" / "ur")
    (tmp_path / "descriptions").mkdir()
    (tmp_path / "descriptions" / "arm.urdf").write_text(URDF)
    (tmp_path / "robot_specs").mkdir()
    return tmp_path


def spec(project: Path, text: str, **options):
    path = project / "robot_specs" / "ur.toml"
    path.write_text(text)
    return load_spec_file(path, root=project, **options)


def test_a_xacro_spec(project):
    robot = spec(project, SPEC + XACRO_TABLE + PACKAGES)
    assert robot.format is XACRO and robot.source.format == "xacro"
    assert robot.source.options == XacroOptions(
        args=(("name", "ur"), ("ur_type", "ur5e")),
        packages=(("ur_style_description", "vendor/ur"),),
    )
    canonical = robot.canonical()
    assert canonical["urdf"] == "vendor/ur/urdf/ur.urdf.xacro"
    assert canonical["xacro"] == {"args": {"name": "ur", "ur_type": "ur5e"}}
    assert canonical["packages"] == {"ur_style_description": "vendor/ur"}
    assert str(project) not in repr(canonical)


def test_argument_values_become_xacro_text(project):
    table = (
        '[xacro]\nargs = { name = "ur", ur_type = "ur5e", a = 3, b = 0.1, c = true, d = false }\n'
    )
    with pytest.warns(match=r"a, b, c, d given but never read"):
        robot = spec(project, SPEC + table + PACKAGES)
        robot.canonical()
    assert dict(robot.source.options.args) == {
        "name": "ur",
        "ur_type": "ur5e",
        "a": "3",
        "b": "0.1",
        "c": "true",
        "d": "false",
    }


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "[xacro]\nargz = {}\n",
            "unknown key `xacro.argz` in robot_specs/ur.toml; did you mean `xacro.args`?",
        ),
        ("xacro = 3\n", "option `xacro` in robot_specs/ur.toml must be a table, not an integer"),
        (
            "[xacro]\nargs = { name = [1] }\n",
            "option `xacro.args.name` in robot_specs/ur.toml must be a string, number or "
            "boolean, not an array",
        ),
        (
            '[xacro]\nargs = { "a b" = "1" }\n',
            "option `xacro.args.a b` in robot_specs/ur.toml: 'a b' is not an argument name",
        ),
        (
            "[xacro]\nargs = { x = nan }\n",
            "option `xacro.args.x` in robot_specs/ur.toml must be a finite number, not nan",
        ),
        (
            '[packages]\n"a/b" = "x"\n',
            "option `packages.a/b` in robot_specs/ur.toml: 'a/b' is not a ROS package name",
        ),
        (
            "[packages]\nx = 1\n",
            "option `packages.x` in robot_specs/ur.toml must be a string, not an integer",
        ),
        (
            '[packages]\nx = "../.."\n',
            "option `packages.x` in robot_specs/ur.toml = '../..' points outside the project "
            "root; keep the package folder inside the project: the build hook ships",
        ),
    ],
)
def test_option_errors_are_one_line(project, text, message):
    with pytest.raises(SpecError) as info:
        spec(project, SPEC + text)
    assert str(info.value).startswith(message), str(info.value)


@pytest.mark.parametrize("table", [XACRO_TABLE, PACKAGES])
def test_xacro_options_only_for_xacro_files(project, table):
    text = 'name = "arm"\nurdf = "../descriptions/arm.urdf"\ntip = "b"\n' + table
    key = "xacro" if "xacro" in table else "packages"
    with pytest.raises(
        SpecError,
        match=re.escape(f"option `{key}` in robot_specs/ur.toml applies only to ")
        + r".*xacro.*; `urdf` here is '../descriptions/arm.urdf'$",
    ):
        spec(project, text)


def test_packages_of_the_hook_table_spec_and_command_line(project):
    (project / "other").mkdir()
    config = {
        "output": "p/models",
        "packages": {"ur_style_description": "other", "unused": "nowhere"},
    }
    (project / "robot_specs" / "ur.toml").write_text(SPEC + XACRO_TABLE + PACKAGES)
    hook = load_hook_config(config, project)
    assert hook.packages == (("unused", "nowhere"), ("ur_style_description", "other"))
    robot = hook.robots[0]
    assert dict(robot.source.options.packages)["ur_style_description"] == "vendor/ur"  # the spec's
    overridden = spec(
        project, SPEC + XACRO_TABLE + PACKAGES, package_overrides=(("ur_style_description", "x"),)
    )
    assert dict(overridden.source.options.packages)["ur_style_description"] == "x"
    inline = {
        "name": "inline",
        "urdf": "vendor/ur/urdf/ur.urdf.xacro",
        "tip": "tool0",
        "xacro": {"args": {"name": "i"}},
    }
    (project / "robot_specs" / "ur.toml").unlink()
    config = {**config, "packages": {"ur_style_description": "vendor/ur"}, "robots": [inline]}
    (robot,) = load_hook_config(config, project).robots
    assert robot.canonical()["packages"] == {"ur_style_description": "vendor/ur"}  # used only


def test_hook_packages_must_stay_inside_the_root(project):
    with pytest.raises(
        SpecError,
        match=re.escape(
            "pyproject.toml: option `packages.x` of build hook `kinmodels` = '../x' points "
            "outside the project root; keep the package folder inside the project: "
        ),
    ):
        hook_packages({"packages": {"x": "../x"}}, project)
    with pytest.raises(SpecError, match=r"`packages.x` of build hook `kinmodels` is the absolute"):
        hook_packages({"packages": {"x": str(project)}}, project)


def test_requirements_add_xacro_only_for_a_xacro_robot(project):
    (project / "robot_specs" / "ur.toml").write_text(SPEC + XACRO_TABLE + PACKAGES)
    with_xacro = load_hook_config({"output": "p"}, project)
    assert any(r.startswith("xacro>=2.1") for r in with_xacro.requirements)
    assert "PyYAML>=5.1" in with_xacro.requirements
    plain = {"name": "arm", "urdf": "descriptions/arm.urdf", "tip": "b"}
    config = {"output": "p", "specs": [], "robots": [plain]}
    assert not any("xacro" in r for r in load_hook_config(config, project).requirements)
    assert isinstance(with_xacro, HookConfig)


# -- outside the root: the hook refuses and says what to do, the command line reads ----------


def test_the_hook_refuses_outside_files_saying_what_to_do(project, tmp_path_factory):
    elsewhere = copy_ur_package(tmp_path_factory.mktemp("elsewhere") / "ur")
    absolute = f'name = "ur"\nurdf = "{elsewhere / "urdf/ur.urdf.xacro"}"\ntip = "tool0"\n'
    with pytest.raises(SpecError) as info:
        spec(project, absolute)
    message = str(info.value)
    assert message.startswith("option `urdf` in robot_specs/ur.toml is the absolute path ")
    assert "copy the file (or the ROS package it belongs to" in message
    assert "`hatch-kinmodels generate` and `check` read files anywhere" in message


def test_the_command_line_reads_outside_files(project, tmp_path_factory):
    elsewhere = copy_ur_package(tmp_path_factory.mktemp("elsewhere") / "ur")
    text = f'name = "ur"\nurdf = "{elsewhere / "urdf/ur.urdf.xacro"}"\ntip = "tool0"\n'
    text += XACRO_TABLE + f'[packages]\nur_style_description = "{elsewhere}"\n'
    robot = spec(project, text, inside_root=False)
    assert robot.source.path.startswith("../") and robot.source.shown == str(
        elsewhere / "urdf/ur.urdf.xacro"
    )
    assert robot.canonical()["packages"]["ur_style_description"].startswith("../")


def test_readme_xacro_example_is_the_robot_spec():
    """The README's xacro spec stands, line by line, in robot_specs/ur5e.toml."""
    from tests.helpers import REPO

    readme = (REPO / "README.md").read_text(encoding="utf-8")
    section = readme.split("## xacro descriptions and ROS packages", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```toml\n(.*?)```", section, re.S)
    spec_text = (REPO / "robot_specs" / "ur5e.toml").read_text(encoding="utf-8")
    for line in block.splitlines():
        assert line in spec_text.splitlines(), line
