"""Printers: routines become text, one printer class per target.

``expressions`` prints sympy expressions (plain Python over floats, numpy over
arrays); ``python`` prints whole model modules; ``runtime`` holds the helper code
pasted into them. :func:`emit_module` is the whole way from a request to module text.
"""

from __future__ import annotations

from ..derive import Derivation, ModelRequest
from ..routines.model import model_module
from .python import PythonModulePrinter

__all__ = ["PythonModulePrinter", "emit_module"]


def emit_module(request: ModelRequest, derivation: Derivation | None = None) -> str:
    """The Python model module of ``request`` as text (derived here unless given)."""
    return PythonModulePrinter().doprint(model_module(request, derivation))
