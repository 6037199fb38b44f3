"""The hatchling build hook ``kinmodels``: robots declared in TOML become modules in the wheel.

Wheel (standard): every robot is generated (from the cache when nothing changed) into a
temporary folder and handed to hatchling through ``build_data["force_include"]`` as
``<output>/<name>.py``, ``<output>/__init__.py`` (unless the project has its own) and
``<output>/_kinmodels.json``. Nothing is written into the source tree.

Wheel (editable): the same modules, served by a small import hook (``editable_finder.py``)
because the source-tree package would shadow force-included files; a model whose
description changed since the install warns once at import.

Robots with ``backend = "c"`` also get their compiled extension beside the module, and
the wheel becomes a platform wheel (``build_data["pure_python"] = False`` and an explicit
tag: ``cp311-abi3-<platform>`` on Python >= 3.11, ``cp310-cp310-<platform>`` on 3.10;
see ``pipeline/toolchain.py``). An editable install builds the extension into its generated folder.

sdist: the spec files and every input file are force-included (sources only: no
generated module, no extension), so a wheel built from the sdist generates the same
models even when the project's sdist ``include`` leaves them out.

Errors end the build with one line (``self.app.abort``): nothing half-written, the
temporary folder removed. Set ``HATCH_KINMODELS_DEBUG=1`` to get the traceback of an
unexpected error instead.
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
import time
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

from ..emit.backends import get_backend
from ..errors import DEBUG_ENV, KinModelsError
from ..options import PLUGIN_NAME
from ..paths import posix_below

if TYPE_CHECKING:
    from ..pipeline.generate import Generated
    from ..spec import HookConfig


class KinModelsBuildHook(BuildHookInterface):
    """Generates the robot models declared in ``[tool.hatch.build.hooks.kinmodels]``."""

    PLUGIN_NAME = PLUGIN_NAME

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._temp: str | None = None

    # -- configuration -----------------------------------------------------------------
    @cached_property
    def settings(self) -> HookConfig:
        """The hook table and its spec files, validated once (SpecError when invalid)."""
        from ..spec import load_hook_config

        return load_hook_config(self.config, self.root)

    def _fail(self, message: str) -> None:
        self._cleanup()
        self.app.abort(f"kinmodels: {' '.join(message.split())}")  # one line, always
        raise SystemExit(1)  # abort exits; this is for apps that do not

    def dependencies(self) -> list[str]:
        """What the robots' formats need for a wheel (MuJoCo for MJCF), ``verify``'s, and
        their backends' (NumPy >= 2 for the C backend: its extension compiles against those
        headers).

        An sdist only lists files (the MJCF includes are read with the standard library), so it
        needs none.
        """
        try:
            settings = self.settings  # validated for every target: errors show up early
            if self.target_name != "wheel":
                return []
            return list(settings.requirements)
        except KinModelsError as exc:
            self._fail(str(exc))
        return []  # pragma: no cover

    # -- build -------------------------------------------------------------------------
    def initialize(self, version: str, build_data: dict[str, Any]) -> None:
        try:
            if self.target_name == "sdist":
                self._include_sources(build_data)
            elif self.target_name == "wheel":
                self._build_models(version, build_data)
            else:
                self.app.display_info(
                    f"kinmodels: nothing to do for build target `{self.target_name}`"
                )
        except KinModelsError as exc:
            self._fail(str(exc))
        except (SystemExit, KeyboardInterrupt):
            self._cleanup()
            raise
        except Exception as exc:
            if os.environ.get(DEBUG_ENV):
                self._cleanup()
                raise
            self._fail(
                f"internal error: {type(exc).__name__}: {exc} (set {DEBUG_ENV}=1 for the "
                "traceback, and please report it)"
            )

    def finalize(self, version: str, build_data: dict[str, Any], artifact_path: str) -> None:
        self._cleanup()

    def _cleanup(self) -> None:
        if self._temp is not None:
            shutil.rmtree(self._temp, ignore_errors=True)
            self._temp = None

    def _make_temp(self) -> Path:
        self._cleanup()
        self._temp = tempfile.mkdtemp(prefix="hatch-kinmodels-")
        atexit.register(shutil.rmtree, self._temp, True)
        return Path(self._temp)

    # -- sdist -------------------------------------------------------------------------
    def _include_sources(self, build_data: dict[str, Any]) -> None:
        """Force the spec files and every input into the sdist at their own paths."""
        from ..pipeline.generate import input_files

        settings = self.settings
        files = list(settings.spec_files)
        for robot in settings.robots:
            files.extend(f for f in input_files(robot) if f not in files)
        root = Path(self.root)
        for rel in sorted(files):
            build_data["force_include"][str(root / rel)] = rel
        self.app.display_info(
            f"kinmodels: sdist includes {len(files)} spec and description file(s)"
        )

    # -- wheel -------------------------------------------------------------------------
    def _progress(self, result: Generated) -> None:
        state = "cached" if result.cached else "generated"
        compiled = f", C compiler {result.compile_seconds:.2f} s" if result.compile_seconds else ""
        self.app.display_info(
            f"kinmodels: {result.name} ({result.label}) {result.seconds:.2f} s, {state}{compiled}"
        )
        for message in result.warnings:
            self.app.display_warning(f"kinmodels: {result.name}: {message}")

    def _own_init(self, output: str) -> list[Path]:
        """Source folders that become ``output`` in the wheel; those with an __init__.py first."""
        root = Path(self.root)
        candidates = [root / output]
        for source, replacement in self.build_config.sources.items():
            below = posix_below(output, replacement.replace(os.sep, "/"))
            if below is not None and source:
                candidates.append(root / source / below)
        return [c for c in dict.fromkeys(candidates) if c.is_dir()]

    def _build_models(self, version: str, build_data: dict[str, Any]) -> None:
        from ..pipeline.cache import default_cache
        from ..pipeline.generate import generate_all
        from ..pipeline.output import output_files, write_output

        settings = self.settings
        start = time.perf_counter()
        results = generate_all(settings.robots, cache=default_cache(), on_done=self._progress)
        if settings.verify:
            from ..verify.checks import verify_all

            for robot, result in zip(settings.robots, results, strict=True):
                verify_all(robot, result, display=self.app.display_info)
        source_dirs = self._own_init(settings.output)
        has_init = any((d / "__init__.py").is_file() for d in source_dirs)
        temp = self._make_temp()
        if version == "editable":
            self._editable(build_data, results, temp, has_init, source_dirs)
        else:
            files = output_files(results, init=not has_init)
            for path in write_output(temp, files):
                build_data["force_include"][str(path)] = f"{settings.output}/{path.name}"
            self._platform_wheel(build_data, results)
        self.app.display_info(
            f"kinmodels: {len(results)} model(s) in {settings.output}/ "
            f"({time.perf_counter() - start:.2f} s)"
        )

    def _platform_wheel(self, build_data: dict[str, Any], results: tuple[Generated, ...]) -> None:
        """A platform wheel when a robot ships a compiled extension (hatchling's tag data)."""
        if not any(get_backend(r.backend).platform_wheel for r in results):
            return
        from ..pipeline.toolchain import find_toolchain, wheel_tag

        build_data["pure_python"] = False
        build_data["tag"] = wheel_tag(
            find_toolchain(), getattr(self.build_config, "macos_max_compat", False)
        )
        self.app.display_info(f"kinmodels: platform wheel {build_data['tag']}")

    def _editable_inputs(self, result: Generated) -> list[tuple[str, str]]:
        """(absolute path, sha256) of what the model came from: its inputs and spec file."""
        from ..pipeline.generate import file_sha256

        root = Path(self.root)
        files = [(str(root / path), sha) for path, sha in result.inputs]
        spec_file = root / result.origin
        known = {path for path, _ in files}
        if (
            result.origin != "pyproject.toml"
            and spec_file.is_file()
            and str(spec_file) not in known
        ):
            files.append((str(spec_file), file_sha256(spec_file)))
        return files

    def _editable(
        self,
        build_data: dict[str, Any],
        results: tuple[Generated, ...],
        temp: Path,
        has_init: bool,
        source_dirs: list[Path],
    ) -> None:
        from ..pipeline.atomic import write_bytes_atomic, write_text_atomic
        from ..pipeline.output import output_files
        from .editable import editable_files

        settings = self.settings
        root = Path(self.root)
        files = editable_files(
            distribution=self.metadata.core.name,
            package=settings.output.replace("/", "."),
            files=output_files(results, init=not has_init),
            inputs={r.name: self._editable_inputs(r) for r in results},
            init=not has_init,
            source_dirs=[str(d) for d in source_dirs],
            regenerate=f"pip install -e {root}",
        )
        # hatchling uses force_include_editable instead of force_include when a hook set it
        targets = [build_data["force_include"]]
        if build_data.get("force_include_editable"):
            targets.append(build_data["force_include_editable"])
        for rel, data in files.items():
            path = temp / rel
            if isinstance(data, bytes):
                write_bytes_atomic(path, data)
            else:
                write_text_atomic(path, data)
            for target in targets:
                target[str(path)] = rel
