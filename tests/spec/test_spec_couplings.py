"""The spec key ``couplings``: MJCF only, "ignore" (default) or "mimic", in the canonical
spec (and so the cache key) only when given as "mimic"."""

from __future__ import annotations

from pathlib import Path

import pytest

from hatch_kinmodels.errors import SpecError
from hatch_kinmodels.spec import load_hook_config, load_spec_file

MJCF = (
    '<mujoco><worldbody><body name="b"><joint name="j"/><geom size="0.1"/></body>'
    "</worldbody></mujoco>"
)
URDF = '<robot name="r"><link name="base"/></robot>'


@pytest.fixture
def project(tmp_path: Path) -> Path:
    (tmp_path / "arm.xml").write_text(MJCF)
    (tmp_path / "arm.urdf").write_text(URDF)
    (tmp_path / "table.toml").write_text("a = [0.1]\nalpha = [0]\nd = [0]\n")
    return tmp_path


def _load(project: Path, text: str):
    (project / "arm.toml").write_text(text)
    return load_spec_file(project / "arm.toml")


def test_canonical_spec_holds_couplings_only_when_mimic(project: Path) -> None:
    plain = _load(project, 'mjcf = "arm.xml"\ntip = "b"\n').canonical()
    ignore = _load(project, 'mjcf = "arm.xml"\ntip = "b"\ncouplings = "ignore"\n').canonical()
    mimic = _load(project, 'mjcf = "arm.xml"\ntip = "b"\ncouplings = "mimic"\n').canonical()
    assert plain == ignore and "couplings" not in plain
    assert mimic == {**plain, "couplings": "mimic"}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            'mjcf = "arm.xml"\ntip = "b"\ncouplings = "mimc"\n',
            "option `couplings` in arm.toml is 'mimc'; did you mean 'mimic'? valid values are: "
            "'ignore', 'mimic'",
        ),
        (
            'mjcf = "arm.xml"\ntip = "b"\ncouplings = true\n',
            "option `couplings` in arm.toml must be a string, not a boolean",
        ),
        (
            'urdf = "arm.urdf"\ntip = "base"\ncouplings = "mimic"\n',
            "option `couplings` in arm.toml applies only to MJCF descriptions; `urdf` here is "
            "'arm.urdf'",
        ),
        (
            'dh = "table.toml"\ncouplings = "ignore"\n',
            "option `couplings` in arm.toml applies only to MJCF descriptions; `dh` here is "
            "'table.toml'",
        ),
        (
            'couplings = "mimic"\n[dh]\na = [0.1]\nalpha = [0]\nd = [0]\n',
            "option `couplings` in arm.toml applies only to MJCF descriptions; `dh` here is "
            "a table",
        ),
    ],
)
def test_bad_couplings_are_one_line(project: Path, text: str, message: str) -> None:
    with pytest.raises(SpecError) as caught:
        _load(project, text)
    assert str(caught.value) == message


def test_inline_robot_takes_couplings(project: Path) -> None:
    robot = {"name": "arm", "mjcf": "arm.xml", "tip": "b", "couplings": "mimic"}
    config = load_hook_config({"output": "pkg/models", "specs": [], "robots": [robot]}, project)
    assert config.robots[0].canonical()["couplings"] == "mimic"
