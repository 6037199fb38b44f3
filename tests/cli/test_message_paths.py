"""Messages and SOURCES name files relative to the project root by path, never by string
prefix: a sibling folder ``proj_other`` of the project ``proj`` is not inside it (it was
once shown as ``._other/x.urdf``), and a root reached through a symlink names its files
from the root as given."""

from __future__ import annotations

from pathlib import Path

import pytest

from hatch_kinmodels.paths import relative_name, relative_names_in
from tests.helpers import require, write
from tests.helpers.cli import RunCli
from tests.helpers.hooks import Aborted, make_hook, run_initialize
from tests.helpers.robots import import_path

URDF = (
    '<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
    '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
    '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
)
BAD_MESH = (
    '<mujoco><asset><mesh name="m" file="broken.stl"/></asset><worldbody><body name="b">'
    '<joint name="j" type="hinge"/><geom type="mesh" mesh="m"/></body></worldbody></mujoco>'
)


@pytest.fixture
def folders(tmp_path: Path) -> tuple[Path, Path]:
    """``proj`` (a project) and ``proj_other`` beside it, sharing its name as a prefix."""
    proj, other = tmp_path / "proj", tmp_path / "proj_other"
    write(proj / "pyproject.toml", '[project]\nname = "p"\nversion = "1"\n')
    write(other / "x.urdf", URDF)
    write(other / "mesh.xml", BAD_MESH)
    write(other / "broken.stl", "not an STL file")
    return proj, other


def test_relative_name_compares_paths_not_strings(tmp_path: Path) -> None:
    root = tmp_path / "proj"
    root.mkdir()
    assert relative_name(root / "a" / "x.urdf", root) == "a/x.urdf"
    assert relative_name(root, root) == "."
    assert relative_name(tmp_path / "proj_other" / "x.urdf", root) is None
    assert relative_name(root / ".." / "proj_other" / "x.urdf", root) is None
    link = tmp_path / "link"
    link.symlink_to(root, target_is_directory=True)
    assert relative_name(root / "a.xml", link) == "a.xml"  # the resolved form of the root
    assert relative_name(link / "a.xml", link) == "a.xml"
    assert relative_name(link / "a.xml", root) == "a.xml"  # through a symlink to the root
    other = tmp_path / "proj_other"
    other.mkdir()
    (tmp_path / "other_link").symlink_to(other, target_is_directory=True)
    assert relative_name(tmp_path / "other_link" / "a.xml", root) is None


def test_relative_names_in_leaves_siblings_alone(tmp_path: Path) -> None:
    root = tmp_path / "proj"
    root.mkdir()
    message = (
        f"file '{root}/d/m.stl', '{tmp_path}/proj_other/x.urdf', {root}/../proj_x/y, in {root}"
    )
    assert relative_names_in(message, root) == (
        f"file 'd/m.stl', '{tmp_path}/proj_other/x.urdf', {root}/../proj_x/y, in ."
    )
    link = tmp_path / "link"
    link.symlink_to(root, target_is_directory=True)
    assert relative_names_in(f"'{root}/d/m.stl' '{link}/e.stl'", link) == "'d/m.stl' 'e.stl'"


def test_cli_names_a_sibling_folder_by_its_path(folders, run_cli: RunCli) -> None:
    proj, other = folders
    write(proj / "robot_specs" / "a.toml", 'urdf = "../../proj_other/x.urdf"\ntip = "nolink"\n')
    line = run_cli("generate", "robot_specs/a.toml", "-o", proj / "out", cwd=proj).error_line()
    assert line == (
        f"error: robot_specs/a.toml: option `tip` of robot 'a': {other / 'x.urdf'}: link "
        "'nolink' is not in the description; links are: a, b"
    )
    assert not (proj / "out").exists()


def test_cli_names_a_sibling_file_mujoco_names(folders, run_cli: RunCli) -> None:
    require("mujoco")
    proj, other = folders
    write(proj / "robot_specs" / "m.toml", 'mjcf = "../../proj_other/mesh.xml"\ntip = "b"\n')
    line = run_cli("generate", "robot_specs/m.toml", "-o", proj / "out", cwd=proj).error_line()
    assert f"error: robot_specs/m.toml: robot 'm': {other / 'mesh.xml'}: MuJoCo " in line
    assert f"'{other / 'broken.stl'}'" in line and "._other" not in line, line


def test_cli_sources_name_a_sibling_file_relative_to_the_root(folders, run_cli: RunCli) -> None:
    proj, _ = folders
    write(proj / "robot_specs" / "a.toml", 'urdf = "../../proj_other/x.urdf"\ntip = "b"\n')
    result = run_cli("generate", "robot_specs/a.toml", "-o", proj / "out", "--no-cache", cwd=proj)
    assert result.status == 0, result.stderr
    module = import_path(proj / "out" / "a.py", "sibling_sources")
    assert [name for name, _ in module.SOURCES] == ["../proj_other/x.urdf"]


def test_cli_through_a_symlinked_root(folders, tmp_path: Path, run_cli: RunCli) -> None:
    require("mujoco")
    proj, _ = folders
    write(proj / "descriptions" / "mesh.xml", BAD_MESH)
    write(proj / "descriptions" / "broken.stl", "not an STL file")
    write(proj / "robot_specs" / "m.toml", 'mjcf = "../descriptions/mesh.xml"\ntip = "b"\n')
    link = tmp_path / "proj_link"  # a symlink whose name starts with the project's
    link.symlink_to(proj, target_is_directory=True)
    for cwd, spec in ((link, "robot_specs/m.toml"), (proj, link / "robot_specs" / "m.toml")):
        line = run_cli("generate", spec, "-o", tmp_path / "out", cwd=cwd).error_line()
        assert line.startswith("error: robot_specs/m.toml: robot 'm': descriptions/mesh.xml: ")
        assert "'descriptions/broken.stl'" in line and str(tmp_path) not in line, line


def test_hook_through_a_symlinked_root(folders, tmp_path: Path) -> None:
    require("mujoco")
    proj, _ = folders
    write(proj / "descriptions" / "mesh.xml", BAD_MESH)
    write(proj / "descriptions" / "broken.stl", "not an STL file")
    link = tmp_path / "proj_link"
    link.symlink_to(proj, target_is_directory=True)
    robot = {"name": "m", "mjcf": "descriptions/mesh.xml", "tip": "b"}
    config = {"output": "p/models", "robots": [robot]}
    hook, app = make_hook(link, config, "wheel")
    with pytest.raises(Aborted):
        run_initialize(hook)
    (line,) = app.aborted
    assert line.startswith("kinmodels: pyproject.toml: robot 'm': descriptions/mesh.xml: ")
    assert "'descriptions/broken.stl'" in line and str(tmp_path) not in line, line

    robot["mjcf"] = "../proj_other/mesh.xml"  # outside: named as written
    hook, app = make_hook(link, config, "wheel")
    with pytest.raises(Aborted):
        run_initialize(hook)
    (line,) = app.aborted
    assert "'../proj_other/mesh.xml' points outside the project root" in line, line


def test_cli_sources_are_the_same_through_a_symlinked_root(
    folders, tmp_path: Path, run_cli: RunCli
) -> None:
    """The root given as a symlink and the spec by its real path (or the other way round)
    name the description from the root, as when both go through the same path."""
    proj, _ = folders
    write(proj / "descriptions" / "x.urdf", URDF)
    write(proj / "robot_specs" / "a.toml", 'urdf = "../descriptions/x.urdf"\ntip = "b"\n')
    link = tmp_path / "proj_link"
    link.symlink_to(proj, target_is_directory=True)
    texts = []
    for k, (spec, root) in enumerate(
        ((proj, proj), (proj, link), (link, proj), (link, link)),
    ):
        out = tmp_path / f"out{k}"
        result = run_cli(
            "generate", spec / "robot_specs" / "a.toml", "--root", root, "-o", out, "--no-cache"
        )
        assert result.status == 0, result.stderr
        module = import_path(out / "a.py", f"through_link_{k}")
        assert [name for name, _ in module.SOURCES] == ["descriptions/x.urdf"], (spec, root)
        texts.append((out / "a.py").read_bytes())
    assert len(set(texts)) == 1
