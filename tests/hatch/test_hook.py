"""The build hook driven directly (no pip): files handed to hatchling, cache, errors, editable."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.describe.mjcf import MJCF
from hatch_kinmodels.errors import DescriptionError
from hatch_kinmodels.pipeline import generate as generate_mod
from hatch_kinmodels.pipeline.atomic import write_text_atomic
from hatch_kinmodels.pipeline.cache import Cache, cache_key
from hatch_kinmodels.pipeline.generate import generate_all
from hatch_kinmodels.pipeline.output import output_files, write_output
from hatch_kinmodels.spec import load_hook_config
from hatch_kinmodels.verify.checks import load_module_text, verify_all
from tests.helpers import snapshot
from tests.helpers.hooks import Aborted, error_of, install_editable, make_hook, run_initialize
from tests.helpers.projects import HOOK_CONFIG, MODEL_FILES, write_project

MUJOCO_REQUIREMENT = MJCF.requirements[0]


@pytest.fixture
def project(tmp_path) -> Path:
    return write_project(tmp_path / "proj")


class TestWheel:
    def test_files_handed_to_hatchling(self, project):
        hook, _ = make_hook(project)
        build_data = run_initialize(hook)
        targets = sorted(build_data["force_include"].values())
        assert targets == [f"demo_robots/models/{name}" for name in MODEL_FILES]
        temp = Path(hook._temp)
        for source in build_data["force_include"]:
            assert Path(source).parent == temp and Path(source).is_file()
        # nothing written into the source tree
        assert not (project / "demo_robots" / "models").exists()
        hook.finalize("standard", build_data, "x.whl")
        assert not temp.exists()

    def test_manifest_lists_every_input(self, project):
        hook, _ = make_hook(project)
        build_data = run_initialize(hook)
        texts = {t: Path(s).read_text() for s, t in build_data["force_include"].items()}
        manifest = json.loads(texts["demo_robots/models/_kinmodels.json"])
        robots = manifest["robots"]
        assert sorted(robots) == ["arm", "mj", "rp"]
        inputs = {name: [i["path"] for i in r["inputs"]] for name, r in robots.items()}
        assert inputs["arm"] == ["descriptions/arm.urdf"]
        assert inputs["mj"] == [
            "descriptions/mj.xml",
            "descriptions/mj_assets.xml",
            "descriptions/meshes/tet.obj",
        ]
        assert inputs["rp"] == []
        sha = robots["mj"]["inputs"][2]["sha256"]
        assert sha == generate_mod.file_sha256(project / "descriptions/meshes/tet.obj")
        assert robots["arm"]["spec"]["tcp"] == {"rpy": [0.0, 0.0, 0.0], "xyz": [0.0, 0.0, 0.05]}
        assert (
            robots["arm"]["module_sha256"]
            == generate_mod.hashlib.sha256(texts["demo_robots/models/arm.py"].encode()).hexdigest()
        )
        assert {"generator_version", "sympy_version"} <= robots["rp"].keys()
        assert robots["arm"]["spec_origin"] == "robot_specs/arm.toml"
        assert robots["rp"]["spec_origin"] == "pyproject.toml"
        for text in texts.values():
            assert str(project) not in text and "/tmp" not in text
        hook.finalize("standard", build_data, "")

    def test_init_lists_robots(self, project):
        hook, _ = make_hook(project)
        build_data = run_initialize(hook)
        folder = Path(hook._temp)
        sys.path.insert(0, str(folder.parent))
        try:
            init = load_module_text("init", (folder / "__init__.py").read_text())
        finally:
            sys.path.remove(str(folder.parent))
        assert init.ROBOTS == ("arm", "mj", "rp")
        assert init.__all__ == ["ROBOTS", "arm", "mj", "rp"]
        hook.finalize("standard", build_data, "")

    def test_progress_one_line_per_robot_then_cached(self, project, fresh_cache, monkeypatch):
        monkeypatch.setenv("HATCH_KINMODELS_JOBS", "2")  # the robots generate in workers
        hook, app = make_hook(project)
        hook.finalize("standard", run_initialize(hook), "")
        lines = [line for line in app.info if line.startswith("kinmodels: ") and " s, " in line]
        assert sorted(lines, key=lambda s: s.split()[1])[0].startswith(
            "kinmodels: arm (descriptions/arm.urdf) "
        )
        assert len(lines) == 3 and all(line.endswith(", generated") for line in lines)
        hook, app = make_hook(project)
        hook.finalize("standard", run_initialize(hook), "")
        lines = [line for line in app.info if " s, " in line]
        assert len(lines) == 3 and all(line.endswith(", cached") for line in lines)
        assert any(line.startswith("kinmodels: rp (dh in pyproject.toml) ") for line in lines)

    def test_own_init_is_kept(self, project):
        (project / "demo_robots" / "models").mkdir()
        (project / "demo_robots" / "models" / "__init__.py").write_text("# mine\n")
        hook, _ = make_hook(project)
        build_data = run_initialize(hook)
        assert "demo_robots/models/__init__.py" not in build_data["force_include"].values()
        assert "demo_robots/models/arm.py" in build_data["force_include"].values()
        hook.finalize("standard", build_data, "")

    def test_own_init_under_sources(self, tmp_path):
        project = write_project(tmp_path / "src-layout")
        shutil.move(project / "demo_robots", project / "src" / "demo_robots")
        (project / "src" / "demo_robots" / "models").mkdir()
        (project / "src" / "demo_robots" / "models" / "__init__.py").write_text("")
        hook, _ = make_hook(project, sources={"src/": ""})
        build_data = run_initialize(hook)
        assert "demo_robots/models/__init__.py" not in build_data["force_include"].values()
        hook.finalize("standard", build_data, "")

    def test_other_targets_do_nothing(self, project):
        hook, app = make_hook(project, target="binary")
        assert run_initialize(hook) == {"force_include": {}}
        assert app.info == ["kinmodels: nothing to do for build target `binary`"]


class TestWarnings:
    def test_shown_once_per_build_also_when_cached(self, project, fresh_cache):
        urdf = project / "descriptions" / "arm.urdf"
        urdf.write_text(urdf.read_text().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 2"/>'))
        for state in ("generated", "cached"):
            hook, app = make_hook(project)
            hook.finalize("standard", run_initialize(hook), "")
            assert any(line.endswith(f"s, {state}") for line in app.info)
            (warning,) = app.warnings
            assert warning.startswith("kinmodels: arm: ") and "'elbow'" in warning

    def test_mujoco_warnings_are_warnings_not_a_log_file(self, project, tmp_path, monkeypatch):
        xml = project / "descriptions" / "mj.xml"  # two hinges on one axis: singular inertia
        hinge = '<joint name="h1" axis="0 0 1"/>'
        xml.write_text(xml.read_text().replace(hinge, hinge + '<joint axis="0 0 1"/>'))
        monkeypatch.chdir(tmp_path)
        robots = [r for r in load_hook_config(HOOK_CONFIG, project).robots if r.name == "mj"]
        (result,) = generate_all(robots)
        assert any(
            w.startswith("MuJoCo: Inertia matrix is too close to singular") for w in result.warnings
        )
        assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
        assert not (project / "MUJOCO_LOG.TXT").exists()


class TestSdist:
    def test_specs_and_inputs_included(self, project):
        hook, _ = make_hook(project, target="sdist")
        build_data = run_initialize(hook)
        expected = [
            "descriptions/arm.urdf",
            "descriptions/meshes/tet.obj",
            "descriptions/mj.xml",
            "descriptions/mj_assets.xml",
            "robot_specs/arm.toml",
            "robot_specs/mj.toml",
        ]
        assert build_data["force_include"] == {str(project / rel): rel for rel in expected}
        assert hook._temp is None


class TestDependencies:
    def test_mjcf_needs_mujoco(self, project):
        hook, _ = make_hook(project)
        assert hook.dependencies() == [MUJOCO_REQUIREMENT]

    def test_urdf_and_dh_only(self, project):
        (project / "robot_specs" / "mj.toml").unlink()
        hook, _ = make_hook(project)
        assert hook.dependencies() == []

    def test_verify_needs_mujoco(self, project):
        (project / "robot_specs" / "mj.toml").unlink()
        hook, _ = make_hook(project, {**HOOK_CONFIG, "verify": True})
        assert hook.dependencies() == [MUJOCO_REQUIREMENT]

    def test_c_robots_need_numpy_2_headers(self, project):
        (project / "robot_specs" / "mj.toml").unlink()
        hook, _ = make_hook(project, {**HOOK_CONFIG, "backend": "c"})
        assert hook.dependencies() == ["numpy>=2"]
        one = {**HOOK_CONFIG, "robots": [{**HOOK_CONFIG["robots"][0], "backend": "c"}]}
        assert make_hook(project, one)[0].dependencies() == ["numpy>=2"]
        sdist, _ = make_hook(project, {**HOOK_CONFIG, "backend": "c"}, target="sdist")
        assert sdist.dependencies() == []

    def test_sdist_needs_nothing(self, project):
        hook, _ = make_hook(project, {**HOOK_CONFIG, "verify": True}, target="sdist")
        assert hook.dependencies() == []

    def test_bad_config_aborts(self, project):
        hook, app = make_hook(project, {"output": 3})
        with pytest.raises(Aborted):
            hook.dependencies()
        assert app.aborted == [
            "kinmodels: pyproject.toml: option `output` of build hook `kinmodels` must be a "
            "string, not an integer"
        ]


class TestErrors:
    def test_spec_error(self, project):
        (project / "robot_specs" / "arm.toml").write_text('bsae = "x"\n')
        hook, app = make_hook(project)
        assert error_of(hook, app) == (
            "kinmodels: unknown key `bsae` in robot_specs/arm.toml; did you mean `base`?"
        )

    def test_unknown_tip(self, project):
        text = (project / "robot_specs" / "arm.toml").read_text()
        (project / "robot_specs" / "arm.toml").write_text(text.replace('"hand"', '"hnad"'))
        hook, app = make_hook(project)
        message = error_of(hook, app)
        assert message.startswith("kinmodels: robot_specs/arm.toml: option `tip` of robot 'arm': ")
        assert "'hnad'" in message and "hand" in message

    def test_base_not_above_tip(self, project):
        text = (project / "robot_specs" / "arm.toml").read_text()
        (project / "robot_specs" / "arm.toml").write_text(text + 'base = "fore"\n')
        (project / "robot_specs" / "arm.toml").write_text(
            text.replace('tip = "hand"', 'tip = "upper"\nbase = "fore"')
        )
        hook, app = make_hook(project)
        message = error_of(hook, app)
        assert "robot_specs/arm.toml: option `tip` of robot 'arm'" in message
        assert "is not below link 'fore'" in message

    def test_xml_that_does_not_parse(self, project):
        (project / "descriptions" / "arm.urdf").write_text("<robot><link name='a'></robot>")
        hook, app = make_hook(project)
        message = error_of(hook, app)
        assert message.startswith("kinmodels: robot_specs/arm.toml: robot 'arm': ")
        assert "descriptions/arm.urdf" in message

    def test_mjcf_mujoco_will_not_compile(self, project):
        (project / "descriptions" / "meshes" / "tet.obj").unlink()
        hook, app = make_hook(project)
        message = error_of(hook, app)
        assert "robot_specs/mj.toml" in message and "tet.obj" in message

    def test_internal_error_is_one_line(self, project, monkeypatch):
        def broken(spec, cache=None, **kwargs):
            raise ZeroDivisionError("boom\n  second line")

        monkeypatch.setattr(generate_mod, "generate_one", broken)  # one process: jobs=1
        hook, app = make_hook(project)
        message = error_of(hook, app)
        assert message.startswith(
            "kinmodels: internal error: ZeroDivisionError: boom second line (set "
        )

    def test_debug_env_reraises(self, project, monkeypatch):
        monkeypatch.setattr(generate_mod, "generate_one", lambda s, c=None, **kw: 1 / 0)
        monkeypatch.setenv("HATCH_KINMODELS_DEBUG", "1")
        hook, _ = make_hook(project)
        with pytest.raises(ZeroDivisionError):
            run_initialize(hook)
        assert hook._temp is None

    def test_failed_generation_leaves_cache_and_output_alone(self, project, tmp_path, fresh_cache):
        # robots generate in spec order (arm, mj, rp): arm generates, then mj fails
        (project / "descriptions" / "meshes" / "tet.obj").unlink()
        hook, app = make_hook(project)
        assert "robot_specs/mj.toml" in error_of(hook, app)
        assert snapshot(fresh_cache) == {}  # arm generated, but nothing was stored
        out = tmp_path / "out"
        out.mkdir()
        (out / "keep.py").write_text("old\n")
        config = load_hook_config(HOOK_CONFIG, project)
        cache = Cache(fresh_cache / "modules")
        with pytest.raises(DescriptionError, match=r"tet\.obj"):
            write_output(out, output_files(generate_all(config.robots, cache=cache)))
        assert snapshot(fresh_cache) == {}
        assert [p.name for p in out.iterdir()] == ["keep.py"]
        (arm,) = generate_all(config.robots[:1], cache=cache)  # the cache does work
        assert not arm.cached and len(snapshot(fresh_cache)) == 1


class TestCache:
    def test_corrupt_entry_is_regenerated(self, project, tmp_path):
        cache = Cache(tmp_path / "c")
        config = load_hook_config(HOOK_CONFIG, project)
        robot = config.robots[0]
        assert robot.name == "arm"
        (first,) = generate_all([robot], cache=cache)
        assert not first.cached
        (hit,) = generate_all([robot], cache=cache)
        assert hit.cached and hit.text == first.text
        (entry,) = (tmp_path / "c").rglob("*.json")
        entry.write_text(entry.read_text()[:-40])
        (again,) = generate_all([robot], cache=cache)
        assert not again.cached and again.text == first.text
        assert Cache(tmp_path / "c").get(cache_key(robot.canonical(), again.inputs)) == first.text

    def test_edited_module_text_in_cache_is_refused(self, tmp_path):
        cache = Cache(tmp_path)
        cache.put("ab" * 32, "x = 1\n")
        (entry,) = tmp_path.rglob("*.json")
        data = json.loads(entry.read_text())
        data["module"] = "import os; os.system('echo hacked')\n"
        entry.write_text(json.dumps(data))
        assert cache.get("ab" * 32) is None
        assert not entry.exists()

    def test_key_changes_with_inputs(self, project):
        config = load_hook_config(HOOK_CONFIG, project)
        arm = config.robots[0]
        key = cache_key(arm.canonical(), generate_mod.hashed_inputs(arm))
        path = project / "descriptions" / "arm.urdf"
        path.write_text(path.read_text().replace('value="2.0"', 'value="2.5"'))
        assert cache_key(arm.canonical(), generate_mod.hashed_inputs(arm)) != key


class TestAtomic:
    def test_failed_replace_keeps_old_file(self, tmp_path, monkeypatch):
        target = tmp_path / "m.py"
        target.write_text("old\n")

        def fail(src, dst):
            raise OSError("disk full")

        monkeypatch.setattr(os, "replace", fail)
        with pytest.raises(OSError):
            write_text_atomic(target, "new\n")
        assert target.read_text() == "old\n"
        assert [p.name for p in tmp_path.iterdir()] == ["m.py"]

    def test_writes_lf_utf8(self, tmp_path):
        write_text_atomic(tmp_path / "a" / "b.py", "x = 'é'\n")
        assert (tmp_path / "a" / "b.py").read_bytes() == "x = 'é'\n".encode()


class TestDeterminism:
    def test_same_bytes_from_other_folder_and_spec_path(self, tmp_path):
        one = write_project(tmp_path / "one")
        two = write_project(tmp_path / "deeper" / "two")
        config_one = load_hook_config(HOOK_CONFIG, one)
        config_two = load_hook_config(HOOK_CONFIG, str(two / "robot_specs" / ".."))
        files_one = output_files(generate_all(config_one.robots, cache=None))
        old = Path.cwd()
        os.chdir(two / "descriptions")
        try:
            files_two = output_files(generate_all(config_two.robots, cache=None, jobs=2))
        finally:
            os.chdir(old)
        assert files_one == files_two
        for text in files_one.values():
            assert str(tmp_path) not in text

    def test_parallel_keeps_spec_order(self, project):
        robots = load_hook_config(HOOK_CONFIG, project).robots
        seen: list[str] = []
        results = generate_all(robots, jobs=3, on_done=lambda r: seen.append(r.name))
        assert [r.name for r in results] == [r.name for r in robots] == ["arm", "mj", "rp"]
        assert sorted(seen) == ["arm", "mj", "rp"]


class TestVerify:
    def test_verify_passes_and_reports(self, project):
        hook, app = make_hook(project, {**HOOK_CONFIG, "verify": True})
        hook.finalize("standard", run_initialize(hook), "")
        verified = [line for line in app.info if line.startswith("kinmodels: verified ")]
        assert [line.split()[2] for line in verified] == ["arm", "mj", "rp"]
        assert "against MuJoCo" in verified[0] and "closed-form DH" in verified[2]

    @pytest.mark.parametrize("name", ["arm", "mj", "rp"])
    def test_tampered_module_fails_naming_robot(self, project, name):
        robots = {r.name: r for r in load_hook_config(HOOK_CONFIG, project).robots}
        (result,) = generate_all([robots[name]])
        text = result.text + (
            "\n_fk_good = fk\ndef fk(q):\n    T = _fk_good(q)\n    T[0, 3] += 1e-6\n    return T\n"
        )
        with pytest.raises(
            DescriptionError, match=rf"verify: robot '{name}': pose differs .* 1e-06"
        ):
            verify_all(robots[name], text)

    def test_tampered_gravity_names_joint(self, project):
        robots = {r.name: r for r in load_hook_config(HOOK_CONFIG, project).robots}
        (result,) = generate_all([robots["mj"]])
        text = result.text + (
            "\n_g_good = gravity\n"
            "def gravity(q, load=0.0, com=(0.0, 0.0, 0.0)):\n"
            "    g = _g_good(q, load, com)\n"
            "    g[1] *= 1.001\n"
            "    return g\n"
        )
        with pytest.raises(
            DescriptionError, match=r"robot 'mj': gravity torque, joint 'h2' differs"
        ):
            verify_all(robots["mj"], text)

    def test_dh_reference_matches_numeric_model(self, project):
        """The closed-form DH reference agrees with RobotModel's numeric FK (two codes)."""
        from hatch_kinmodels.pipeline.generate import load_model
        from hatch_kinmodels.verify.checks import dh_reference

        (rp,) = [r for r in load_hook_config(HOOK_CONFIG, project).robots if r.name == "rp"]
        model = load_model(rp)
        rng = np.random.default_rng(3)
        for q in rng.uniform(-1, 1, (4, 2)):
            T, _, _ = dh_reference(rp, q)
            poses = model.link_poses({"joint1": q[0], "joint2": q[1]})
            np.testing.assert_allclose(T, poses["tool"], atol=1e-12)


class TestEditable:
    def test_also_into_force_include_editable_when_another_hook_set_it(self, project):
        hook, _ = make_hook(project)
        build_data: dict = {"force_include": {}, "force_include_editable": {"/x/y.py": "y.py"}}
        hook.initialize("editable", build_data)
        ours = dict(build_data["force_include"])
        assert build_data["force_include_editable"] == {"/x/y.py": "y.py", **ours}
        hook.finalize("editable", build_data, "")

    def test_files_and_import_hook(self, project, tmp_path):
        hook, _ = make_hook(project)
        build_data = run_initialize(hook, "editable")
        targets = sorted(build_data["force_include"].values())
        support = "_kinmodels_demo_robots"
        assert targets == sorted(
            [f"{support}.pth", f"{support}/__init__.py", f"{support}/_editable.json"]
            + [f"{support}/models/{name}" for name in MODEL_FILES]
        )
        site = tmp_path / "site"
        script = install_editable(hook, build_data, site) + (
            "with warnings.catch_warnings(record=True) as w:\n"
            "    from demo_robots.models import arm, ROBOTS\n"
            "    import demo_robots.models.mj as mj\n"
            "print(ROBOTS, arm.NJ, mj.NJ, len(w))\n"
            "for x in w: print('WARNING', x.category.__name__, x.message)\n"
        )

        def run() -> str:
            env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
            done = subprocess.run(
                [sys.executable, "-I", "-c", script], capture_output=True, text=True, env=env
            )
            assert done.returncode == 0, done.stderr
            return done.stdout

        assert run() == "('arm', 'mj', 'rp') 2 2 0\n"
        config = json.loads((site / f"{support}/_editable.json").read_text())
        arm_inputs = [path for path, _ in config["modules"]["demo_robots.models.arm"]["inputs"]]
        assert arm_inputs == [
            str(project / "descriptions" / "arm.urdf"),
            str(project / "robot_specs" / "arm.toml"),
        ]
        urdf = project / "descriptions" / "arm.urdf"
        urdf.write_text(urdf.read_text().replace('value="2.0"', 'value="2.5"'))
        out = run().splitlines()
        assert out[0] == "('arm', 'mj', 'rp') 2 2 1"
        assert out[1].startswith(
            "WARNING StaleModelWarning kinmodels: model demo_robots.models.arm"
        )
        assert f"is stale: {urdf} changed" in out[1]
        assert f"regenerate with `pip install -e {project}`" in out[1]


class TestModuleContents:
    def test_hostile_description_is_data(self, project, tmp_path):
        marker = tmp_path / "pwned"
        hostile = f'x"""\nimport os; open({str(marker)!r}, "w")\n\'\'\'\\ é\n'
        robot = {
            "name": "h",
            "description": hostile,
            "urdf": "descriptions/arm.urdf",
            "tip": "hand",
        }
        config = load_hook_config({**HOOK_CONFIG, "robots": [robot]}, project)
        h = [r for r in config.robots if r.name == "h"]
        (result,) = generate_all(h)
        module = load_module_text("h", result.text)
        assert hostile == module.DESCRIPTION
        assert not marker.exists()

    def test_model_kinds(self, project):
        rp = HOOK_CONFIG["robots"][0]
        robots = [
            {**rp, "name": "kin", "models": ["kinematics"]},
            {**rp, "name": "grav", "models": ["gravity"]},
        ]
        config = load_hook_config({**HOOK_CONFIG, "robots": robots}, project)
        results = {
            r.name: r for r in generate_all([r for r in config.robots if r.source.format == "dh"])
        }
        kin = load_module_text("kin", results["kin"].text)
        grav = load_module_text("grav", results["grav"].text)
        assert hasattr(kin, "fk") and not hasattr(kin, "gravity")
        assert hasattr(grav, "gravity") and not hasattr(grav, "fk")
        for robot in config.robots:
            if robot.source.format == "dh":
                verify_all(robot, results[robot.name].text)


def test_own_init_under_sources_is_found_by_path_not_by_prefix(tmp_path):
    """``sources = {"lib/": "demo"}`` maps ``lib/robots`` to ``demo/robots``, not to
    ``demo_robots``: the output ``demo_robots/models`` is not below ``demo``."""
    project = write_project(tmp_path / "prefix")
    (project / "lib" / "_robots" / "models").mkdir(parents=True)
    (project / "lib" / "_robots" / "models" / "__init__.py").write_text("# not the package's\n")
    hook, _ = make_hook(project, sources={"lib/": "demo"})
    build_data = run_initialize(hook)
    assert "demo_robots/models/__init__.py" in build_data["force_include"].values()
    hook.finalize("standard", build_data, "")
