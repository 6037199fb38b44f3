"""The command line on real files, run in this process (``hatch_kinmodels.cli.main``).

Every verb on real descriptions and specs; every error path checked for its exit status,
its one ``error:`` line, what that line names, and that nothing was written. Hostile
input (names that try to break out of string literals, entity bombs) goes through the
same door. Generated numbers are checked against MuJoCo, an independent reference.

The ``run_cli`` fixture (tests/conftest.py) calls ``main(argv)`` in a working folder of
the test's choosing and captures stdout and stderr. Three smoke tests at the end start
real processes: the console script, ``python -m hatch_kinmodels`` failing with status 1,
and a real ``generate`` whose module is imported in a fresh interpreter.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest

from tests.helpers import snapshot, write
from tests.helpers.cli import RunCli
from tests.helpers.random_files import random_mjcf, random_urdf
from tests.helpers.robots import import_path


def toml_string(value: str) -> str:
    """A TOML basic string for ``value`` (JSON escapes are valid TOML escapes)."""
    return json.dumps(value, ensure_ascii=False)


PYPROJECT = """\
[build-system]
requires = ["hatchling", "hatch-kinmodels"]
build-backend = "hatchling.build"

[project]
name = "demo"
version = "0.1.0"

[tool.hatch.build.hooks.kinmodels]
output = "demo/models"
"""


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """A project: pyproject.toml with the hook table, a spec, a random 3-joint URDF arm."""
    root = tmp_path / "proj"
    text, base, tip = random_urdf(11, n_joints=3)
    write(root / "descriptions" / "arm.urdf", text)
    write(
        root / "robot_specs" / "arm.toml",
        f'urdf = "../descriptions/arm.urdf"\nbase = "{base}"\ntip = "{tip}"\n'
        'models = ["kinematics"]\n',
    )
    write(root / "pyproject.toml", PYPROJECT)
    return root


# -- version and help ------------------------------------------------------------------


def test_version(tmp_path: Path, run_cli: RunCli) -> None:
    from hatch_kinmodels import __version__

    result = run_cli("--version", cwd=tmp_path)
    assert result.status == 0
    assert result.stdout.strip() == f"hatch-kinmodels {__version__}"


def test_help_lists_every_verb(tmp_path: Path, run_cli: RunCli) -> None:
    result = run_cli("--help", cwd=tmp_path)
    assert result.status == 0
    for verb in ("show", "tree", "generate", "check", "help"):
        assert f"\n    {verb} " in result.stdout
    assert run_cli(cwd=tmp_path).stdout == result.stdout  # no verb: the same help


@pytest.mark.parametrize(
    ("verb", "option"),
    [("show", "PATH"), ("tree", "--max-depth"), ("generate", "--output"), ("check", "PROJECT_DIR")],
)
def test_help_verb(verb: str, option: str, tmp_path: Path, run_cli: RunCli) -> None:
    result = run_cli("help", verb, cwd=tmp_path)
    assert result.status == 0, result.stderr
    assert result.stdout.startswith(f"usage: hatch-kinmodels {verb}")
    assert option in result.stdout
    assert run_cli(verb, "--help", cwd=tmp_path).stdout == result.stdout


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["help", "bogus"], "'bogus'"),
        (["bogus"], "'bogus'"),
        (["generate", "x.toml"], "--output"),
        (["tree", "x.urdf", "--max-depth", "-1"], "--max-depth"),
        (["generate", "x.toml", "-o", "out", "--jobs", "0"], "--jobs"),
        (["show"], "PATH"),
    ],
)
def test_usage_errors(args: list[str], named: str, tmp_path: Path, run_cli: RunCli) -> None:
    line = run_cli(*args, cwd=tmp_path).error_line()
    assert named in line
    assert snapshot(tmp_path) == {}


# -- show and tree ---------------------------------------------------------------------


def test_show_urdf(tmp_path: Path, run_cli: RunCli) -> None:
    text, _, _ = random_urdf(3, n_joints=4)
    write(tmp_path / "robot.urdf", text)
    result = run_cli("show", "robot.urdf", cwd=tmp_path)
    assert result.status == 0, result.stderr
    for name in ("j1", "j2", "j3", "j4", "tip_fixed", "finger_b_joint"):
        assert name in result.stdout
    # the same file named .xml is recognised by its <robot> root element
    write(tmp_path / "robot.xml", text)
    again = run_cli("show", "robot.xml", cwd=tmp_path)
    assert again.status == 0, again.stderr
    assert again.stdout.replace("robot.xml", "robot.urdf") == result.stdout


def test_show_mjcf(tmp_path: Path, run_cli: RunCli) -> None:
    import mujoco

    text, _, _ = random_mjcf(5, n_bodies=4)
    path = write(tmp_path / "model.xml", text)
    model = mujoco.MjModel.from_xml_path(str(path))
    result = run_cli("show", "model.xml", cwd=tmp_path)
    assert result.status == 0, result.stderr
    names = [model.joint(i).name for i in range(model.njnt)]
    assert names
    for name in names:
        if name:
            assert name in result.stdout


def test_show_a_floating_spec_gives_the_base_q0_to_q6(run_cli: RunCli) -> None:
    example = Path(__file__).resolve().parents[2] / "example_project"
    result = run_cli("show", "robot_specs/quadruped.toml", cwd=example)
    assert result.status == 0, result.stderr
    rows = {line.split()[2]: line.split()[5:] for line in result.lines[1:]}
    assert rows["root"] == ["q0-q6", "(floating", "base)"]
    assert rows["fl_abduction"] == ["q7"] and rows["hr_knee"] == ["q18"]


def test_tree_start_and_depth(tmp_path: Path, run_cli: RunCli) -> None:
    text, _, _ = random_urdf(4, n_joints=5, branches=0)
    write(tmp_path / "robot.urdf", text)
    full = run_cli("tree", "robot.urdf", cwd=tmp_path)
    assert full.status == 0, full.stderr
    for link in ("root", "base", "link1", "link5", "tip", "finger_a"):
        assert link in full.stdout
    sub = run_cli("tree", "robot.urdf", "--start", "link3", cwd=tmp_path)
    assert sub.status == 0, sub.stderr
    assert "link3" in sub.stdout and "link4" in sub.stdout and "finger_b" in sub.stdout
    assert "link2" not in sub.stdout and "root" not in sub.stdout
    shallow = run_cli("tree", "robot.urdf", "--max-depth", "1", cwd=tmp_path)
    assert shallow.status == 0, shallow.stderr
    assert "base" in shallow.stdout and "link5" not in shallow.stdout
    assert len(shallow.stdout.splitlines()) < len(full.stdout.splitlines())


@pytest.mark.parametrize(
    ("name", "content", "named"),
    [
        ("missing.urdf", None, "missing.urdf"),
        ("broken.urdf", "<robot name='x'><link name='a'></robot>", "broken.urdf: line 1"),
        ("other.xml", "<svg/>", "<svg>"),
        ("not_xml.xml", "just text", "not_xml.xml"),
        (
            "bad_axis.urdf",
            "<robot name='x'><link name='a'/><link name='b'/><joint name='j' type='revolute'>"
            "<parent link='a'/><child link='b'/><axis xyz='0 0 0'/>"
            "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>",
            "'j'",
        ),
    ],
)
def test_show_errors(
    name: str, content: str | None, named: str, tmp_path: Path, run_cli: RunCli
) -> None:
    if content is not None:
        write(tmp_path / name, content)
    before = snapshot(tmp_path)
    line = run_cli("show", name, cwd=tmp_path).error_line()
    assert name in line and named in line
    assert snapshot(tmp_path) == before


NON_UNIT_AXIS = (
    "<robot name='x'><link name='base'/><link name='tip'/>"
    "<joint name='stretched' type='revolute'><parent link='base'/><child link='tip'/>"
    "<axis xyz='0 0 2'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>"
)


@pytest.mark.parametrize("verb", ["show", "tree"])
def test_show_and_tree_warn_on_one_line(verb: str, tmp_path: Path, run_cli: RunCli) -> None:
    """A loader's warning is one ``warning:`` line naming the file and the joint."""
    write(tmp_path / "long.urdf", NON_UNIT_AXIS)
    result = run_cli(verb, "long.urdf", cwd=tmp_path)
    assert result.status == 0, result.stderr
    assert "stretched" in result.stdout
    (line,) = result.stderr.splitlines()
    assert line.startswith("warning: long.urdf: joint 'stretched' has a non-unit axis ")


def test_tree_unknown_start(tmp_path: Path, run_cli: RunCli) -> None:
    text, _, _ = random_urdf(4, n_joints=2, branches=0)
    write(tmp_path / "robot.urdf", text)
    line = run_cli("tree", "robot.urdf", "--start", "nolink", cwd=tmp_path).error_line()
    assert "robot.urdf" in line and "'nolink'" in line and "link1" in line  # valid choices


ENTITY_BOMB = """<?xml version="1.0"?>
<!DOCTYPE robot [
 <!ENTITY a "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa">
 <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
 <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
 <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
 <!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
 <!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
 <!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
]>
<robot name="&g;"><link name="a"/></robot>
"""


@pytest.fixture
def no_xml_parser(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any use of lxml's parser fails the test: a refusal must come before parsing."""
    from lxml import etree

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the XML parser saw a file the byte scan should have refused")

    monkeypatch.setattr(etree, "fromstring", refuse)
    monkeypatch.setattr(etree, "parse", refuse)


@pytest.mark.parametrize("verb", ["show", "tree"])
def test_entity_bomb_is_refused_before_any_parser(
    verb: str, tmp_path: Path, run_cli: RunCli, no_xml_parser: None
) -> None:
    write(tmp_path / "bomb.urdf", ENTITY_BOMB)
    line = run_cli(verb, "bomb.urdf", cwd=tmp_path).error_line()
    # "line 2:" is the byte scan's message (the parser's own refusal names no line)
    assert line == (
        "error: bomb.urdf: line 2: a DOCTYPE with entity declarations or an external DTD is "
        "refused (entity expansion and external entities are not allowed in descriptions)"
    )


# -- generate ----------------------------------------------------------------------------


def _mujoco_check(module, urdf: Path, tip: str, rng: np.random.Generator) -> None:
    """The module's pose and Jacobian against MuJoCo's mj_kinematics / mj_jacBody."""
    import mujoco

    model = mujoco.MjModel.from_xml_path(str(urdf))
    data = mujoco.MjData(model)
    body = model.body(tip).id
    for _ in range(3):
        q = rng.uniform(-1.0, 1.0, module.NJ)
        data.qpos[:] = 0.0
        for name, value in zip(module.JOINT_NAMES, q, strict=True):
            data.qpos[model.joint(name).qposadr[0]] = value
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)  # mj_jacBody needs cdof
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacBody(model, data, jacp, jacr, body)
        dofs = [model.joint(name).dofadr[0] for name in module.JOINT_NAMES]
        T, J = module.fk_jacobian(q)
        T_world_base = np.eye(4)  # the random robots' base sits on the root through a fixed joint
        base = model.body(module.BASE).id
        T_world_base[:3, :3] = data.xmat[base].reshape(3, 3)
        T_world_base[:3, 3] = data.xpos[base]
        T_world_tip = T_world_base @ np.asarray(T)
        np.testing.assert_allclose(T_world_tip[:3, 3], data.xpos[body], atol=1e-10)
        np.testing.assert_allclose(T_world_tip[:3, :3], data.xmat[body].reshape(3, 3), atol=1e-10)
        R = T_world_base[:3, :3]
        J_world = np.vstack([R @ np.asarray(J)[:3], R @ np.asarray(J)[3:]])
        np.testing.assert_allclose(J_world, np.vstack([jacp, jacr])[:, dofs], atol=1e-10)


def test_generate_writes_module_that_matches_mujoco(
    project: Path, tmp_path: Path, run_cli: RunCli
) -> None:
    out = tmp_path / "out"
    result = run_cli("generate", "robot_specs/arm.toml", "--output", out, cwd=project)
    assert result.status == 0, result.stderr
    assert sorted(snapshot(out)) == ["arm.py"]
    assert result.stdout == f"wrote {out / 'arm.py'}\n"
    assert "arm: descriptions/arm.urdf" in result.stderr  # the progress line
    module = import_path(out / "arm.py", "gen_arm")
    assert module.NAME == "arm"
    assert tuple(module.JOINT_NAMES) == ("j1", "j2", "j3")
    _mujoco_check(module, project / "descriptions" / "arm.urdf", "tip", np.random.default_rng(0))
    text = (out / "arm.py").read_text(encoding="utf-8")
    assert str(tmp_path) not in text  # no absolute path of this machine


def test_generate_progress_says_generated_then_cached(
    project: Path, tmp_path: Path, run_cli: RunCli, fresh_cache: Path
) -> None:
    first = run_cli("generate", "robot_specs/arm.toml", "-o", tmp_path / "a", cwd=project)
    second = run_cli("generate", "robot_specs/arm.toml", "-o", tmp_path / "b", cwd=project)
    assert first.status == second.status == 0, (first.stderr, second.stderr)
    variables = "; 3 joint variable(s): j1, j2, j3\n"  # the joint variables it chose
    assert re.fullmatch(
        r"arm: descriptions/arm.urdf, [0-9.]+ s" + re.escape(variables), first.stderr
    )
    assert second.stderr == f"arm: descriptions/arm.urdf, cached{variables}"
    assert snapshot(tmp_path / "a") == snapshot(tmp_path / "b") != {}
    no_cache = run_cli(
        "generate", "robot_specs/arm.toml", "-o", tmp_path / "c", "--no-cache", cwd=project
    )
    assert no_cache.status == 0 and "cached" not in no_cache.stderr


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_generate_several_specs(project: Path, tmp_path: Path, run_cli: RunCli, jobs: str) -> None:
    text, base, tip = random_urdf(12, n_joints=2)
    write(project / "descriptions" / "small.urdf", text)
    write(
        project / "robot_specs" / "small.toml",
        f'urdf = "../descriptions/small.urdf"\nbase = "{base}"\ntip = "{tip}"\n',
    )
    out = tmp_path / "out"
    result = run_cli(
        "generate", "robot_specs/arm.toml", "robot_specs/small.toml", "-o", out, "--jobs", jobs,
        cwd=project,
    )  # fmt: skip
    assert result.status == 0, result.stderr
    assert sorted(snapshot(out)) == ["arm.py", "small.py"]
    lines = result.stderr.splitlines()
    assert lines[0] == "generating 2 robot(s): arm, small"
    assert sorted(line.split(":")[0] for line in lines[1:]) == ["arm", "small"]
    assert result.stdout.splitlines() == [f"wrote {out / 'arm.py'}", f"wrote {out / 'small.py'}"]


def test_generate_is_deterministic_across_folders_and_spellings(
    project: Path, tmp_path: Path, run_cli: RunCli
) -> None:
    """Same bytes from another working folder, another spelling of the spec path, no cache."""
    out1, out2 = tmp_path / "out1", tmp_path / "out2"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    first = run_cli("generate", "robot_specs/arm.toml", "-o", out1, cwd=project)
    assert first.status == 0, first.stderr
    spelled = f"{project}/descriptions/../robot_specs/./arm.toml"
    second = run_cli("generate", spelled, "-o", "../out2", "--no-cache", cwd=elsewhere)
    assert second.status == 0, second.stderr
    assert snapshot(out1) == snapshot(out2) != {}


@pytest.mark.parametrize(
    ("spec", "named"),
    [
        ('urdf = "../descriptions/arm.urdf"\ntip = "tip"\nbase = \n', "line 3"),
        ('urdf = "../descriptions/arm.urdf"\ntip = "tip"\nbsae = "base"\n', "`base`"),
        ('urdf = "../descriptions/arm.urdf"\ntip = "nolink"\n', "'nolink'"),
        ('urdf = "../descriptions/arm.urdf"\ntip = 3\n', "`tip`"),
        ('urdf = "../descriptions/gone.urdf"\ntip = "tip"\n', "gone.urdf"),
        ('urdf = "../descriptions/arm.urdf"\nmjcf = "x.xml"\ntip = "tip"\n', "mjcf"),
        ('urdf = "../descriptions/arm.urdf"\ntip = "tip"\nmodels = ["gravty"]\n', "'gravity'"),
        ('urdf = "../descriptions/arm.urdf"\ntip = "tip"\n[tcp]\nxyz = [1, 2]\n', "tcp.xyz"),
        ('name = "class"\nurdf = "../descriptions/arm.urdf"\ntip = "tip"\n', "keyword"),
        ("[dh]\na = [0, 1]\nalpha = [0]\nd = [0, 0]\n", "alpha"),
        ('[dh]\na = [0, 1]\nalpha = [0, 0]\nd = [0, 0]\njoints = "RX"\n', "'X'"),
        ('name = "2arm"\nurdf = "../descriptions/arm.urdf"\ntip = "tip"\n', "identifier"),
        ('urdf = "../descriptions/arm.urdf"\nbase = "link2"\ntip = "link1"\n', "'link1'"),
        ('urdf = "../descriptions/arm.urdf"\ntip = "tip"\n[gravity]\nvector = [0, 0]\n', "vector"),
    ],
)
def test_generate_spec_errors_write_nothing(
    spec: str, named: str, project: Path, tmp_path: Path, run_cli: RunCli
) -> None:
    write(project / "robot_specs" / "bad.toml", spec)
    out = tmp_path / "out"
    write(out / "keep.txt", "untouched")
    before = snapshot(out)
    # a good spec first: it must not be written either
    result = run_cli(
        "generate", "robot_specs/arm.toml", "robot_specs/bad.toml", "-o", out, cwd=project
    )
    line = result.error_line()
    assert "bad.toml" in line and named in line, line
    assert snapshot(out) == before


@pytest.mark.parametrize(
    ("urdf", "named"),
    [
        ("<robot name='x'><link name='a'>", "line"),
        (ENTITY_BOMB, "entit"),
        (
            "<robot name='x'><link name='base'/><link name='tip'/><joint name='j' type='floating'>"
            "<parent link='base'/><child link='tip'/></joint></robot>",
            "'j'",
        ),
        (
            "<robot name='x'><link name='base'/><link name='tip'/><joint name='j' type='revolute'>"
            "<parent link='base'/><child link='tip'/><origin xyz='nan 0 0'/>"
            "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>",
            "'j'",
        ),
        (
            "<robot name='x'><link name='base'><inertial><mass value='-1'/>"
            "<inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link>"
            "<link name='tip'/><joint name='j' type='fixed'><parent link='base'/>"
            "<child link='tip'/></joint></robot>",
            "'base'",
        ),
        (  # two parents
            "<robot name='x'><link name='base'/><link name='mid'/><link name='tip'/>"
            "<joint name='a' type='fixed'><parent link='base'/><child link='tip'/></joint>"
            "<joint name='b' type='fixed'><parent link='mid'/><child link='tip'/></joint>"
            "</robot>",
            "'tip'",
        ),
        (  # a cycle
            "<robot name='x'><link name='base'/><link name='a'/><link name='tip'/>"
            "<joint name='j1' type='fixed'><parent link='base'/><child link='a'/></joint>"
            "<joint name='j2' type='fixed'><parent link='a'/><child link='tip'/></joint>"
            "<joint name='j3' type='fixed'><parent link='tip'/><child link='a'/></joint>"
            "</robot>",
            "'a'",
        ),
        (  # a planar joint on the chain
            "<robot name='x'><link name='base'/><link name='tip'/><joint name='pl' type='planar'>"
            "<parent link='base'/><child link='tip'/><axis xyz='0 0 1'/></joint></robot>",
            "'pl'",
        ),
        (  # a non-finite axis
            "<robot name='x'><link name='base'/><link name='tip'/><joint name='j' type='revolute'>"
            "<parent link='base'/><child link='tip'/><axis xyz='nan 0 1'/>"
            "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>",
            "'j'",
        ),
        (  # mimic joints in a loop
            "<robot name='x'><link name='base'/><link name='a'/><link name='tip'/>"
            "<joint name='m1' type='revolute'><parent link='base'/><child link='a'/>"
            "<mimic joint='m2'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
            "<joint name='m2' type='revolute'><parent link='a'/><child link='tip'/>"
            "<mimic joint='m1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
            "</robot>",
            "loop",
        ),
        (  # a mimic joint that points nowhere
            "<robot name='x'><link name='base'/><link name='tip'/><joint name='j' type='revolute'>"
            "<parent link='base'/><child link='tip'/><mimic joint='ghost'/>"
            "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>",
            "'ghost'",
        ),
    ],
)
def test_generate_description_errors_write_nothing(
    urdf: str, named: str, project: Path, tmp_path: Path, run_cli: RunCli, fresh_cache: Path
) -> None:
    """(A cache of its own: other xdist workers write the session's while this runs.)"""
    write(project / "descriptions" / "bad.urdf", urdf)
    write(project / "robot_specs" / "bad.toml", 'urdf = "../descriptions/bad.urdf"\ntip = "tip"\n')
    out = tmp_path / "out"
    # the good robot and the bad one go to two worker processes; neither is written
    result = run_cli(
        "generate", "robot_specs/arm.toml", "robot_specs/bad.toml", "-o", out, "--jobs", "2",
        cwd=project,
    )  # fmt: skip
    line = result.error_line()
    assert "bad.urdf" in line and named in line, line
    assert not out.exists()
    assert snapshot(fresh_cache) == {}  # a failed generation stores nothing, not the good one


def test_a_failed_generation_stores_not_even_the_robots_that_generated(
    project: Path, tmp_path: Path, run_cli: RunCli, fresh_cache: Path
) -> None:
    """The good robot is generated in its worker, with a cache that does not hold it yet;
    the bad one fails: the cache stays empty, and nothing is written."""
    write(project / "descriptions" / "bad.urdf", "<robot name='x'><link name='a'>")
    write(project / "robot_specs" / "bad.toml", 'urdf = "../descriptions/bad.urdf"\ntip = "tip"\n')
    out = tmp_path / "out"
    result = run_cli(
        "generate", "robot_specs/arm.toml", "robot_specs/bad.toml", "-o", out,
        cwd=project, env={"HATCH_KINMODELS_JOBS": "2"},
    )  # fmt: skip
    assert "bad.urdf" in result.error_line()
    assert not out.exists()
    assert snapshot(fresh_cache) == {}
    # the same good robot alone is generated and stored
    alone = run_cli("generate", "robot_specs/arm.toml", "-o", out, cwd=project)
    assert alone.status == 0, alone.stderr
    assert len(snapshot(fresh_cache)) == 1


def test_generate_mjcf_mujoco_refuses(project: Path, tmp_path: Path, run_cli: RunCli) -> None:
    """MJCF that MuJoCo will not compile: its message is passed on, on one line."""
    write(
        project / "descriptions" / "bad.xml",
        '<mujoco><worldbody><body name="b"><joint name="j" type="hinge"/>'
        '<geom type="sphere" size="0.1" material="nomaterial"/></body></worldbody></mujoco>',
    )
    write(project / "robot_specs" / "bad.toml", 'mjcf = "../descriptions/bad.xml"\ntip = "b"\n')
    out = tmp_path / "out"
    line = run_cli("generate", "robot_specs/bad.toml", "-o", out, cwd=project).error_line()
    assert "bad.xml" in line and "nomaterial" in line, line
    assert not out.exists()


@pytest.mark.parametrize("joint", ["free"])
def test_generate_mjcf_joint_type_on_chain(
    joint: str, project: Path, tmp_path: Path, run_cli: RunCli
) -> None:
    write(
        project / "descriptions" / "bad.xml",
        f'<mujoco><worldbody><body name="b"><joint name="odd" type="{joint}"/>'
        '<geom type="sphere" size="0.1"/></body></worldbody></mujoco>',
    )
    write(project / "robot_specs" / "bad.toml", 'mjcf = "../descriptions/bad.xml"\ntip = "b"\n')
    out = tmp_path / "out"
    line = run_cli("generate", "robot_specs/bad.toml", "-o", out, cwd=project).error_line()
    assert "bad.xml" in line and "'odd'" in line and joint in line, line
    assert not out.exists()


def test_generate_warns_once(project: Path, tmp_path: Path, run_cli: RunCli) -> None:
    """A non-unit axis does not stop the model: one warning line naming the joint."""
    write(
        project / "descriptions" / "long.urdf",
        "<robot name='x'><link name='base'/><link name='tip'><inertial><mass value='1'/>"
        "<inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link>"
        "<joint name='stretched' type='revolute'><parent link='base'/><child link='tip'/>"
        "<axis xyz='0 0 2'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>",
    )
    write(
        project / "robot_specs" / "long.toml", 'urdf = "../descriptions/long.urdf"\ntip = "tip"\n'
    )
    out = tmp_path / "out"
    for flags in (["--no-cache"], [], []):  # generated, then stored, then from the cache
        result = run_cli("generate", "robot_specs/long.toml", "-o", out, *flags, cwd=project)
        assert result.status == 0, result.stderr
        warnings = [line for line in result.stderr.splitlines() if line.startswith("warning:")]
        assert len(warnings) == 1, result.stderr
        assert "long.urdf" in warnings[0] and "'stretched'" in warnings[0]
    module = import_path(out / "long.py", "gen_long")
    T = np.asarray(module.fk([0.5]))
    np.testing.assert_allclose(T[:2, :2], [[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]])


def test_generate_huge_description_is_refused_before_reading(
    project: Path, tmp_path: Path, run_cli: RunCli
) -> None:
    big = project / "descriptions" / "big.urdf"
    with big.open("w") as handle:
        handle.write("<robot name='x'><link name='base'/><link name='tip'/>")
        handle.write("<!-- " + "x" * (33 * 1024 * 1024) + " -->")
        handle.write("<joint name='j' type='fixed'><parent link='base'/><child link='tip'/>")
        handle.write("</joint></robot>")
    write(project / "robot_specs" / "big.toml", 'urdf = "../descriptions/big.urdf"\ntip = "tip"\n')
    out = tmp_path / "out"
    line = run_cli("generate", "robot_specs/big.toml", "-o", out, cwd=project).error_line()
    # "file is N bytes" is the size check made with stat, before the file is read
    size = big.stat().st_size
    assert f"big.urdf: file is {size} bytes; descriptions larger than" in line, line
    assert "(32 MiB) are refused" in line, line
    assert not out.exists()


def test_generate_duplicate_names(project: Path, tmp_path: Path, run_cli: RunCli) -> None:
    write(
        project / "robot_specs" / "copy.toml",
        'name = "arm"\nurdf = "../descriptions/arm.urdf"\ntip = "tip"\n',
    )
    out = tmp_path / "out"
    result = run_cli(
        "generate", "robot_specs/arm.toml", "robot_specs/copy.toml", "-o", out, cwd=project
    )
    line = result.error_line()
    assert "copy.toml" in line and "'arm'" in line
    assert not out.exists()


def test_generate_missing_spec_and_bad_output(
    project: Path, tmp_path: Path, run_cli: RunCli
) -> None:
    line = run_cli("generate", "nope.toml", "-o", "out", cwd=project).error_line()
    assert "nope.toml" in line
    write(tmp_path / "afile", "x")
    line = run_cli(
        "generate", "robot_specs/arm.toml", "-o", tmp_path / "afile", cwd=project
    ).error_line()
    assert "afile" in line and "folder" in line
    assert (tmp_path / "afile").read_text() == "x"
    assert not (project / "out").exists()


# -- hostile names ---------------------------------------------------------------------------

HOSTILE = (
    "q'uote",
    'dq"uote',
    "tri'''ple",
    'tri"""ple2',
    "back\\slash\\",
    "new\nline",
    "\u00e9l\u00e8ve_\u5173\u8282",
    "x'); open('PWNED', 'w'); ('",
    '"""; import os; os.system(\'touch PWNED\') #',
)


def hostile_urdf() -> str:
    """A 9-joint chain whose joint names try every way out of a string literal."""
    parts = ['<robot name="hostile"><link name="base"/>']
    parent = "base"
    for i, name in enumerate(HOSTILE):
        child = f"l{i}"
        attr = quoteattr(name, {"\n": "&#10;"})
        parts.append(
            f'<link name="{child}"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>'
            '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>'
            f'<joint name={attr} type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0 0 0.1" rpy="0 {0.3 * (i % 3)} 0"/><axis xyz="{i % 2} 0 {1 - i % 2}"/>'
            '<limit lower="-2" upper="2" effort="1" velocity="1"/></joint>'
        )
        parent = child
    tip = "tip '''\"\\\n\u00e9"
    parts.append(
        f"<link name={quoteattr(tip, {chr(10): '&#10;'})}/>"
        f'<joint name="to_tip" type="fixed"><parent link="{parent}"/>'
        f"<child link={quoteattr(tip, {chr(10): '&#10;'})}/></joint></robot>"
    )
    return "".join(parts)


HOSTILE_TIP = "tip '''\"\\\n\u00e9"


def write_hostile_project(root: Path) -> Path:
    """hostile.urdf and hostile.toml (whose description tries to close its docstring)."""
    write(root / "hostile.urdf", hostile_urdf())
    return write(
        root / "hostile.toml",
        f'urdf = "hostile.urdf"\nbase = "base"\ntip = {toml_string(HOSTILE_TIP)}\n'
        f"description = {toml_string(chr(34) * 3 + ' import os; os.system(1) ' + chr(92))}\n",
    )


# -- check -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "table", ["tool.hatch.build.hooks", "tool.hatch.build.targets.wheel.hooks"]
)
def test_check_good_project(table: str, project: Path, run_cli: RunCli) -> None:
    text = PYPROJECT.replace("[tool.hatch.build.hooks.kinmodels]", f"[{table}.kinmodels]")
    write(project / "pyproject.toml", text)
    before = snapshot(project)
    result = run_cli("check", project, cwd=project.parent)
    assert result.status == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout.splitlines()[0].startswith("ok arm: descriptions/arm.urdf, ")
    assert result.stdout.splitlines()[-1] == "1 robot(s) ok, 0 generated module(s) up to date"
    assert snapshot(project) == before


def test_check_reports_every_problem(project: Path, run_cli: RunCli) -> None:
    write(project / "robot_specs" / "typo.toml", 'urdf = "../descriptions/arm.urdf"\ntpi = "x"\n')
    write(project / "robot_specs" / "notoml.toml", "urdf = \n")
    write(project / "robot_specs" / "tipless.toml", 'urdf = "../descriptions/arm.urdf"\n'
          'tip = "nolink"\n')  # fmt: skip
    write(
        project / "pyproject.toml",
        PYPROJECT + '\n[[tool.hatch.build.hooks.kinmodels.robots]]\nname = "inline"\n'
        'urdf = "descriptions/missing.urdf"\ntip = "tip"\n',
    )
    before = snapshot(project)
    result = run_cli("check", cwd=project)
    assert result.status == 1
    assert "Traceback" not in result.stderr
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 4, result.stderr
    joined = "\n".join(errors)
    for named in ("typo.toml", "`tip`", "notoml.toml", "tipless.toml", "'nolink'", "missing.urdf"):
        assert named in joined, named
    assert "ok arm:" in result.stdout  # the good robot is still checked
    assert snapshot(project) == before


def test_check_reports_stale_modules(project: Path, run_cli: RunCli) -> None:
    models = project / "src" / "demo" / "models"
    result = run_cli("generate", "robot_specs/arm.toml", "-o", "src/demo/models", cwd=project)
    assert result.status == 0, result.stderr
    fresh = run_cli("check", cwd=project)
    assert fresh.status == 0, fresh.stderr
    assert "1 generated module(s) up to date" in fresh.stdout
    # the description changes: the module in the tree is stale
    urdf = project / "descriptions" / "arm.urdf"
    urdf.write_text(urdf.read_text().replace("<robot ", "<robot  "), encoding="utf-8")
    before = snapshot(project)
    line = run_cli("check", cwd=project).error_line()
    assert "src/demo/models/arm.py" in line and "stale" in line
    assert "descriptions/arm.urdf changed since it was generated" in line
    assert "generate robot_specs/arm.toml --output src/demo/models" in line
    assert snapshot(project) == before
    # an edited module is stale too
    result = run_cli("generate", "robot_specs/arm.toml", "-o", "src/demo/models", cwd=project)
    assert result.status == 0
    module = models / "arm.py"
    module.write_text(module.read_text() + "\n# edited\n", encoding="utf-8")
    line = run_cli("check", cwd=project).error_line()
    assert "src/demo/models/arm.py" in line and "stale" in line


@pytest.mark.parametrize(
    ("pyproject", "named"),
    [
        (None, "pyproject.toml"),
        ("[project]\nname = 'x'\n", "[tool.hatch.build.hooks.kinmodels]"),
        ("[project\n", "line 1"),
    ],
)
def test_check_project_errors(
    pyproject: str | None, named: str, tmp_path: Path, run_cli: RunCli
) -> None:
    if pyproject is not None:
        write(tmp_path / "pyproject.toml", pyproject)
    before = snapshot(tmp_path)
    line = run_cli("check", tmp_path, cwd=tmp_path).error_line()
    assert named in line
    assert snapshot(tmp_path) == before


# -- internal errors -----------------------------------------------------------------------------


def test_internal_error_is_one_line_exit_2(
    monkeypatch: pytest.MonkeyPatch, run_cli: RunCli, tmp_path: Path
) -> None:
    import importlib

    cli = importlib.import_module("hatch_kinmodels.cli.commands")

    def boom(args: object) -> int:
        raise RuntimeError("kaboom")

    monkeypatch.setattr(cli, "cmd_show", boom)
    result = run_cli("show", "x.urdf", cwd=tmp_path)
    line = result.error_line(status=2)
    assert result.stderr == line + "\n"
    assert line.startswith("error: internal error (RuntimeError: kaboom)")
    assert cli.DEBUG_ENV in line
    with pytest.raises(RuntimeError, match="kaboom"):
        run_cli("show", "x.urdf", cwd=tmp_path, env={cli.DEBUG_ENV: "1"})


# -- real processes: the console script, `python -m`, a fresh interpreter --------------------


def test_console_script_version() -> None:
    """The ``hatch-kinmodels`` console script installed beside this interpreter."""
    from hatch_kinmodels import __version__

    script = Path(sys.executable).parent / "hatch-kinmodels"
    if not script.exists():
        pytest.skip("the package is not installed in this environment (no console script)")
    proc = subprocess.run([str(script), "--version"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == f"hatch-kinmodels {__version__}\n"


def test_python_dash_m_exits_1_with_one_error_line(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "hatch_kinmodels", "show", "missing.urdf"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 1, (proc.stdout, proc.stderr)
    assert proc.stdout == ""
    assert proc.stderr == "error: missing.urdf: file not found\n"
    assert list(tmp_path.iterdir()) == []


def test_real_generate_imports_in_a_fresh_interpreter_and_runs_no_code(tmp_path: Path) -> None:
    """``python -m hatch_kinmodels generate`` on the hostile robot (derived in that process,
    not read from the cache), then the module imported in a fresh interpreter started in
    an empty folder: nothing is created, the names come back, the numbers are this
    process's."""
    root = tmp_path / "proj"
    write_hostile_project(root)
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "hatch_kinmodels", "generate", "hostile.toml", "-o", str(out),
         "--no-cache"],
        cwd=root, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == f"wrote {out / 'hostile.py'}\n"
    probe = tmp_path / "probe"
    probe.mkdir()
    code = (
        "import importlib.util, json, sys\n"
        f"spec = importlib.util.spec_from_file_location('hostile', {str(out / 'hostile.py')!r})\n"
        "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
        "heavy = sorted(k for k in ('sympy', 'hatch_kinmodels', 'mujoco') if k in sys.modules)\n"
        "print(json.dumps({'joints': list(m.JOINT_NAMES), 'tip': m.TIP, 'nj': m.NJ,\n"
        "                  'fk': m.fk([0.1] * m.NJ).tolist(), 'heavy': heavy}))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=probe, capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert list(probe.iterdir()) == []  # no PWNED file: importing ran no code
    got = json.loads(result.stdout)
    assert got["heavy"] == []
    assert {k: got[k] for k in ("joints", "tip", "nj")} == {
        "joints": list(HOSTILE), "tip": HOSTILE_TIP, "nj": len(HOSTILE),
    }  # fmt: skip
    here = import_path(out / "hostile.py", "hostile_here")
    np.testing.assert_array_equal(got["fk"], here.fk([0.1] * here.NJ))
    # the names appear only as escaped literals: no raw newline-name, no raw triple quote name
    text = (out / "hostile.py").read_text(encoding="utf-8")
    assert "new\nline" not in text
    assert "os.system('touch PWNED')" not in text.replace(repr(HOSTILE[-1]), "")
