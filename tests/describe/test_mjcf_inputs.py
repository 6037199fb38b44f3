"""Every file MuJoCo reads is an input: a sub-model's include, edited, changes the model.

A main MJCF attaches a sub-model (``<asset><model file="arm/arm.xml">``) whose own
``<include file="deep.xml">`` sets a joint axis. ``deep.xml`` must be in SOURCES, the
manifest, the cache key and the sdist, and editing it must change the generated
module, from the cache or not.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.hatch.plugin import KinModelsBuildHook
from hatch_kinmodels.pipeline.cache import Cache
from hatch_kinmodels.pipeline.generate import generate_one, input_files
from hatch_kinmodels.spec import load_hook_config
from hatch_kinmodels.verify.checks import load_module_text
from tests.helpers import require
from tests.helpers.hooks import make_hook, run_initialize

require("mujoco")

MAIN = """<mujoco model="cell">
  <asset><model name="arm" file="arm/arm.xml"/></asset>
  <worldbody>
    <body name="stand" pos="0 0 0.1">
      <geom type="box" size="0.05 0.05 0.05" mass="2"/>
      <attach model="arm" body="link1" prefix="a_"/>
    </body>
  </worldbody>
</mujoco>
"""
ARM = """<mujoco model="arm">
  <include file="deep.xml"/>
  <worldbody>
    <body name="link1" pos="0 0 0.2">
      <joint name="j1" type="hinge" axis="0 0 1"/>
      <geom type="capsule" size="0.02" fromto="0 0 0 0.3 0 0" mass="1"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="j2" class="deep" type="hinge"/>
        <geom type="sphere" size="0.03" mass="0.5" pos="0.1 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
DEEP = '<mujoco><default><default class="deep"><joint axis="{axis}"/></default></default></mujoco>'


@pytest.fixture
def project(tmp_path: Path) -> Path:
    (tmp_path / "descriptions" / "arm").mkdir(parents=True)
    (tmp_path / "descriptions" / "cell.xml").write_text(MAIN)
    (tmp_path / "descriptions" / "arm" / "arm.xml").write_text(ARM)
    (tmp_path / "descriptions" / "arm" / "deep.xml").write_text(DEEP.format(axis="0 1 0"))
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "cell"\nversion = "1"\n')
    return tmp_path


CONFIG = {
    "output": "cell/models",
    "robots": [{"name": "cell", "mjcf": "descriptions/cell.xml", "tip": "a_link2"}],
}
FILES = ["descriptions/cell.xml", "descriptions/arm/arm.xml", "descriptions/arm/deep.xml"]


def hook(root: Path, target: str) -> KinModelsBuildHook:
    hook, _ = make_hook(root, CONFIG, target, distribution="cell")
    return hook


def test_sub_model_include_is_an_input_everywhere(project: Path, tmp_path_factory) -> None:
    (robot,) = load_hook_config(CONFIG, project).robots
    assert input_files(robot) == tuple(FILES)
    cache = Cache(tmp_path_factory.mktemp("cache"))
    first = generate_one(robot, cache)
    module = load_module_text("cell", first.text)
    assert [name for name, _ in module.SOURCES] == FILES
    # the sdist carries the deep file
    sdist = hook(project, "sdist")
    build_data = run_initialize(sdist)
    assert sorted(build_data["force_include"].values()) == sorted(FILES)
    # the manifest of a wheel lists it
    wheel = hook(project, "wheel")
    build_data = run_initialize(wheel)
    texts = {t: Path(s).read_text() for s, t in build_data["force_include"].items()}
    manifest = json.loads(texts["cell/models/_kinmodels.json"])
    assert [i["path"] for i in manifest["robots"]["cell"]["inputs"]] == FILES
    wheel.finalize("standard", build_data, "x.whl")

    # edit the deep file: the joint axis changes, and so does the model, cached or not
    (project / "descriptions" / "arm" / "deep.xml").write_text(DEEP.format(axis="1 0 0"))
    second = generate_one(robot, cache)
    assert not second.cached and second.text != first.text
    assert generate_one(robot, cache).cached  # the new entry is stored and used
    q = np.array([0.3, 0.8])
    before, after = load_module_text("a", first.text), load_module_text("b", second.text)
    J_before, J_after = before.jacobian(q), after.jacobian(q)
    np.testing.assert_allclose(J_before[3:, 1], _axis_in_base(before, q, (0, 1, 0)), atol=1e-12)
    np.testing.assert_allclose(J_after[3:, 1], _axis_in_base(after, q, (1, 0, 0)), atol=1e-12)


def _axis_in_base(module, q, axis) -> np.ndarray:
    """The second joint's axis in the base frame: the tip frame's rotation times the axis
    (the tip is the joint's own body, so the axis is fixed in it)."""
    return module.fk(q)[:3, :3] @ np.array(axis, dtype=float)


def test_include_resolves_like_mujoco(tmp_path: Path) -> None:
    """A nested include is read relative to the main file's folder first, then the including
    file's (measured on MuJoCo); only the file MuJoCo reads is an input."""
    import mujoco

    from hatch_kinmodels.describe.mjcf import walk_mjcf

    (tmp_path / "parts").mkdir()
    (tmp_path / "main.xml").write_text(
        '<mujoco><include file="parts/a.xml"/><worldbody><body name="b">'
        '<joint name="j" class="c"/><geom type="sphere" size="0.1" mass="1"/></body>'
        "</worldbody></mujoco>"
    )
    (tmp_path / "parts" / "a.xml").write_text('<mujoco><include file="b.xml"/></mujoco>')
    default = '<mujoco><default><default class="c"><joint axis="{}"/></default></default></mujoco>'
    (tmp_path / "parts" / "b.xml").write_text(default.format("0 1 0"))
    files = walk_mjcf(tmp_path / "main.xml", "main.xml").xml
    assert [p.relative_to(tmp_path).as_posix() for p in files] == [
        "main.xml",
        "parts/a.xml",
        "parts/b.xml",
    ]
    (tmp_path / "b.xml").write_text(default.format("1 0 0"))  # now one beside main.xml too
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "main.xml"))
    assert m.jnt_axis[0].tolist() == [1.0, 0.0, 0.0]  # MuJoCo reads the main folder's
    files = walk_mjcf(tmp_path / "main.xml", "main.xml").xml
    assert [p.relative_to(tmp_path).as_posix() for p in files] == [
        "main.xml",
        "parts/a.xml",
        "b.xml",
    ]
