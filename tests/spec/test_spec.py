"""Spec files and the hook table: one class per option, every error one line naming file and key."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from hatch_kinmodels.describe import Description
from hatch_kinmodels.errors import SpecError
from hatch_kinmodels.model import Frame
from hatch_kinmodels.spec import (
    DEFAULT_GRAVITY,
    DEFAULT_SPECS,
    HookConfig,
    RobotSpec,
    load_hook_config,
    load_spec_file,
    strip_hatchling_keys,
)
from tests.helpers.urdfs import ONE_JOINT_URDF


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """A project root with one description and an empty robot_specs/."""
    (tmp_path / "descriptions").mkdir()
    (tmp_path / "descriptions" / "arm.urdf").write_text(ONE_JOINT_URDF)
    (tmp_path / "descriptions" / "arm.xml").write_text("<mujoco/>")
    (tmp_path / "robot_specs").mkdir()
    return tmp_path


def write_spec(project: Path, text: str, name: str = "arm.toml") -> Path:
    path = project / "robot_specs" / name
    path.write_text(text)
    return path


BASE_SPEC = 'name = "arm"\nurdf = "../descriptions/arm.urdf"\ntip = "l1"\n'


def spec(project: Path, extra: str = "", base: str = BASE_SPEC) -> RobotSpec:
    return load_spec_file(write_spec(project, base + extra), root=project)


def inline(project: Path, *robots: dict, **options) -> HookConfig:
    config = {"output": "pkg/models", "specs": [], "robots": list(robots), **options}
    return load_hook_config(config, project)


ROBOT = {"name": "arm", "urdf": "descriptions/arm.urdf", "tip": "l1"}


def one_line(exc: pytest.ExceptionInfo[SpecError]) -> str:
    message = str(exc.value)
    assert "\n" not in message
    assert str(Path.cwd()) not in message or Path.cwd() == Path("/")
    return message


class TestSpecFile:
    def test_correct(self, project):
        robot = spec(project)
        assert robot == RobotSpec(
            name="arm",
            origin="robot_specs/arm.toml",
            source=Description("urdf", "descriptions/arm.urdf", project),
            tip="l1",
        )
        assert robot.source.file == project / "descriptions" / "arm.urdf"

    def test_toml_syntax_error_names_file_and_line(self, project):
        with pytest.raises(
            SpecError, match=r"^robot_specs/arm.toml: invalid TOML: .*line 2"
        ) as exc:
            spec(project, base='name = "arm"\nurdf = \n')
        one_line(exc)

    def test_unknown_key_suggests(self, project):
        with pytest.raises(
            SpecError,
            match=re.escape("unknown key `bsae` in robot_specs/arm.toml; did you mean `base`?"),
        ):
            spec(project, 'bsae = "base"\n')

    def test_unknown_key_without_close_match_lists_keys(self, project):
        with pytest.raises(
            SpecError, match=r"unknown key `zzz` in robot_specs/arm.toml; valid keys"
        ):
            spec(project, "zzz = 1\n")

    def test_not_utf8(self, project):
        path = project / "robot_specs" / "arm.toml"
        path.write_bytes(b'name = "\xff"\n')
        with pytest.raises(SpecError, match=r"^robot_specs/arm.toml: is not UTF-8"):
            load_spec_file(path, root=project)

    def test_named_relative_to_root_never_absolute(self, project):
        with pytest.raises(SpecError) as exc:
            spec(project, "tip = 3\n", base='name = "arm"\nurdf = "../descriptions/arm.urdf"\n')
        assert str(project) not in str(exc.value)
        assert "robot_specs/arm.toml" in str(exc.value)

    def test_canonical_has_no_absolute_path(self, project):
        text = repr(spec(project).canonical())
        assert str(project) not in text


class TestName:
    def test_correct(self, project):
        assert spec(project).name == "arm"

    def test_default_is_file_stem(self, project):
        robot = spec(project, base='urdf = "../descriptions/arm.urdf"\ntip = "l1"\n')
        assert robot.name == "arm"

    def test_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `name` in robot_specs/arm.toml must be a string"
        ):
            spec(project, base='name = 3\nurdf = "../descriptions/arm.urdf"\ntip = "l1"\n')

    @pytest.mark.parametrize("bad", ["1arm", "my-arm", "arm bot", ""])
    def test_not_identifier(self, project, bad):
        with pytest.raises(
            SpecError, match=r"option `robots\[0\].name` .* not a Python identifier"
        ):
            inline(project, {**ROBOT, "name": bad})

    @pytest.mark.parametrize("bad", ["class", "import", "match"])
    def test_keyword(self, project, bad):
        with pytest.raises(SpecError, match=rf"`robots\[0\].name` .* {bad!r}, a Python keyword"):
            inline(project, {**ROBOT, "name": bad})

    def test_reserved(self, project):
        with pytest.raises(SpecError, match=r"'__init__', which the output folder uses"):
            inline(project, {**ROBOT, "name": "__init__"})

    def test_missing_inline(self, project):
        robot = {k: v for k, v in ROBOT.items() if k != "name"}
        with pytest.raises(SpecError, match=r"option `robots\[0\].name` .* is required"):
            inline(project, robot)

    def test_duplicate(self, project):
        write_spec(project, BASE_SPEC)
        config = {"output": "pkg/models", "robots": [ROBOT]}
        with pytest.raises(
            SpecError, match=r"robot name 'arm' .* also used in robot_specs/arm.toml; .* unique"
        ):
            load_hook_config(config, project)


class TestSource:
    def test_urdf(self, project):
        assert spec(project).source.format == "urdf"

    def test_mjcf(self, project):
        robot = spec(project, base='mjcf = "../descriptions/arm.xml"\ntip = "b"\n')
        assert (robot.source.format, robot.source.path) == ("mjcf", "descriptions/arm.xml")

    def test_missing(self, project):
        with pytest.raises(SpecError, match=r"`urdf` .* is required: exactly one description"):
            spec(project, base='name = "arm"\ntip = "l1"\n')

    def test_contradictory(self, project):
        with pytest.raises(
            SpecError, match=r"gives `urdf` and `mjcf`; give exactly one of urdf, mjcf or dh"
        ):
            spec(project, 'mjcf = "../descriptions/arm.xml"\n')

    def test_wrong_type(self, project):
        with pytest.raises(
            SpecError,
            match=re.escape(
                "pyproject.toml: option `robots[0].urdf` of build hook `kinmodels` must be a string"
            ),
        ):
            inline(project, {**ROBOT, "urdf": 3})

    def test_file_does_not_exist(self, project):
        with pytest.raises(
            SpecError, match=r"`robots\[0\].urdf` .*: file descriptions/nope.urdf does not exist"
        ):
            inline(project, {**ROBOT, "urdf": "descriptions/nope.urdf"})

    def test_outside_project_root(self, project, tmp_path_factory):
        outside = tmp_path_factory.mktemp("elsewhere") / "x.urdf"
        outside.write_text(ONE_JOINT_URDF)
        rel = Path("..") / outside.parent.name / outside.name
        with pytest.raises(SpecError, match=r"points outside the project root") as exc:
            inline(project, {**ROBOT, "urdf": rel.as_posix()})
        assert str(outside.parent) not in str(exc.value)

    def test_absolute_path_refused(self, project):
        path = str(project / "descriptions" / "arm.urdf")
        with pytest.raises(SpecError, match=r"is the absolute path"):
            inline(project, {**ROBOT, "urdf": path})

    def test_inline_relative_to_root(self, project):
        (robot,) = inline(project, ROBOT).robots
        assert robot.source.path == "descriptions/arm.urdf"


class TestBaseTip:
    def test_correct(self, project):
        robot = spec(project, 'base = "base"\n')
        assert (robot.base, robot.tip) == ("base", "l1")

    def test_default_base(self, project):
        assert spec(project).base is None

    def test_tip_required_for_urdf(self, project):
        with pytest.raises(SpecError, match=r"option `tip` in robot_specs/arm.toml is required"):
            spec(project, base='urdf = "../descriptions/arm.urdf"\n')

    def test_dh_tip_optional(self, project):
        (robot,) = inline(project, {"name": "p", "dh": {"a": [0], "alpha": [0], "d": [0]}}).robots
        assert robot.tip is None

    def test_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `base` in robot_specs/arm.toml must be a string"
        ):
            spec(project, "base = 1\n")


class TestModels:
    def test_correct(self, project):
        assert spec(project, 'models = ["gravity", "kinematics"]\n').models == (
            "kinematics",
            "gravity",
        )

    def test_default(self, project):
        assert spec(project).models is None

    def test_unknown_kind(self, project):
        with pytest.raises(
            SpecError, match=r"unknown model kind 'gravty'; did you mean 'gravity'\? valid kinds"
        ):
            spec(project, 'models = ["gravty"]\n')

    def test_wrong_type(self, project):
        with pytest.raises(SpecError, match=r"option `models` .* must be an array of strings"):
            spec(project, 'models = "kinematics"\n')

    def test_empty(self, project):
        with pytest.raises(SpecError, match=r"option `models` .* is empty"):
            spec(project, "models = []\n")

    def test_duplicate(self, project):
        with pytest.raises(SpecError, match=r"lists a model kind twice"):
            spec(project, 'models = ["gravity", "gravity"]\n')


class TestTcp:
    def test_correct(self, project):
        robot = spec(project, "[tcp]\nxyz = [0, 0, 0.1]\nrpy = [0, 0, 1]\n")
        assert robot.tcp == Frame((0.0, 0.0, 0.1), (0.0, 0.0, 1.0))
        matrix = robot.tcp.matrix()
        assert matrix[2][3] == 0.1 and matrix[0][0] == pytest.approx(math.cos(1.0))

    def test_defaults_zero(self, project):
        assert spec(project, "[tcp]\n").tcp == Frame()

    def test_wrong_length(self, project):
        with pytest.raises(SpecError, match=r"option `tcp.xyz` .* exactly 3 numbers, not 2"):
            spec(project, "[tcp]\nxyz = [0, 0]\n")

    def test_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `tcp.rpy` .* item 1 must be a number, not a string"
        ):
            spec(project, '[tcp]\nrpy = [0, "a", 0]\n')

    def test_not_finite(self, project):
        with pytest.raises(SpecError, match=r"option `tcp.xyz` .* item 0 must be a finite number"):
            spec(project, "[tcp]\nxyz = [nan, 0, 0]\n")

    def test_boolean_is_not_a_number(self, project):
        with pytest.raises(SpecError, match=r"must be a number, not a boolean"):
            spec(project, "[tcp]\nxyz = [true, 0, 0]\n")

    def test_unknown_key(self, project):
        with pytest.raises(SpecError, match=r"unknown key `tcp.xzy` .*; did you mean `tcp.xyz`\?"):
            spec(project, "[tcp]\nxzy = [0, 0, 0]\n")

    def test_not_a_table(self, project):
        with pytest.raises(SpecError, match=r"option `tcp` .* must be a table, not an array"):
            spec(project, "tcp = [0, 0, 0]\n")


class TestGravity:
    def test_correct(self, project):
        assert spec(project, "[gravity]\nvector = [0, -9.81, 0]\n").gravity == (0.0, -9.81, 0.0)

    def test_default(self, project):
        assert spec(project).gravity == DEFAULT_GRAVITY == (0.0, 0.0, -9.81)

    def test_wrong_length(self, project):
        with pytest.raises(SpecError, match=r"option `gravity.vector` .* exactly 3 numbers"):
            spec(project, "[gravity]\nvector = [0, 0, -9.81, 0]\n")

    def test_infinite(self, project):
        with pytest.raises(
            SpecError, match=r"`gravity.vector` .* must be a finite number, not -inf"
        ):
            spec(project, "[gravity]\nvector = [0, 0, -inf]\n")

    def test_unknown_key(self, project):
        with pytest.raises(
            SpecError, match=r"unknown key `gravity.vectr`.*did you mean `gravity.vector`"
        ):
            spec(project, "[gravity]\nvectr = [0, 0, 1]\n")


DH = {"a": [0.0, 0.5], "alpha": [1.5, 0.0], "d": [0.3, 0.0]}


class TestDH:
    def test_correct(self, project):
        table = {**DH, "joints": "RP", "convention": "modified", "theta": [0.1, 0.2]}
        table["masses"] = [1.0, 2.0]
        table["coms"] = [[0, 0, 0.1], [0.2, 0, 0]]
        table["base"] = {"xyz": [0, 0, 1]}
        (robot,) = inline(project, {"name": "rp", "dh": table}).robots
        assert robot.source.format == "dh" and robot.source.path is None
        assert robot.source.table.joints == "RP" and robot.source.table.convention == "modified"
        assert robot.source.table.theta == (0.1, 0.2) and robot.source.table.coms[1] == (
            0.2,
            0.0,
            0.0,
        )
        assert robot.source.table.base == Frame((0.0, 0.0, 1.0)) and robot.source.table.tool is None
        assert robot.source.table.has_masses

    def test_defaults(self, project):
        (robot,) = inline(project, {"name": "rr", "dh": DH}).robots
        assert (
            robot.source.table.joints,
            robot.source.table.theta,
            robot.source.table.convention,
        ) == (
            "RR",
            (0.0, 0.0),
            "standard",
        )
        assert robot.source.table.masses is None and not robot.source.table.has_masses

    def test_joints_as_list(self, project):
        (robot,) = inline(project, {"name": "rr", "dh": {**DH, "joints": ["R", "p"]}}).robots
        assert robot.source.table.joints == "RP"

    def test_unequal_lengths(self, project):
        with pytest.raises(SpecError, match=r"`robots\[0\].dh.d` .* has 3 entries but `a` has 2"):
            inline(project, {"name": "rr", "dh": {**DH, "d": [0, 0, 0]}})

    def test_unknown_joint_letter(self, project):
        with pytest.raises(
            SpecError, match=r"`robots\[0\].dh.joints` .* unknown joint letter\(s\) 'X'"
        ):
            inline(project, {"name": "rr", "dh": {**DH, "joints": "RX"}})

    def test_joint_count(self, project):
        with pytest.raises(SpecError, match=r"has 3 letters but `a` has 2 entries"):
            inline(project, {"name": "rr", "dh": {**DH, "joints": "RRR"}})

    def test_missing_column(self, project):
        with pytest.raises(SpecError, match=r"option `robots\[0\].dh.alpha` .* is required"):
            inline(project, {"name": "rr", "dh": {"a": [0], "d": [0]}})

    def test_unknown_convention(self, project):
        with pytest.raises(
            SpecError, match=r"is 'craig'; valid conventions are: standard, modified"
        ):
            inline(project, {"name": "rr", "dh": {**DH, "convention": "craig"}})

    def test_negative_mass(self, project):
        with pytest.raises(SpecError, match=r"`robots\[0\].dh.masses` .* item 1 is negative"):
            inline(project, {"name": "rr", "dh": {**DH, "masses": [1, -1]}})

    def test_coms_without_masses(self, project):
        with pytest.raises(SpecError, match=r"without `masses`"):
            inline(project, {"name": "rr", "dh": {**DH, "coms": [[0, 0, 0], [0, 0, 0]]}})

    def test_wrong_type(self, project):
        with pytest.raises(SpecError, match=r"`robots\[0\].dh.a` .* must be an array of numbers"):
            inline(project, {"name": "rr", "dh": {**DH, "a": 1.0}})

    def test_unknown_key(self, project):
        with pytest.raises(
            SpecError, match=r"`robots\[0\].dh.alpah` .*did you mean `robots\[0\].dh.alpha`"
        ):
            inline(project, {"name": "rr", "dh": {**DH, "alpah": [0, 0]}})

    def test_in_spec_file(self, project):
        robot = spec(project, base='name = "rr"\n[dh]\na = [0]\nalpha = [0]\nd = [0.5]\n')
        assert robot.source.format == "dh" and robot.origin == "robot_specs/arm.toml"

    def test_from_file(self, project):
        (project / "descriptions" / "rr_dh.toml").write_text(
            "a = [0, 1]\nalpha = [0, 0]\nd = [0, 0]\n"
        )
        robot = spec(project, base='name = "rr"\ndh = "../descriptions/rr_dh.toml"\n')
        assert (robot.source.format, robot.source.path, robot.source.table.a) == (
            "dh",
            "descriptions/rr_dh.toml",
            (0.0, 1.0),
        )
        assert robot.canonical()["dh_file"] == "descriptions/rr_dh.toml"

    def test_error_in_file_names_the_file(self, project):
        (project / "descriptions" / "rr_dh.toml").write_text(
            "a = [0, 1]\nalpha = [0]\nd = [0, 0]\n"
        )
        with pytest.raises(
            SpecError,
            match=r"^option `alpha` in descriptions/rr_dh.toml has 1 entries but `a` has 2",
        ):
            spec(project, base='name = "rr"\ndh = "../descriptions/rr_dh.toml"\n')

    def test_file_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `dh` .* must be a table or the path of a TOML"
        ):
            spec(project, base='name = "rr"\ndh = 3\n')

    def test_dh_and_urdf(self, project):
        with pytest.raises(SpecError, match=r"gives `urdf` and `dh`"):
            spec(project, "[dh]\na = [0]\nalpha = [0]\nd = [0]\n")


class TestOutput:
    def test_correct(self, project):
        assert inline(project, ROBOT, output="pkg/models").output == "pkg/models"

    def test_normalised(self, project):
        assert inline(project, ROBOT, output="./pkg/models/").output == "pkg/models"

    def test_missing(self, project):
        with pytest.raises(
            SpecError, match=r"option `output` of build hook `kinmodels` is required"
        ):
            load_hook_config({"robots": [ROBOT]}, project)

    def test_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `output` of build hook `kinmodels` must be a string"
        ):
            inline(project, ROBOT, output=["pkg"])

    @pytest.mark.parametrize("bad", ["../pkg", "/abs/pkg", "pkg/my-models", "pkg/class"])
    def test_not_a_package_folder(self, project, bad):
        with pytest.raises(SpecError, match=r"option `output` of build hook `kinmodels` is"):
            inline(project, ROBOT, output=bad)


class TestSpecs:
    def test_default_glob(self, project):
        write_spec(project, BASE_SPEC)
        write_spec(project, BASE_SPEC.replace('"arm"', '"arm2"'), "b.toml")
        config = load_hook_config({"output": "pkg/models"}, project)
        assert config.specs == DEFAULT_SPECS
        assert config.spec_files == ("robot_specs/arm.toml", "robot_specs/b.toml")
        assert [r.name for r in config.robots] == ["arm", "arm2"]

    def test_custom_glob_and_inline_order(self, project):
        (project / "more").mkdir()
        (project / "more" / "x.toml").write_text(
            'name = "x"\nurdf = "../descriptions/arm.urdf"\ntip = "l1"\n'
        )
        config = load_hook_config(
            {"output": "p", "specs": ["more/*.toml"], "robots": [{**ROBOT, "name": "y"}]}, project
        )
        assert [r.name for r in config.robots] == ["x", "y"]
        assert config.robots[0].origin == "more/x.toml"

    def test_glob_matching_nothing(self, project):
        with pytest.raises(SpecError, match=r"`specs` .* 'specz/\*.toml', which matches no file"):
            load_hook_config({"output": "p", "specs": ["specz/*.toml"]}, project)

    def test_outside_root(self, project):
        with pytest.raises(SpecError, match=r"globs are relative to the project root"):
            load_hook_config({"output": "p", "specs": ["../*.toml"]}, project)

    def test_wrong_type(self, project):
        with pytest.raises(SpecError, match=r"option `specs` .* must be an array of glob strings"):
            load_hook_config({"output": "p", "specs": [1]}, project)

    def test_no_robots(self, project):
        with pytest.raises(SpecError, match=r"has no robots: no file matches"):
            load_hook_config({"output": "p"}, project)

    def test_error_in_spec_file_surfaces(self, project):
        write_spec(project, BASE_SPEC + "bsae = 1\n")
        with pytest.raises(SpecError, match=r"unknown key `bsae` in robot_specs/arm.toml"):
            load_hook_config({"output": "p"}, project)


class TestVerify:
    def test_correct(self, project):
        assert inline(project, ROBOT, verify=True).verify is True

    def test_default(self, project):
        assert inline(project, ROBOT).verify is False

    def test_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `verify` of build hook `kinmodels` must be a boolean"
        ):
            inline(project, ROBOT, verify="yes")


class TestRobots:
    def test_wrong_type(self, project):
        with pytest.raises(SpecError, match=r"option `robots` .* must be an array of tables"):
            load_hook_config({"output": "p", "robots": {"name": "x"}}, project)

    def test_item_wrong_type(self, project):
        with pytest.raises(
            SpecError, match=r"option `robots\[0\]` .* must be a table, not a string"
        ):
            load_hook_config({"output": "p", "robots": ["x"]}, project)

    def test_unknown_key(self, project):
        with pytest.raises(
            SpecError,
            match=re.escape(
                "unknown key `robots[0].bsae` of build hook `kinmodels` in pyproject.toml; "
                "did you mean `robots[0].base`?"
            ),
        ):
            inline(project, {**ROBOT, "bsae": "x"})


class TestHatchlingKeys:
    def test_stripped_before_validation(self, project):
        config = {
            "output": "p",
            "robots": [ROBOT],
            "enable-by-default": True,
            "dependencies": ["x"],
            "require-runtime-dependencies": True,
            "require-runtime-features": ["a"],
        }
        assert load_hook_config(config, project).output == "p"
        assert strip_hatchling_keys(config).keys() == {"output", "robots"}

    def test_requirements(self, project):
        assert inline(project, ROBOT).requirements == ()
        assert inline(project, ROBOT, verify=True).requirements == ("mujoco>=3.1",)
        mjcf = {"name": "m", "mjcf": "descriptions/arm.xml", "tip": "b"}
        assert inline(project, mjcf).requirements == ("mujoco>=3.1",)
        compiled = {**ROBOT, "backend": "c"}
        assert inline(project, ROBOT, compiled | {"name": "b"}).requirements == ("numpy>=2",)
        assert inline(project, ROBOT, backend="c").requirements == ("numpy>=2",)
        assert inline(project, mjcf, backend="c").requirements == ("mujoco>=3.1", "numpy>=2")


class TestCollectRobots:
    """``collect_robots``: the reading of ``load_hook_config`` that reports every problem."""

    def test_every_problem_at_once_and_the_good_robots(self, tmp_path):
        from hatch_kinmodels.spec import collect_robots

        (tmp_path / "robot_specs").mkdir()
        (tmp_path / "robot_specs" / "bad.toml").write_text('name = "bad"\nbsae = "x"\n')
        (tmp_path / "robot_specs" / "good.toml").write_text(
            'name = "good"\n[dh]\na = [0.0]\nalpha = [0.0]\nd = [0.1]\n'
        )
        config = {"verify": "yes", "robots": [{"name": "class", "dh": {"a": [0.0]}}]}
        errors: list[str] = []
        robots = collect_robots(config, tmp_path, errors)
        assert [r.name for r in robots] == ["good"]
        assert len(errors) == 4, errors
        assert "option `output` of build hook `kinmodels` is required" in errors[0]
        assert "option `verify` of build hook `kinmodels` must be a boolean" in errors[1]
        assert "unknown key `bsae` in robot_specs/bad.toml; did you mean `base`?" in errors[2]
        assert "robots[0]" in errors[3]

    def test_duplicate_names_are_collected(self, tmp_path):
        from hatch_kinmodels.spec import collect_robots

        dh = {"a": [0.0], "alpha": [0.0], "d": [0.1]}
        config = {"output": "pkg/models", "robots": [{"name": "r", "dh": dh}] * 2}
        errors: list[str] = []
        assert [r.name for r in collect_robots(config, tmp_path, errors)] == ["r", "r"]
        assert errors == [
            "pyproject.toml: robot name 'r' (key `robots[1].name`) is also used in "
            "pyproject.toml; robot names must be unique"
        ]
