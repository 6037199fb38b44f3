"""Compiled (``backend = "c"``) modules for tests: printed, compiled, imported from a folder.

``both(request, folder)`` gives the Python module and the C module of the same request,
both imported from files (the C one with its extension beside it), from one derivation.
"""

from __future__ import annotations

import importlib.util
import sys
import warnings
from pathlib import Path
from types import ModuleType

from hatch_kinmodels.derive import ModelRequest, derive
from hatch_kinmodels.emit import emit_sources
from hatch_kinmodels.emit.backends import extension_name
from hatch_kinmodels.pipeline.toolchain import compile_extension, find_toolchain


def import_file(path: Path, name: str) -> ModuleType:
    """Import the module file ``path`` as ``name`` (a fresh module, not kept in sys.modules)."""
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.pop(name, None)
    spec.loader.exec_module(module)
    return module


def write_c_module(request: ModelRequest, folder: Path, derivation=None) -> tuple[Path, str]:
    """Write ``<name>.py`` and its compiled extension into ``folder``; (module path, C source).

    A compiler warning fails (warnings are errors in this suite, and ``compile_extension``
    turns compiler output into a warning).
    """
    folder.mkdir(parents=True, exist_ok=True)
    text, source = emit_sources(request, "c", derivation)
    assert source is not None
    toolchain = find_toolchain()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        binary = compile_extension(toolchain, extension_name(request.name), source)
    (folder / f"{extension_name(request.name)}{toolchain.suffix}").write_bytes(binary)
    path = folder / f"{request.name}.py"
    path.write_text(text, encoding="utf-8")
    return path, source


def both(request: ModelRequest, folder: Path) -> tuple[ModuleType, ModuleType]:
    """(Python module, C module) of ``request``, from one derivation."""
    d = derive(request)
    text, _ = emit_sources(request, "python", d)
    py_path = folder / "py" / f"{request.name}.py"
    py_path.parent.mkdir(parents=True, exist_ok=True)
    py_path.write_text(text, encoding="utf-8")
    c_path, _ = write_c_module(request, folder / "c", d)
    return (
        import_file(py_path, f"py_{request.name}_{id(folder)}"),
        import_file(c_path, f"c_{request.name}_{id(folder)}"),
    )
