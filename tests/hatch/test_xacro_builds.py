"""xacro robots through the build: every file xacro read in SOURCES, the manifest, the cache
key, the sdist and the editable check; an edit of any of them regenerates the model."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hatch_kinmodels.pipeline.cache import Cache
from hatch_kinmodels.pipeline.generate import generate_all, input_files
from hatch_kinmodels.spec import load_hook_config
from tests.helpers.hooks import error_of, install_editable, make_hook, run_initialize
from tests.helpers.robots import import_source
from tests.helpers.xacro_files import write_xacro_project

CONFIG = {
    "output": "xacro_robots/models",
    "packages": {
        "ur_style_description": "vendor/ur_style_description",
        "kuka_resources": "vendor/kuka_description/kuka_resources",
    },
}
UR = "vendor/ur_style_description"
UR5E_INPUTS = [
    f"{UR}/urdf/ur.urdf.xacro",
    f"{UR}/urdf/ur_macro.xacro",
    f"{UR}/urdf/inc/ur_common.xacro",
    f"{UR}/config/ur5e/physical_parameters.yaml",
    f"{UR}/config/ur5e/default_kinematics.yaml",
    f"{UR}/config/ur5e/joint_limits.yaml",
]
KR6_INPUTS = [
    "vendor/kuka_description/kuka_kr6/urdf/kr6r700sixx.xacro",
    "vendor/kuka_description/kuka_kr6/urdf/kr6r700sixx_macro.xacro",
    "vendor/kuka_description/kuka_resources/urdf/common_constants.xacro",
    "vendor/kuka_description/kuka_resources/urdf/common_materials.xacro",
    "vendor/kuka_description/kuka_resources/urdf/common_colours.xacro",
]


@pytest.fixture
def project(tmp_path) -> Path:
    return write_xacro_project(tmp_path / "proj", kuka=True)


@pytest.fixture
def cache_env(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DIR", str(folder))
    return folder


def robots(project: Path):
    return {r.name: r for r in load_hook_config(CONFIG, project).robots}


def test_inputs_are_every_file_xacro_read(project):
    specs = robots(project)
    assert list(input_files(specs["ur5e"])) == UR5E_INPUTS
    assert list(input_files(specs["kr6"])) == KR6_INPUTS


def test_a_robot_is_expanded_once_and_its_files_hashed_once(project, tmp_path, monkeypatch):
    """One robot's generation expands its xacro once (inputs, canonical spec and model all
    come from that expansion) and keeps its joint names, from the request, not the text."""
    from hatch_kinmodels.describe import xacro as xacro_module
    from hatch_kinmodels.pipeline.generate import generate_one

    calls = {"run": 0, "is_current": 0}
    run, is_current = xacro_module._Expansion.run, xacro_module.Expansion.is_current

    def counted(name, function):
        def wrapper(*args, **kwargs):
            calls[name] += 1
            return function(*args, **kwargs)

        return wrapper

    monkeypatch.setattr(xacro_module._Expansion, "run", counted("run", run))
    monkeypatch.setattr(xacro_module.Expansion, "is_current", counted("is_current", is_current))
    monkeypatch.setattr(xacro_module, "_MEMO", type(xacro_module._MEMO)())
    cache = Cache(tmp_path / "cache")
    spec = robots(project)["kr6"]
    generated = generate_one(spec, cache)
    assert calls == {"run": 1, "is_current": 0}
    module = import_source(generated.text, tmp_path / "kr6.py", "kr6")
    assert generated.joint_names == tuple(module.JOINT_NAMES) and len(module.JOINT_NAMES) == 6
    monkeypatch.setattr(xacro_module, "_MEMO", type(xacro_module._MEMO)())
    cached = generate_one(spec, cache)
    assert cached.cached and cached.joint_names == generated.joint_names
    assert calls == {"run": 2, "is_current": 0}


def test_wheel_manifest_and_sources(project, cache_env, tmp_path):
    hook, app = make_hook(project, CONFIG)
    assert any(d.startswith("xacro>=2.1") for d in hook.dependencies())
    build_data = run_initialize(hook)
    texts = {t: Path(s).read_text() for s, t in build_data["force_include"].items()}
    manifest = json.loads(texts["xacro_robots/models/_kinmodels.json"])["robots"]
    ur5e = manifest["ur5e"]
    assert [i["path"] for i in ur5e["inputs"]] == UR5E_INPUTS
    assert ur5e["spec"]["xacro"] == {"args": {"name": "ur5e", "ur_type": "ur5e"}}
    assert ur5e["spec"]["packages"] == {"ur_style_description": UR}
    assert manifest["kr6"]["spec"]["packages"] == {
        "kuka_kr6_support": "vendor/kuka_description/kuka_kr6",
        "kuka_resources": "vendor/kuka_description/kuka_resources",
    }
    module = import_source(texts["xacro_robots/models/ur5e.py"], tmp_path / "m.py", "xb_ur5e")
    assert [name for name, _ in module.SOURCES] == UR5E_INPUTS
    assert str(project) not in json.dumps(manifest)
    hook.finalize("standard", build_data, "x.whl")
    assert any("ur5e (vendor/ur_style_description/urdf/ur.urdf.xacro)" in m for m in app.info)


def test_sdist_includes_every_file_xacro_read(project):
    hook, _ = make_hook(project, CONFIG, target="sdist")
    assert hook.dependencies() == []
    included = sorted(run_initialize(hook)["force_include"].values())
    assert included == sorted(
        ["robot_specs/kr6.toml", "robot_specs/ur5e.toml", *UR5E_INPUTS, *KR6_INPUTS]
    )


@pytest.mark.parametrize("jobs", [1, pytest.param(2, marks=pytest.mark.seeds)])
def test_editing_any_file_read_regenerates(project, tmp_path, jobs):
    """Cached or not, in one process (--jobs 1) or in workers: an edit of a YAML file or an
    included macro regenerates; undoing it gets the first module back from the cache."""
    cache = Cache(tmp_path / "cache")
    specs = list(robots(project).values())
    first = generate_all(specs, cache=cache, jobs=jobs)
    assert not any(r.cached for r in first)
    again = generate_all(specs, cache=cache, jobs=jobs)
    assert all(r.cached for r in again) and [r.text for r in again] == [r.text for r in first]
    names = [r.name for r in first]
    edits = [
        (project / UR / "config/ur5e/default_kinematics.yaml", "d: 0.1625", "d: 0.17", "ur5e"),
        (project / UR / "urdf/inc/ur_common.xacro", 'effort="${', 'effort="${2 * ', "ur5e"),
        (project / KR6_INPUTS[2], 'value="0.017453292519943295"', 'value="0.01745"', "kr6"),
    ]
    for path, old, new, name in edits:
        index = names.index(name)
        original = path.read_text()
        assert old in original, (path, old)
        path.write_text(original.replace(old, new))
        changed = generate_all(specs, cache=cache, jobs=jobs)
        assert not changed[index].cached
        assert changed[index].inputs != first[index].inputs
        assert all(r.cached for i, r in enumerate(changed) if i != index)
        assert changed[index].text != first[index].text  # SOURCES at least
        path.write_text(original)
        undone = generate_all(specs, cache=cache, jobs=jobs)
        assert undone[index].cached and undone[index].text == first[index].text


def test_the_hook_refuses_packages_outside_the_root_saying_what_to_do(
    project, cache_env, tmp_path_factory, monkeypatch
):
    elsewhere = tmp_path_factory.mktemp("ros") / "ur_style_description"
    shutil.move(project / UR, elsewhere)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(elsewhere.parent))
    config = {"output": "xacro_robots/models"}
    (project / "robot_specs" / "ur5e.toml").write_text(
        (project / "robot_specs" / "ur5e.toml")
        .read_text()
        .replace("../vendor/ur_style_description", str(elsewhere).replace("\\", "/"))
    )
    hook, app = make_hook(project, config)
    message = error_of(hook, app)
    assert message.startswith("kinmodels: option `urdf` in robot_specs/ur5e.toml is the absolute")
    (project / "robot_specs" / "ur5e.toml").write_text(
        'name = "ur5e"\nurdf = "../local.urdf.xacro"\ntip = "tool0"\n'
        '[xacro]\nargs = { name = "u" }\n'
    )
    (project / "local.urdf.xacro").write_text(
        '<robot name="$(arg name)" xmlns:xacro="http://ros.org/wiki/xacro">'
        '<xacro:include filename="$(find ur_style_description)/urdf/ur.urdf.xacro"/></robot>'
    )
    (project / "robot_specs" / "kr6.toml").unlink()
    hook, app = make_hook(project, config)
    message = error_of(hook, app)
    assert message.startswith(
        "kinmodels: robot_specs/ur5e.toml: local.urdf.xacro uses "
        "package://ur_style_description/urdf/ur.urdf.xacro, which lies outside the project root; "
        "the build hook ships every file of a model in the sdist, so copy the file (or the ROS "
        "package it belongs to, mapped with `packages`) into the project"
    ), message


def test_an_unknown_package_names_it_and_the_spec(project, cache_env, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    (project / "robot_specs" / "kr6.toml").unlink()  # one robot: the first error is its own
    hook, app = make_hook(project, {"output": "xacro_robots/models"})
    message = error_of(hook, app)
    assert message.startswith(
        "kinmodels: robot_specs/ur5e.toml: robot 'ur5e': vendor/ur_style_description/urdf/"
        "ur.urdf.xacro: $(find ur_style_description): ROS package 'ur_style_description' is "
        "not known"
    ), message


def test_editable_warns_when_a_yaml_file_changes(project, cache_env, tmp_path):
    hook, _ = make_hook(project, CONFIG)
    build_data = run_initialize(hook, "editable")
    script = install_editable(hook, build_data, tmp_path / "site") + (
        "with warnings.catch_warnings(record=True) as w:\n"
        "    from xacro_robots.models import ur5e\n"
        "print(ur5e.NJ, len(w))\n"
        "for x in w: print(x.category.__name__, x.message)\n"
    )

    def run() -> list[str]:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        done = subprocess.run(
            [sys.executable, "-I", "-c", script], capture_output=True, text=True, env=env
        )
        assert done.returncode == 0, done.stderr
        return done.stdout.splitlines()

    assert run() == ["6 0"]
    limits = project / UR / "config/ur5e/joint_limits.yaml"
    limits.write_text(limits.read_text().replace("max_effort: 150.0", "max_effort: 151.0", 1))
    out = run()
    assert out[0] == "6 1"
    assert out[1].startswith("StaleModelWarning kinmodels: model xacro_robots.models.ur5e is stale")
    assert f"{limits} changed" in out[1]


def test_verify_compiles_the_expansion_with_mujoco(project):
    """``verify = true``: MuJoCo's model of the expanded document is the reference."""
    from hatch_kinmodels.verify.checks import verify_all

    specs = list(robots(project).values())
    for spec, result in zip(specs, generate_all(specs), strict=True):
        shown: list[str] = []
        verify_all(spec, result.text, display=shown.append)
        assert shown, spec.name
