"""Printers: routines become text, one printer class per target, and the backend registry.

``expressions`` prints sympy expressions (plain Python over floats, numpy over
arrays); ``python`` prints whole model modules; ``c`` prints the C source of a
compiled extension and ``wrapper`` the Python module that calls it; ``runtime`` holds
the helper code pasted into them. ``backends`` is the registry of what runs a module's
functions (one :class:`~.backends.Backend` each, naming its printers). Importing this
package imports no printer (and so no sympy): they are imported when they print.
:func:`emit_module` is the way from a request to Python module text, :func:`emit_sources`
to every file text of a backend (both derive here; the pipeline prints routines it holds).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .backends import BACKENDS, DEFAULT_BACKEND, Backend, Printed, backend_names, get_backend

if TYPE_CHECKING:
    from ..derive import Derivation, ModelRequest

__all__ = [
    "BACKENDS",
    "DEFAULT_BACKEND",
    "Backend",
    "Printed",
    "backend_names",
    "emit_module",
    "emit_sources",
    "get_backend",
]


def emit_module(request: ModelRequest, derivation: Derivation | None = None) -> str:
    """The Python model module of ``request`` as text (derived here unless given)."""
    return emit_sources(request, DEFAULT_BACKEND, derivation)[0]


def emit_sources(
    request: ModelRequest, backend: str = DEFAULT_BACKEND, derivation: Derivation | None = None
) -> tuple[str, str | None]:
    """(``<name>.py`` text, extension source or None) of ``request`` for ``backend``."""
    from ..routines.model import model_module

    printed = get_backend(backend).print(model_module(request, derivation))
    return printed.module, printed.native
