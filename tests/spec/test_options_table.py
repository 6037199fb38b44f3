"""One source for every option: the options tables (``spec/fields.py``) give the keys the
parsers accept, the canonical spec and the README's tables."""

from __future__ import annotations

import pytest

from hatch_kinmodels.errors import SpecError
from hatch_kinmodels.spec import (
    HOOK_KEYS,
    ROBOT_KEYS,
    HookConfig,
    RobotSpec,
    load_hook_config,
    read_hook_config,
)
from hatch_kinmodels.spec.fields import keys_of, markdown_table, options_of
from tests.helpers import REPO

README = (REPO / "README.md").read_text(encoding="utf-8")
UPDATE = "python -m tests.update_readme_tables"


@pytest.mark.parametrize(
    ("cls", "header"),
    [
        (RobotSpec, ("key", "type", "default", "rules")),
        (HookConfig, ("key", "type", "default", "meaning")),
    ],
)
def test_the_readme_tables_are_the_options_tables(cls, header):
    table = markdown_table(cls, header)
    assert table in README, f"run `{UPDATE}`: the README's table is not {cls.__name__}'s"


def test_the_accepted_keys_are_the_options_keys():
    assert keys_of(RobotSpec) == ROBOT_KEYS
    assert set(ROBOT_KEYS) >= {"name", "urdf", "mjcf", "dh", "xacro", "packages", "backend"}
    assert HOOK_KEYS == ("output", "verify", "backend", "specs", "packages", "robots")
    robot = {f.name for f, _ in options_of(RobotSpec)}
    assert robot == {
        "name", "description", "source", "base", "frames", "tip", "models", "tcp", "gravity",
        "armature", "ik_free", "floating", "backend",
    }  # fmt: skip


def test_the_canonical_spec_is_every_options_entries(tmp_path):
    (tmp_path / "r.urdf").write_text(
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
        '<parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" '
        'velocity="1"/></joint></robot>'
    )
    robot = {"name": "r", "urdf": "r.urdf", "tip": "b", "models": ["dynamics"], "backend": "c"}
    spec = load_hook_config({"output": "p/m", "robots": [robot]}, tmp_path).robots[0]
    assert spec.canonical() == {
        "name": "r",
        "description": "",
        "gravity": [0.0, 0.0, -9.81],
        "models": ["dynamics"],  # as given; the closure over requires is the pipeline's
        "urdf": "r.urdf",
        "tip": "b",
        "backend": "c",
    }


def test_the_hook_table_is_read_once_collecting_every_problem(tmp_path):
    """The raising reading is the collecting one's first problem."""
    config = {"output": "../out", "verify": "yes", "backend": "fortran", "specs": ["x/*.toml"]}
    errors: list[str] = []
    read_hook_config(config, tmp_path, errors)
    assert [e.split(" ")[1] for e in errors] == [
        "option",
        "option",
        "option",
        "option",
    ]
    assert "`output`" in errors[0] and "`verify`" in errors[1] and "`backend`" in errors[2]
    assert "`specs`" in errors[3] and len(errors) == 4
    with pytest.raises(SpecError) as info:
        load_hook_config(config, tmp_path)
    assert str(info.value) == errors[0]
