"""The command line with xacro: descriptions anywhere (absolute paths, other folders), the
first time; --package and --arg; the same bytes as the build; one error line each."""

from __future__ import annotations

import pytest

from hatch_kinmodels.cli import main
from hatch_kinmodels.pipeline.generate import generate_all
from hatch_kinmodels.spec import load_hook_config
from tests.helpers.robots import import_source
from tests.helpers.xacro_files import (
    UR_PACKAGE,
    VENDOR_DATA,
    VENDORS,
    assert_matches_pinocchio,
    vendor_packages,
    write_xacro_project,
    xacro_command,
)

KR16 = next(v for v in VENDORS if v.name == "kr16_2")


@pytest.fixture(autouse=True)
def no_ros(monkeypatch, tmp_path):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DIR", str(tmp_path / "cache"))


def cli(capsys, *args: str) -> tuple[int, str, str]:
    status = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return status, out, err


def error_line(err: str) -> str:
    (line,) = [x for x in err.splitlines() if x.startswith("error: ")]
    return line


def test_generate_a_spec_naming_a_description_by_absolute_path(tmp_path, capsys):
    """A vendor description installed elsewhere, named by absolute paths: works first time."""
    data = VENDOR_DATA
    project = tmp_path / "proj"
    (project / "specs").mkdir(parents=True)
    (project / "pyproject.toml").write_text("[project]\nname = 'p'\n")
    folders = vendor_packages(KR16, data)
    packages = "".join(f'{name} = "{folder}"\n' for name, folder in folders.items())
    spec = project / "specs" / "kr16.toml"
    spec.write_text(
        f'name = "kr16"\nurdf = "{data / KR16.main}"\ntip = "tool0"\n[packages]\n{packages}'
    )
    status, out, err = cli(capsys, "generate", spec, "--output", tmp_path / "out")
    assert status == 0, err
    assert out.splitlines() == [f"wrote {tmp_path / 'out' / 'kr16.py'}"]
    module = import_source((tmp_path / "out" / "kr16.py").read_text(), tmp_path / "m.py", "xc1")
    expanded = xacro_command(data / KR16.main, tmp_path, packages=folders)
    assert assert_matches_pinocchio(module, expanded, tmp_path) < 1e-12
    names = [name for name, _ in module.SOURCES]
    assert len(names) == 2 and all(n.startswith("../") for n in names)
    assert str(tmp_path) not in (tmp_path / "out" / "kr16.py").read_text()


def test_generate_with_package_options(tmp_path, capsys):
    data = VENDOR_DATA
    spec = tmp_path / "kr16.toml"
    spec.write_text(f'name = "kr16"\nurdf = "{data / KR16.main}"\ntip = "tool0"\n')
    status, _, err = cli(capsys, "generate", spec, "-o", tmp_path / "out")
    assert status == 1
    assert error_line(err).startswith(
        f"error: kr16.toml: robot 'kr16': {data / KR16.main}: $(find kuka_kr16_support): ROS "
        "package 'kuka_kr16_support' is not known; map it to its folder"
    )
    assert not (tmp_path / "out").exists()
    options = [f"--package={n}={f}" for n, f in vendor_packages(KR16, data).items()]
    status, _, err = cli(capsys, "generate", spec, "-o", tmp_path / "out", *options)
    assert status == 0, err
    status, _, err = cli(capsys, "generate", spec, "-o", tmp_path / "out", "--package", "x")
    assert status == 1 and "--package 'x': give NAME=DIR" in error_line(err)


def test_generate_resolves_packages_as_the_build_does(tmp_path, capsys):
    """The project's hook-level packages apply; the module is the build's, byte for byte."""
    project = write_xacro_project(tmp_path / "proj")
    status, _, err = cli(capsys, "generate", project / "robot_specs/ur5e.toml", "-o", tmp_path)
    assert status == 0, err
    config = {"output": "x", "packages": {"ur_style_description": "vendor/ur_style_description"}}
    (built,) = generate_all(load_hook_config(config, project).robots)
    assert (tmp_path / "ur5e.py").read_text() == built.text


def test_check_accepts_outside_files_and_warns_for_the_build(tmp_path, capsys):
    project = write_xacro_project(tmp_path / "proj")
    spec = project / "robot_specs" / "ur5e.toml"
    spec.write_text(spec.read_text().replace("../vendor/ur_style_description", str(UR_PACKAGE)))
    pyproject = project / "pyproject.toml"
    pyproject.write_text(
        pyproject.read_text().replace('"vendor/ur_style_description"', '"../../elsewhere"')
    )
    package = f"ur_style_description={UR_PACKAGE}"
    status, _, err = cli(capsys, "check", project, "--package", package)
    assert status == 1  # the hook table's own packages must stay inside the root
    assert "`packages.ur_style_description` of build hook `kinmodels` = '../../elsewhere'" in err
    pyproject.write_text(pyproject.read_text().replace('"../../elsewhere"', '"vendor"'))
    status, out, err = cli(capsys, "check", project, "--package", package)
    assert status == 0, err
    assert out.splitlines()[-1] == "1 robot(s) ok, 0 generated module(s) up to date"
    (warning,) = [x for x in err.splitlines() if x.startswith("warning: ")]
    assert warning.startswith("warning: robot_specs/ur5e.toml: ")
    assert "which lies outside the project root" in warning
    assert warning.endswith("the build hook refuses this robot")


def test_show_and_tree_read_xacro_files(tmp_path, capsys, monkeypatch):
    main_file = UR_PACKAGE / "urdf" / "ur.urdf.xacro"
    package = f"ur_style_description={UR_PACKAGE}"
    status, out, err = cli(capsys, "show", main_file, "--package", package, "--arg", "name=x")
    assert status == 0, err
    assert out.splitlines()[1].split() == [
        "0",
        "revolute",
        "shoulder_pan_joint",
        "base_link",
        "shoulder_link",
    ]
    options = ["--package", package, "--arg", "name=x", "--start", "wrist_3_link"]
    status, out, _ = cli(capsys, "tree", main_file, *options)
    assert out.splitlines() == ["wrist_3_link", "`-- flange (fixed) -> tool0"]
    status, _, err = cli(capsys, "show", main_file, "--package", package)
    assert status == 1
    assert "xacro argument 'name' is not set" in error_line(err)
    assert "--arg name=VALUE" in error_line(err)
    urdf = tmp_path / "a.urdf"
    urdf.write_text('<robot name="a"><link name="l"/></robot>')
    status, _, err = cli(capsys, "show", urdf, "--arg", "a=1")
    assert status == 1 and error_line(err).endswith("--arg and --package apply to xacro files only")
