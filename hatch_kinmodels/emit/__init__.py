"""Printers: routines become text, one printer class per target.

``expressions`` prints sympy expressions (plain Python over floats, numpy over
arrays); ``python`` prints whole model modules; ``c`` prints the C source of a
compiled extension and ``wrapper`` the Python module that calls it (``backend =
"c"``); ``runtime`` holds the helper code pasted into them. :func:`emit_module` is
the whole way from a request to module text, :func:`emit_sources` to every file text
of a backend.
"""

from __future__ import annotations

from ..derive import Derivation, ModelRequest
from ..routines.model import model_module
from .python import PythonModulePrinter

__all__ = ["BACKENDS", "PythonModulePrinter", "emit_module", "emit_sources"]

BACKENDS: tuple[str, ...] = ("python", "c")
"""What may run a module's functions: plain Python over numpy, or a compiled extension."""


def emit_module(request: ModelRequest, derivation: Derivation | None = None) -> str:
    """The Python model module of ``request`` as text (derived here unless given)."""
    return PythonModulePrinter().doprint(model_module(request, derivation))


def emit_sources(
    request: ModelRequest, backend: str = "python", derivation: Derivation | None = None
) -> tuple[str, str | None]:
    """(``<name>.py`` text, extension C source or None) of ``request`` for ``backend``."""
    module = model_module(request, derivation)
    if backend == "python":
        return PythonModulePrinter().doprint(module), None
    if backend == "c":
        from .c import CExtensionPrinter
        from .wrapper import CWrapperPrinter

        return CWrapperPrinter().doprint(module), CExtensionPrinter().doprint(module)
    raise ValueError(f"unknown backend {backend!r}; valid backends are: {', '.join(BACKENDS)}")
