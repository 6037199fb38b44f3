"""The versions of what reads a description (MuJoCo for MJCF, xacro for xacro) are in the
cache key and the manifest: an MJCF model is what MuJoCo's compiler makes of the file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hatch_kinmodels.describe import base
from hatch_kinmodels.pipeline.cache import Cache
from hatch_kinmodels.pipeline.generate import generate_one
from hatch_kinmodels.pipeline.output import manifest_text
from hatch_kinmodels.spec import load_spec_file
from tests.helpers import require

MJCF = """<mujoco model="one">
  <worldbody><body name="link" pos="0 0 0.1">
    <joint name="j" type="hinge" axis="0 0 1"/>
    <geom type="sphere" size="0.05" mass="1" pos="0.2 0 0"/>
  </body></worldbody>
</mujoco>
"""
XACRO = """<robot name="one" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="length" value="0.5"/>
  <link name="base"/><link name="tool"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="tool"/>
    <origin xyz="${length} 0 0"/></joint>
</robot>
"""
URDF = XACRO.replace("${length}", "0.5")


def _spec(tmp_path: Path, key: str, file: str, text: str):
    (tmp_path / file).write_text(text)
    (tmp_path / "one.toml").write_text(
        f'{key} = "{file}"\ntip = "{"link" if key == "mjcf" else "tool"}"\n'
    )
    return load_spec_file(tmp_path / "one.toml")


def _fake_versions(monkeypatch: pytest.MonkeyPatch, versions: dict[str, str]) -> None:
    real = base.distribution_version
    monkeypatch.setattr(base, "distribution_version", lambda name: versions.get(name) or real(name))


def test_mujoco_version_is_in_the_cache_key_and_the_manifest(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mujoco = require("mujoco")
    robot = _spec(tmp_path, "mjcf", "one.xml", MJCF)
    cache = Cache(tmp_path / "cache")
    first = generate_one(robot, cache)
    assert first.versions == (("mujoco", mujoco.__version__),)
    entry = json.loads(manifest_text([first]))["robots"]["one"]
    assert entry["dependency_versions"] == {"mujoco": mujoco.__version__}
    assert generate_one(robot, cache).cached

    _fake_versions(monkeypatch, {"mujoco": "0.0.1"})
    other = generate_one(robot, cache)
    assert other.key != first.key
    assert not other.cached  # another MuJoCo is not served this one's module
    assert json.loads(manifest_text([other]))["robots"]["one"]["dependency_versions"] == {
        "mujoco": "0.0.1"
    }


def test_xacro_version_is_in_the_cache_key_and_the_manifest(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    require("xacro")
    from importlib.metadata import version

    robot = _spec(tmp_path, "urdf", "one.urdf.xacro", XACRO)
    first = generate_one(robot)
    recorded = dict(first.versions)
    assert recorded == {"xacro": version("xacro"), "PyYAML": version("PyYAML")}
    assert json.loads(manifest_text([first]))["robots"]["one"]["dependency_versions"] == recorded
    _fake_versions(monkeypatch, {"xacro": "2.1.99"})
    assert generate_one(robot).key != first.key


def test_a_urdf_robot_depends_on_no_distribution(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    robot = _spec(tmp_path, "urdf", "one.urdf", URDF)
    first = generate_one(robot)
    assert first.versions == ()
    assert "dependency_versions" not in json.loads(manifest_text([first]))["robots"]["one"]
    _fake_versions(monkeypatch, {"mujoco": "0.0.1", "xacro": "2.1.99"})
    assert generate_one(robot).key == first.key


def test_a_missing_distribution_has_a_version_string() -> None:
    assert base.distribution_version("no-such-distribution-kinmodels") == "not installed"
