"""The C backend's build: compiler discovery, reproducible extensions, cache keys, the hook.

Driven directly (no pip): the toolchain and its one-line errors, byte-identical
extensions, the cache keyed on the toolchain, the hook's platform wheel (tag, files,
manifest), the editable files, ``verify = true`` on compiled functions, the spec key and
the CLI's ``--backend``.
"""

from __future__ import annotations

import base64
import dataclasses
import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.emit import emit_sources, get_backend
from hatch_kinmodels.emit.backends import extension_name
from hatch_kinmodels.errors import DescriptionError, SpecError
from hatch_kinmodels.pipeline import toolchain as compile_module
from hatch_kinmodels.pipeline.cache import Cache, cache_key
from hatch_kinmodels.pipeline.generate import generate_all, generate_one
from hatch_kinmodels.pipeline.toolchain import (
    FLAGS,
    NUMPY_DEFINES,
    NUMPY_MIN_HEADERS,
    CompilerError,
    compile_extension,
    find_toolchain,
    wheel_tag,
)
from hatch_kinmodels.spec import load_hook_config, load_spec_file
from hatch_kinmodels.verify.checks import load_generated, verify_all
from tests.helpers.hooks import error_of, make_hook, run_initialize
from tests.helpers.projects import HOOK_CONFIG, write_project
from tests.helpers.robots import random_model

C_CONFIG = {**HOOK_CONFIG, "backend": "c"}
"""The demo project with every robot compiled (the hook table's default)."""


@pytest.fixture(scope="module")
def source() -> str:
    model, base, tip = random_model(5, n=3, branches=1)
    return emit_sources(ModelRequest("r3", model, base, tip), "c")[1]


@pytest.fixture
def cache_env(tmp_path, monkeypatch) -> Path:
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


@pytest.fixture
def project(tmp_path) -> Path:
    return write_project(tmp_path / "proj")


# -- the toolchain -------------------------------------------------------------------------


def test_toolchain_is_the_platform_compiler_with_the_fixed_flags(monkeypatch):
    monkeypatch.delenv("CC", raising=False)
    toolchain = find_toolchain()
    configured = (sysconfig.get_config_var("CC") or "cc").split()[0]
    assert toolchain.command == (configured,)
    assert toolchain.flags[: len(FLAGS)] == FLAGS
    assert "-ffp-contract=off" in FLAGS and "-O2" in FLAGS
    assert not any("march" in f or "fast-math" in f for f in toolchain.flags)
    assert toolchain.version and toolchain.target
    if sys.version_info >= (3, 11):
        assert toolchain.abi == "abi3" and toolchain.suffix == ".abi3.so"
        assert wheel_tag(toolchain).startswith("cp311-abi3-")
    else:
        assert wheel_tag(toolchain).startswith("cp310-cp310-")


@pytest.mark.parametrize("cc", ["/nonexistent/bin/cc", "no-such-compiler-here"])
def test_missing_compiler_is_one_line_saying_what_to_install(cc, monkeypatch):
    monkeypatch.setenv("CC", cc)
    with pytest.raises(CompilerError) as info:
        find_toolchain()
    message = str(info.value)
    assert "\n" not in message and cc in message and "apt install gcc" in message
    assert "pip install ziglang" in message  # a compiler from PyPI (see the README)


def test_a_compiler_that_does_not_run_is_one_line(tmp_path, monkeypatch):
    broken = tmp_path / "cc"
    broken.write_text("#!/bin/sh\nexit 3\n")
    broken.chmod(0o755)
    monkeypatch.setenv("CC", str(broken))
    with pytest.raises(CompilerError, match="does not run") as info:
        find_toolchain()
    assert "\n" not in str(info.value)


def test_cc_words_are_kept(monkeypatch):
    monkeypatch.setenv("CC", "env gcc")
    assert find_toolchain().command == ("env", "gcc")


def test_numpy_headers_are_the_environments_and_keyed_by_version_and_hash(monkeypatch):
    monkeypatch.delenv("CC", raising=False)
    toolchain = find_toolchain()
    assert toolchain.numpy == np.__version__ and toolchain.numpy_include == np.get_include()
    assert set(NUMPY_DEFINES) <= set(toolchain.flags)
    assert "-DNPY_TARGET_VERSION=NPY_1_24_API_VERSION" in NUMPY_DEFINES  # the plugin's numpy
    arguments = toolchain.arguments("a.c", "a.so")
    assert f"-I{np.get_include()}" in arguments
    key, manifest = toolchain.key(), toolchain.manifest()
    assert key["numpy"] == manifest["numpy"] == np.__version__
    assert len(key["numpy_sha256"]) == 64
    for record in (key, manifest):  # the headers' identity, never their folder
        assert np.get_include() not in json.dumps(record)
    assert (f"numpy>={NUMPY_MIN_HEADERS}",) == get_backend("c").requirements  # dependencies()


@pytest.mark.parametrize("version", ["1.26.4", "1.24.0", "1.99.0rc1", "unknown"])
def test_numpy_older_than_2_is_one_line(version, monkeypatch):
    include = np.get_include()
    monkeypatch.setattr(compile_module, "_numpy_headers", lambda: (version, include))
    monkeypatch.delenv("CC", raising=False)
    compile_module._find_toolchain.cache_clear()
    try:
        with pytest.raises(CompilerError) as info:
            find_toolchain()
    finally:
        compile_module._find_toolchain.cache_clear()
    message = str(info.value)
    assert "\n" not in message and f"numpy {version}" in message
    assert "NumPy >= 2" in message and "numpy>=2" in message and 'backend = "python"' in message


def test_numpy_2_or_later_is_taken(monkeypatch):
    include = np.get_include()
    monkeypatch.setattr(compile_module, "_numpy_headers", lambda: ("2.0.0rc1", include))
    monkeypatch.delenv("CC", raising=False)
    compile_module._find_toolchain.cache_clear()
    try:
        assert find_toolchain().numpy == "2.0.0rc1"
    finally:
        compile_module._find_toolchain.cache_clear()


# -- the extension -------------------------------------------------------------------------


@pytest.mark.compiler  # the inner loop keeps the hook's platform wheel
def test_two_builds_are_byte_identical_and_hold_no_path(source, monkeypatch):
    monkeypatch.delenv("CC", raising=False)
    toolchain = find_toolchain()
    first = compile_extension(toolchain, "_kinmodels_r3", source)
    second = compile_extension(toolchain, "_kinmodels_r3", source)
    assert first == second
    for text in (b"/tmp", b"hatch-kinmodels-cc", str(Path.cwd()).encode(), b"r3.c"):
        assert text not in first
    for folder in (toolchain.include, toolchain.numpy_include, sys.prefix, sys.base_prefix):
        assert folder.encode() not in first  # the header folders reach no binary


def test_generated_code_compiles_without_a_warning(source, tmp_path):
    """-Wall -Wextra (the fixed flags) plus -Werror: the compiler says nothing."""
    toolchain = find_toolchain()
    (tmp_path / "r3.c").write_text(source)
    command = [*toolchain.arguments("r3.c", "r3" + toolchain.suffix), "-Werror"]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert done.returncode == 0 and done.stderr == "" and done.stdout == ""


def test_a_compiler_error_is_one_line(monkeypatch):
    with pytest.raises(CompilerError, match="failed on extension _kinmodels_bad") as info:
        compile_extension(find_toolchain(), "_kinmodels_bad", "this is not C;\n")
    assert "\n" not in str(info.value)


# -- the cache -----------------------------------------------------------------------------


def test_cache_keys_on_the_toolchain(source):
    toolchain = find_toolchain()
    spec, inputs = {"name": "r3", "backend": "c"}, (("a.urdf", "0" * 64),)
    keys = {
        cache_key(spec, inputs),
        cache_key(spec, inputs, toolchain.key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, flags=("-O1",)).key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, version_sha256="1" * 64).key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, platform="other").key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, limited_api=None).key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, command=("clang",)).key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, numpy="2.0.0").key()),
        cache_key(spec, inputs, dataclasses.replace(toolchain, numpy_sha256="2" * 64).key()),
    }
    assert len(keys) == 9
    elsewhere = dataclasses.replace(toolchain, numpy_include="/elsewhere/numpy/include")
    assert cache_key(spec, inputs, elsewhere.key()) == cache_key(spec, inputs, toolchain.key())


@pytest.mark.compiler  # the inner loop keeps the hook's platform wheel
def test_cached_extension_is_reused_and_a_corrupt_one_rebuilt(project, tmp_path):
    cache = Cache(tmp_path / "cache")
    spec = dataclasses.replace(
        load_spec_file(project / "robot_specs/arm.toml", root=project), backend="c"
    )
    first = generate_one(spec, cache)
    assert not first.cached and first.extension and first.compile_seconds > 0
    again = generate_one(spec, cache)
    assert again.cached and again.extension == first.extension and again.text == first.text
    (entry,) = (tmp_path / "cache").rglob("*.json")
    data = json.loads(entry.read_text())
    binary = bytearray(base64.b64decode(data["extension"]))
    binary[len(binary) // 2] ^= 0xFF  # (its last bytes may be zeros: change one inside)
    data["extension"] = base64.b64encode(bytes(binary)).decode("ascii")
    entry.write_text(json.dumps(data))
    rebuilt = generate_one(spec, cache)
    assert not rebuilt.cached and rebuilt.extension == first.extension
    python = generate_one(load_spec_file(project / "robot_specs/arm.toml", root=project), cache)
    assert not python.cached and python.extension is None and python.backend == "python"


# -- the hook --------------------------------------------------------------------------------


def test_hook_makes_a_platform_wheel_with_extensions_beside_the_modules(project, cache_env):
    hook, app = make_hook(project, C_CONFIG)
    build_data = run_initialize(hook)
    toolchain = find_toolchain()
    assert build_data["pure_python"] is False and build_data["tag"] == wheel_tag(toolchain)
    targets = sorted(build_data["force_include"].values())
    for name in ("arm", "mj", "rp"):
        assert f"demo_robots/models/{name}.py" in targets
        assert f"demo_robots/models/{extension_name(name)}{toolchain.suffix}" in targets
    files = {t: Path(s) for s, t in build_data["force_include"].items()}
    manifest = json.loads(files["demo_robots/models/_kinmodels.json"].read_text())
    for name, entry in manifest["robots"].items():
        assert entry["backend"] == "c" and entry["spec"]["backend"] == "c"
        ext = entry["extension"]
        assert ext["file"] == f"{extension_name(name)}{toolchain.suffix}"
        assert ext["compiler"] == toolchain.version and ext["flags"] == list(toolchain.flags)
        assert ext["abi"] == toolchain.abi and ext["numpy"] == np.__version__
    assert any("C compiler" in line for line in app.info)
    assert any(f"platform wheel {build_data['tag']}" in line for line in app.info)
    folder = files["demo_robots/models/arm.py"].parent
    sys.path.insert(0, str(folder.parent))
    try:
        import importlib

        module = importlib.import_module(f"{folder.name}.arm")
        assert module.BACKEND == "c" and module.fk(np.zeros(2)).shape == (4, 4)
    finally:
        sys.path.remove(str(folder.parent))
        for name in [m for m in sys.modules if m.startswith(folder.name)]:
            del sys.modules[name]
    hook.finalize("standard", build_data, "")


def test_python_robots_keep_a_pure_wheel(project, cache_env):
    hook, _ = make_hook(project)
    build_data = run_initialize(hook)
    assert "pure_python" not in build_data and "tag" not in build_data
    assert not any(t.endswith(".so") for t in build_data["force_include"].values())
    hook.finalize("standard", build_data, "")


@pytest.mark.compiler  # the inner loop keeps the hook's platform wheel
def test_editable_puts_the_extension_in_the_generated_folder(project, cache_env):
    hook, _ = make_hook(project, C_CONFIG)
    build_data = run_initialize(hook, "editable")
    suffix = find_toolchain().suffix
    targets = set(build_data["force_include"].values())
    assert f"_kinmodels_demo_robots/models/{extension_name('rp')}{suffix}" in targets
    assert "pure_python" not in build_data  # hatchling's editable wheels are py3-none-any
    hook.finalize("editable", build_data, "")


def test_no_compiler_stops_the_build_with_one_line(project, cache_env, monkeypatch):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    hook, app = make_hook(project, C_CONFIG)
    message = error_of(hook, app)
    assert "needs a C compiler" in message and "/nonexistent/cc" in message
    assert "apt install gcc" in message


def test_verify_checks_the_compiled_functions(project, tmp_path):
    spec = dataclasses.replace(
        load_spec_file(project / "robot_specs/arm.toml", root=project), backend="c"
    )
    result = generate_one(spec, Cache(tmp_path / "cache"))
    lines: list[str] = []
    verify_all(spec, result, display=lines.append)
    assert "compiled C" in lines[0]
    module = load_generated(result)
    assert module.BACKEND == "c"
    broken = dataclasses.replace(result, extension=b"not an extension")
    with pytest.raises(ImportError):
        load_generated(broken)
    wrong = dataclasses.replace(spec, tcp=None)  # the reference has no tool: pose differs
    with pytest.raises(DescriptionError, match="verify"):
        verify_all(wrong, result)


def test_generate_all_finds_the_compiler_before_any_work(project, monkeypatch):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    called = []
    monkeypatch.setattr(
        "hatch_kinmodels.pipeline.generate.generate_one", lambda *a, **k: called.append(a)
    )
    config = load_hook_config(C_CONFIG, project)
    with pytest.raises(CompilerError, match=r"robot_specs/arm\.toml"):
        generate_all(config.robots, jobs=1)
    assert called == []


# -- the spec key and the CLI ------------------------------------------------------------------


def test_backend_key_of_spec_files_inline_robots_and_the_hook(project):
    (project / "robot_specs/arm.toml").write_text(
        (project / "robot_specs/arm.toml")
        .read_text()
        .replace('tip = "hand"', 'tip = "hand"\nbackend = "c"')
    )
    config = load_hook_config(HOOK_CONFIG, project)
    assert {r.name: r.backend for r in config.robots} == {
        "arm": "c",
        "mj": "python",
        "rp": "python",
    }
    inline = {**HOOK_CONFIG, "robots": [{**HOOK_CONFIG["robots"][0], "backend": "c"}]}
    assert {r.name: r.backend for r in load_hook_config(inline, project).robots}["rp"] == "c"
    default = load_hook_config({**HOOK_CONFIG, "backend": "c"}, project)
    assert {r.name: r.backend for r in default.robots} == {"arm": "c", "mj": "c", "rp": "c"}
    assert default.backend == "c"
    python = {
        **HOOK_CONFIG,
        "backend": "c",
        "robots": [{**HOOK_CONFIG["robots"][0], "backend": "python"}],
    }
    assert {r.name: r.backend for r in load_hook_config(python, project).robots}["rp"] == "python"


@pytest.mark.parametrize(
    ("where", "value", "expected"),
    [
        ("hook", "C", "option `backend` of build hook `kinmodels` is 'C'; did you mean 'c'?"),
        ("hook", 3, "option `backend` of build hook `kinmodels` must be a string"),
        ("inline", "pyton", "option `robots[0].backend` of build hook `kinmodels` is 'pyton'; "
                            "did you mean 'python'?"),
        ("inline", "rust", "valid backends are: 'python', 'c'"),
    ],
)  # fmt: skip
def test_bad_backend_is_one_clear_line(project, where, value, expected):
    config = dict(HOOK_CONFIG)
    if where == "hook":
        config["backend"] = value
    else:
        config["robots"] = [{**HOOK_CONFIG["robots"][0], "backend": value}]
    with pytest.raises(SpecError) as info:
        load_hook_config(config, project)
    assert expected in str(info.value) and "\n" not in str(info.value)


def test_spec_file_backend_typo(project):
    path = project / "robot_specs/arm.toml"
    path.write_text('backend = "cc"\n' + path.read_text())
    with pytest.raises(SpecError, match=r"option `backend` in robot_specs/arm.toml is 'cc'"):
        load_spec_file(path, root=project)


@pytest.mark.compiler  # the inner loop keeps the hook's platform wheel
def test_cli_generate_backend_c(project, tmp_path, monkeypatch):
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", "hatch_kinmodels", "generate", "--backend", "c", "-o", str(out),
         str(project / "robot_specs/arm.toml")],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    suffix = find_toolchain().suffix
    assert sorted(p.name for p in out.iterdir()) == sorted(["arm.py", f"_kinmodels_arm{suffix}"])
    check = subprocess.run(
        [sys.executable, "-c", "import arm; print(arm.BACKEND, arm.fk([0, 0]).shape)"],
        cwd=out, capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert check.stdout.strip() == "c (4, 4)", check.stderr
    bad = subprocess.run(
        [sys.executable, "-m", "hatch_kinmodels", "generate", "--backend", "c", "-o",
         str(tmp_path / "none"), str(project / "robot_specs/arm.toml")],
        capture_output=True, text=True, check=False, env={**__import__("os").environ,
                                                           "CC": "/nonexistent/cc"},
    )  # fmt: skip
    assert bad.returncode == 1 and bad.stderr.count("\n") == 1 and "C compiler" in bad.stderr
    assert not (tmp_path / "none").exists()


_GENERATE_TWO = """
import json, sys
from pathlib import Path
from hatch_kinmodels.pipeline.cache import Cache
from hatch_kinmodels.pipeline.generate import generate_all
from hatch_kinmodels.spec import load_hook_config

robot = {"name": "two", "backend": "c", "dh": {"a": [0.3, 0.2], "alpha": [0.0, 0.0],
         "d": [0.1, 0.0]}}
config = load_hook_config({"output": "pkg/models", "robots": [robot]}, Path(sys.argv[1]))
(result,) = generate_all(config.robots, cache=Cache(Path(sys.argv[2])), jobs=1)
import hatch_kinmodels
print(json.dumps({"package": str(Path(hatch_kinmodels.__file__).parent),
                  "cached": result.cached, "compiled": result.compile_seconds > 0,
                  "extension": result.extension.hex()}))
"""


@pytest.mark.compiler
def test_an_edit_of_the_c_runtime_recompiles_cached_extensions(tmp_path):
    """The generator fingerprint holds every file of the package, the C runtime too: a
    copy of the package whose ``extension.c`` changed does not serve the extension it
    compiled before the change."""
    import hatch_kinmodels

    package = Path(hatch_kinmodels.__file__).parent
    copy = tmp_path / "copy"
    shutil.copytree(package, copy / "hatch_kinmodels", ignore=shutil.ignore_patterns("*.pyc"))
    (tmp_path / "project").mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith("HATCH_KINMODELS_")}
    env["PYTHONPATH"] = str(copy)

    def run() -> dict:
        command = [sys.executable, "-c", _GENERATE_TWO, str(tmp_path / "project")]
        out = subprocess.run(  # not from the checkout: its package would come first
            [*command, str(tmp_path / "cache")], env=env, capture_output=True, text=True,
            cwd=tmp_path,
        )  # fmt: skip
        assert out.returncode == 0, out.stderr
        found = json.loads(out.stdout)
        assert found.pop("package") == str(copy / "hatch_kinmodels")
        return found

    first, second = run(), run()
    assert not first["cached"] and first["compiled"]
    assert second["cached"] and not second["compiled"]
    assert second["extension"] == first["extension"]
    runtime = copy / "hatch_kinmodels" / "emit" / "runtime" / "extension.c"
    text = runtime.read_text(encoding="utf-8")
    assert "#define KM_CHUNK 128 " in text
    runtime.write_text(text.replace("#define KM_CHUNK 128 ", "#define KM_CHUNK 64 "))
    third = run()
    assert not third["cached"] and third["compiled"]
    assert third["extension"] != first["extension"]  # compiled from the edited runtime
