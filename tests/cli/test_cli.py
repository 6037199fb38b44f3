"""The command line, driven as a subprocess (``python -m hatch_kinmodels``) on real files.

Every verb on real descriptions and specs; every error path checked for its exit status,
its one ``error:`` line, what that line names, and that nothing was written. Hostile
input (names that try to break out of string literals, entity bombs) goes through the
same door. Generated numbers are checked against MuJoCo, an independent reference.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest

from tests.helpers import REPO
from tests.helpers.random_files import random_mjcf, random_urdf

ROOT = REPO


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("cache")


def run(*args: str, cwd: Path, cache: Path, env: dict[str, str] | None = None):
    environment = {k: v for k, v in os.environ.items() if not k.startswith("HATCH_KINMODELS")}
    environment["HATCH_KINMODELS_CACHE_DIR"] = str(cache)
    environment["PYTHONPATH"] = str(ROOT)
    environment.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "hatch_kinmodels", *args],
        cwd=cwd,
        env=environment,
        capture_output=True,
        text=True,
        timeout=300,
    )


def error_line(proc: subprocess.CompletedProcess[str], status: int = 1) -> str:
    """The one ``error:`` line of a failed run (after checking status and no traceback)."""
    assert proc.returncode == status, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, proc.stderr
    return errors[0]


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative path -> bytes); {} when it does not exist."""
    if not folder.exists():
        return {}
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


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


def import_module(path: Path):
    import importlib.util

    spec = importlib.util.spec_from_file_location(f"gen_{path.stem}_{time.time_ns()}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# -- version and help ------------------------------------------------------------------


def test_version(tmp_path: Path, cache_dir: Path) -> None:
    from hatch_kinmodels import __version__

    proc = run("--version", cwd=tmp_path, cache=cache_dir)
    assert proc.returncode == 0
    assert proc.stdout.strip() == f"hatch-kinmodels {__version__}"


def test_help_lists_every_verb(tmp_path: Path, cache_dir: Path) -> None:
    proc = run("--help", cwd=tmp_path, cache=cache_dir)
    assert proc.returncode == 0
    for verb in ("show", "tree", "generate", "check", "help"):
        assert f"\n    {verb} " in proc.stdout


@pytest.mark.parametrize(
    ("verb", "option"),
    [("show", "PATH"), ("tree", "--max-depth"), ("generate", "--output"), ("check", "PROJECT_DIR")],
)
def test_help_verb(verb: str, option: str, tmp_path: Path, cache_dir: Path) -> None:
    proc = run("help", verb, cwd=tmp_path, cache=cache_dir)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"usage: hatch-kinmodels {verb}")
    assert option in proc.stdout


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["help", "bogus"], "'bogus'"),
        (["bogus"], "'bogus'"),
        (["generate", "x.toml"], "--output"),
        (["tree", "x.urdf", "--max-depth", "-1"], "--max-depth"),
        (["show"], "PATH"),
    ],
)
def test_usage_errors(args: list[str], named: str, tmp_path: Path, cache_dir: Path) -> None:
    line = error_line(run(*args, cwd=tmp_path, cache=cache_dir))
    assert named in line
    assert snapshot(tmp_path) == {}


# -- show and tree ---------------------------------------------------------------------


def test_show_urdf(tmp_path: Path, cache_dir: Path) -> None:
    text, _, _ = random_urdf(3, n_joints=4)
    write(tmp_path / "robot.urdf", text)
    proc = run("show", "robot.urdf", cwd=tmp_path, cache=cache_dir)
    assert proc.returncode == 0, proc.stderr
    for name in ("j1", "j2", "j3", "j4", "tip_fixed", "finger_b_joint"):
        assert name in proc.stdout
    # the same file named .xml is recognised by its <robot> root element
    write(tmp_path / "robot.xml", text)
    again = run("show", "robot.xml", cwd=tmp_path, cache=cache_dir)
    assert again.returncode == 0, again.stderr
    assert again.stdout.replace("robot.xml", "robot.urdf") == proc.stdout


def test_show_mjcf(tmp_path: Path, cache_dir: Path) -> None:
    import mujoco

    text, _, _ = random_mjcf(5, n_bodies=4)
    path = write(tmp_path / "model.xml", text)
    model = mujoco.MjModel.from_xml_path(str(path))
    proc = run("show", "model.xml", cwd=tmp_path, cache=cache_dir)
    assert proc.returncode == 0, proc.stderr
    names = [model.joint(i).name for i in range(model.njnt)]
    assert names
    for name in names:
        if name:
            assert name in proc.stdout


def test_tree_start_and_depth(tmp_path: Path, cache_dir: Path) -> None:
    text, _, _ = random_urdf(4, n_joints=5, branches=0)
    write(tmp_path / "robot.urdf", text)
    full = run("tree", "robot.urdf", cwd=tmp_path, cache=cache_dir)
    assert full.returncode == 0, full.stderr
    for link in ("root", "base", "link1", "link5", "tip", "finger_a"):
        assert link in full.stdout
    sub = run("tree", "robot.urdf", "--start", "link3", cwd=tmp_path, cache=cache_dir)
    assert sub.returncode == 0, sub.stderr
    assert "link3" in sub.stdout and "link4" in sub.stdout and "finger_b" in sub.stdout
    assert "link2" not in sub.stdout and "root" not in sub.stdout
    shallow = run("tree", "robot.urdf", "--max-depth", "1", cwd=tmp_path, cache=cache_dir)
    assert shallow.returncode == 0, shallow.stderr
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
    name: str, content: str | None, named: str, tmp_path: Path, cache_dir: Path
) -> None:
    if content is not None:
        write(tmp_path / name, content)
    before = snapshot(tmp_path)
    line = error_line(run("show", name, cwd=tmp_path, cache=cache_dir))
    assert name in line and named in line
    assert snapshot(tmp_path) == before


def test_tree_unknown_start(tmp_path: Path, cache_dir: Path) -> None:
    text, _, _ = random_urdf(4, n_joints=2, branches=0)
    write(tmp_path / "robot.urdf", text)
    line = error_line(run("tree", "robot.urdf", "--start", "nolink", cwd=tmp_path, cache=cache_dir))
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


@pytest.mark.parametrize("verb", ["show", "tree"])
def test_entity_bomb_fails_fast(verb: str, tmp_path: Path, cache_dir: Path) -> None:
    write(tmp_path / "bomb.urdf", ENTITY_BOMB)
    start = time.perf_counter()
    line = error_line(run(verb, "bomb.urdf", cwd=tmp_path, cache=cache_dir))
    assert time.perf_counter() - start < 60  # a generous bound: expansion would take hours
    assert "bomb.urdf" in line and "entit" in line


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
    project: Path, tmp_path: Path, cache_dir: Path
) -> None:
    out = tmp_path / "out"
    proc = run(
        "generate", "robot_specs/arm.toml", "--output", str(out), cwd=project, cache=cache_dir
    )
    assert proc.returncode == 0, proc.stderr
    assert sorted(snapshot(out)) == ["arm.py"]
    assert "arm: descriptions/arm.urdf" in proc.stderr  # the progress line
    module = import_module(out / "arm.py")
    assert module.NAME == "arm"
    assert tuple(module.JOINT_NAMES) == ("j1", "j2", "j3")
    _mujoco_check(module, project / "descriptions" / "arm.urdf", "tip", np.random.default_rng(0))
    text = (out / "arm.py").read_text(encoding="utf-8")
    assert str(tmp_path) not in text  # no absolute path of this machine


def test_generate_several_specs(project: Path, tmp_path: Path, cache_dir: Path) -> None:
    text, base, tip = random_urdf(12, n_joints=2)
    write(project / "descriptions" / "small.urdf", text)
    write(
        project / "robot_specs" / "small.toml",
        f'urdf = "../descriptions/small.urdf"\nbase = "{base}"\ntip = "{tip}"\n',
    )
    out = tmp_path / "out"
    proc = run(
        "generate", "robot_specs/arm.toml", "robot_specs/small.toml", "-o", str(out),
        cwd=project, cache=cache_dir,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert sorted(snapshot(out)) == ["arm.py", "small.py"]
    assert "arm: " in proc.stderr and "small: " in proc.stderr


def test_generate_is_deterministic_across_folders_and_spellings(
    project: Path, tmp_path: Path, cache_dir: Path
) -> None:
    """Same bytes from another working folder, another spelling of the spec path, no cache."""
    out1, out2 = tmp_path / "out1", tmp_path / "out2"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    first = run("generate", "robot_specs/arm.toml", "-o", str(out1), cwd=project, cache=cache_dir)
    assert first.returncode == 0, first.stderr
    spelled = f"{project}/descriptions/../robot_specs/./arm.toml"
    second = run("generate", spelled, "-o", "../out2", "--no-cache", cwd=elsewhere, cache=cache_dir)
    assert second.returncode == 0, second.stderr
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
    spec: str, named: str, project: Path, tmp_path: Path, cache_dir: Path
) -> None:
    write(project / "robot_specs" / "bad.toml", spec)
    out = tmp_path / "out"
    write(out / "keep.txt", "untouched")
    before = snapshot(out)
    # a good spec first: it must not be written either
    proc = run(
        "generate", "robot_specs/arm.toml", "robot_specs/bad.toml", "-o", str(out),
        cwd=project, cache=cache_dir,
    )  # fmt: skip
    line = error_line(proc)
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
    urdf: str, named: str, project: Path, tmp_path: Path
) -> None:
    write(project / "descriptions" / "bad.urdf", urdf)
    write(project / "robot_specs" / "bad.toml", 'urdf = "../descriptions/bad.urdf"\ntip = "tip"\n')
    out, fresh_cache = tmp_path / "out", tmp_path / "cache"
    # the good robot generates (in another process) but is not written either
    proc = run(
        "generate", "robot_specs/arm.toml", "robot_specs/bad.toml", "-o", str(out),
        cwd=project, cache=fresh_cache, env={"HATCH_KINMODELS_JOBS": "2"},
    )  # fmt: skip
    line = error_line(proc)
    assert "bad.urdf" in line and named in line, line
    assert not out.exists()
    # nor cached: a failed generation leaves the cache as it was
    assert not [p for p in fresh_cache.rglob("*") if p.is_file()]


def test_generate_mjcf_mujoco_refuses(project: Path, tmp_path: Path, cache_dir: Path) -> None:
    """MJCF that MuJoCo will not compile: its message is passed on, on one line."""
    write(
        project / "descriptions" / "bad.xml",
        '<mujoco><worldbody><body name="b"><joint name="j" type="hinge"/>'
        '<geom type="sphere" size="0.1" material="nomaterial"/></body></worldbody></mujoco>',
    )
    write(project / "robot_specs" / "bad.toml", 'mjcf = "../descriptions/bad.xml"\ntip = "b"\n')
    out = tmp_path / "out"
    proc = run("generate", "robot_specs/bad.toml", "-o", str(out), cwd=project, cache=cache_dir)
    line = error_line(proc)
    assert "bad.xml" in line and "nomaterial" in line, line
    assert not out.exists()


@pytest.mark.parametrize("joint", ["ball", "free"])
def test_generate_mjcf_joint_type_on_chain(
    joint: str, project: Path, tmp_path: Path, cache_dir: Path
) -> None:
    write(
        project / "descriptions" / "bad.xml",
        f'<mujoco><worldbody><body name="b"><joint name="odd" type="{joint}"/>'
        '<geom type="sphere" size="0.1"/></body></worldbody></mujoco>',
    )
    write(project / "robot_specs" / "bad.toml", 'mjcf = "../descriptions/bad.xml"\ntip = "b"\n')
    out = tmp_path / "out"
    proc = run("generate", "robot_specs/bad.toml", "-o", str(out), cwd=project, cache=cache_dir)
    line = error_line(proc)
    assert "bad.xml" in line and "'odd'" in line and joint in line, line
    assert not out.exists()


def test_generate_warns_once(project: Path, tmp_path: Path, cache_dir: Path) -> None:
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
    proc = run(
        "generate", "robot_specs/long.toml", "-o", str(out), "--no-cache", cwd=project,
        cache=cache_dir,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    warnings = [line for line in proc.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1, proc.stderr
    assert "long.urdf" in warnings[0] and "'stretched'" in warnings[0]
    module = import_module(out / "long.py")
    T = np.asarray(module.fk([0.5]))
    np.testing.assert_allclose(T[:2, :2], [[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]])


def test_console_script(tmp_path: Path, cache_dir: Path) -> None:
    """The ``hatch-kinmodels`` console script installed beside this interpreter."""
    script = Path(sys.executable).parent / "hatch-kinmodels"
    if not script.exists():
        pytest.skip("the package is not installed in this environment (no console script)")
    proc = subprocess.run([str(script), "--version"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("hatch-kinmodels ")


def test_generate_huge_description_fails_fast(
    project: Path, tmp_path: Path, cache_dir: Path
) -> None:
    big = project / "descriptions" / "big.urdf"
    with big.open("w") as handle:
        handle.write("<robot name='x'><link name='base'/><link name='tip'/>")
        handle.write("<!-- " + "x" * (33 * 1024 * 1024) + " -->")
        handle.write("<joint name='j' type='fixed'><parent link='base'/><child link='tip'/>")
        handle.write("</joint></robot>")
    write(project / "robot_specs" / "big.toml", 'urdf = "../descriptions/big.urdf"\ntip = "tip"\n')
    out = tmp_path / "out"
    start = time.perf_counter()
    line = error_line(
        run("generate", "robot_specs/big.toml", "-o", str(out), cwd=project, cache=cache_dir)
    )
    assert time.perf_counter() - start < 60
    assert "big.urdf" in line and "32 MiB" in line, line
    assert not out.exists()


def test_generate_duplicate_names(project: Path, tmp_path: Path, cache_dir: Path) -> None:
    write(
        project / "robot_specs" / "copy.toml",
        'name = "arm"\nurdf = "../descriptions/arm.urdf"\ntip = "tip"\n',
    )
    out = tmp_path / "out"
    proc = run(
        "generate", "robot_specs/arm.toml", "robot_specs/copy.toml", "-o", str(out),
        cwd=project, cache=cache_dir,
    )  # fmt: skip
    line = error_line(proc)
    assert "copy.toml" in line and "'arm'" in line
    assert not out.exists()


def test_generate_missing_spec_and_bad_output(
    project: Path, tmp_path: Path, cache_dir: Path
) -> None:
    line = error_line(run("generate", "nope.toml", "-o", "out", cwd=project, cache=cache_dir))
    assert "nope.toml" in line
    write(tmp_path / "afile", "x")
    line = error_line(
        run("generate", "robot_specs/arm.toml", "-o", str(tmp_path / "afile"), cwd=project,
            cache=cache_dir)
    )  # fmt: skip
    assert "afile" in line and "folder" in line
    assert (tmp_path / "afile").read_text() == "x"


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


def test_hostile_names_round_trip_and_run_no_code(tmp_path: Path, cache_dir: Path) -> None:
    root = tmp_path / "proj"
    write(root / "hostile.urdf", hostile_urdf())
    tip = "tip '''\"\\\n\u00e9"
    write(
        root / "hostile.toml",
        f'urdf = "hostile.urdf"\nbase = "base"\ntip = {toml_string(tip)}\n'
        f"description = {toml_string(chr(34) * 3 + ' import os; os.system(1) ' + chr(92))}\n",
    )
    out = tmp_path / "out"
    proc = run("generate", "hostile.toml", "-o", str(out), cwd=root, cache=cache_dir)
    assert proc.returncode == 0, proc.stderr
    # import in a fresh interpreter, in an empty folder: nothing may be created
    probe = tmp_path / "probe"
    probe.mkdir()
    code = (
        "import importlib.util, json, sys\n"
        f"spec = importlib.util.spec_from_file_location('hostile', {str(out / 'hostile.py')!r})\n"
        "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
        "print(json.dumps({'joints': list(m.JOINT_NAMES), 'tip': m.TIP, 'nj': m.NJ}))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=probe, capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert list(probe.iterdir()) == []  # no PWNED file: importing ran no code
    got = json.loads(result.stdout)
    assert got == {"joints": list(HOSTILE), "tip": tip, "nj": len(HOSTILE)}
    # the names appear only as escaped literals: no raw newline-name, no raw triple quote name
    text = (out / "hostile.py").read_text(encoding="utf-8")
    assert "new\nline" not in text
    assert "os.system('touch PWNED')" not in text.replace(repr(HOSTILE[-1]), "")


# -- check -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "table", ["tool.hatch.build.hooks", "tool.hatch.build.targets.wheel.hooks"]
)
def test_check_good_project(table: str, project: Path, cache_dir: Path) -> None:
    text = PYPROJECT.replace("[tool.hatch.build.hooks.kinmodels]", f"[{table}.kinmodels]")
    write(project / "pyproject.toml", text)
    proc = run("check", str(project), cwd=project.parent, cache=cache_dir)
    assert proc.returncode == 0, proc.stderr
    assert "error:" not in proc.stderr
    assert "ok arm: descriptions/arm.urdf" in proc.stdout


def test_check_reports_every_problem(project: Path, cache_dir: Path) -> None:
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
    proc = run("check", cwd=project, cache=cache_dir)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 4, proc.stderr
    joined = "\n".join(errors)
    for named in ("typo.toml", "`tip`", "notoml.toml", "tipless.toml", "'nolink'", "missing.urdf"):
        assert named in joined, named
    assert "ok arm:" in proc.stdout  # the good robot is still checked
    assert snapshot(project) == before


def test_check_reports_stale_modules(project: Path, cache_dir: Path) -> None:
    models = project / "src" / "demo" / "models"
    proc = run("generate", "robot_specs/arm.toml", "-o", "src/demo/models", cwd=project,
               cache=cache_dir)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    fresh = run("check", cwd=project, cache=cache_dir)
    assert fresh.returncode == 0, fresh.stderr
    assert "1 generated module(s) up to date" in fresh.stdout
    # the description changes: the module in the tree is stale
    urdf = project / "descriptions" / "arm.urdf"
    urdf.write_text(urdf.read_text().replace("<robot ", "<robot  "), encoding="utf-8")
    before = snapshot(project)
    line = error_line(run("check", cwd=project, cache=cache_dir))
    assert "src/demo/models/arm.py" in line and "stale" in line
    assert "generate robot_specs/arm.toml --output src/demo/models" in line
    assert snapshot(project) == before
    # an edited module is stale too
    proc = run("generate", "robot_specs/arm.toml", "-o", "src/demo/models", cwd=project,
               cache=cache_dir)  # fmt: skip
    assert proc.returncode == 0
    module = models / "arm.py"
    module.write_text(module.read_text() + "\n# edited\n", encoding="utf-8")
    line = error_line(run("check", cwd=project, cache=cache_dir))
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
    pyproject: str | None, named: str, tmp_path: Path, cache_dir: Path
) -> None:
    if pyproject is not None:
        write(tmp_path / "pyproject.toml", pyproject)
    line = error_line(run("check", str(tmp_path), cwd=tmp_path, cache=cache_dir))
    assert named in line


# -- internal errors -----------------------------------------------------------------------------


def test_internal_error_is_one_line_exit_2(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import importlib

    cli = importlib.import_module("hatch_kinmodels.cli.commands")

    def boom(args: object) -> int:
        raise RuntimeError("kaboom")

    monkeypatch.setattr(cli, "cmd_show", boom)
    monkeypatch.delenv(cli.DEBUG_ENV, raising=False)
    assert cli.main(["show", "x.urdf"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("error: internal error (RuntimeError: kaboom)")
    assert cli.DEBUG_ENV in err
    monkeypatch.setenv(cli.DEBUG_ENV, "1")
    with pytest.raises(RuntimeError, match="kaboom"):
        cli.main(["show", "x.urdf"])
