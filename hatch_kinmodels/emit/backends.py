"""The backend registry: what runs a generated module's functions, one object each.

A :class:`Backend` says everything the rest of the package needs to know of it: its
printers (``print``: a ModelModule to the texts of its files), the files it writes beside
the module, what it needs at build time (a C toolchain; requirements for the hook's
``dependencies()``), whether the wheel becomes platform-specific and what goes into the
cache key. Spec validation, the CLI's choices, the pipeline, the build hook and verify ask
:func:`get_backend`; nothing compares a backend's name. Importing this module imports no
printer (sympy is imported only by ``print``), so a hook's ``dependencies()`` stays light.

Adding a backend (JAX, CasADi) is a printer module in ``emit/`` and one entry in
``BACKENDS``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .runtime import extension_name

if TYPE_CHECKING:
    from ..routines.model import ModelModule

__all__ = [
    "BACKENDS",
    "DEFAULT_BACKEND",
    "Backend",
    "Printed",
    "backend_names",
    "extension_name",
    "get_backend",
]


@dataclass(frozen=True)
class Printed:
    """The texts a backend printed for one robot: ``module`` (``<name>.py``) and, for a
    backend that compiles, the ``native`` source of its extension (else None)."""

    module: str
    native: str | None = None


@dataclass(frozen=True)
class Backend:
    """One backend.

    ``printer`` prints a ModelModule (its printers are imported when it runs);
    ``toolchain``: the build compiles ``Printed.native`` with the platform's C toolchain
    into the extension ``_kinmodels_<robot><suffix>`` beside the module, the toolchain's key
    is part of the cache key and its description part of the manifest; ``platform_wheel``:
    a wheel holding such a robot is tagged for the platform; ``requirements``: what the
    build environment needs (the hook's ``dependencies()``); ``title`` what messages call
    it, ``help`` the CLI's and README's one line.
    """

    name: str
    title: str
    help: str
    printer: Callable[[ModelModule], Printed]
    toolchain: bool = False
    platform_wheel: bool = False
    requirements: tuple[str, ...] = ()

    def print(self, module: ModelModule) -> Printed:
        """The texts of ``module``'s files for this backend."""
        return self.printer(module)

    def extension_name(self, robot: str) -> str | None:
        """The extension module beside robot ``robot``'s module, or None (nothing compiled)."""
        return extension_name(robot) if self.toolchain else None

    def cache_parts(self, toolchain_key: dict | None) -> dict | None:
        """What this backend adds to a robot's cache key: the toolchain's key when it
        compiles (None otherwise, so a Python robot's key is the spec and inputs alone)."""
        return toolchain_key if self.toolchain else None


def _print_python(module: ModelModule) -> Printed:
    from .python import PythonModulePrinter

    return Printed(PythonModulePrinter().doprint(module))


def _print_c(module: ModelModule) -> Printed:
    from .c import CExtensionPrinter
    from .wrapper import CWrapperPrinter

    return Printed(CWrapperPrinter().doprint(module), CExtensionPrinter().doprint(module))


PYTHON = Backend(
    name="python",
    title="Python",
    help="plain Python over numpy",
    printer=_print_python,
)
C = Backend(
    name="c",
    title="compiled C",
    help="a compiled C extension beside the module, same API (_kinmodels_<name>.*)",
    printer=_print_c,
    toolchain=True,
    platform_wheel=True,
    # the extension compiles against the headers of NumPy >= 2 (one compiled against NumPy
    # 1's does not import on NumPy 2; see pipeline/toolchain.py)
    requirements=("numpy>=2",),
)

BACKENDS: dict[str, Backend] = {b.name: b for b in (PYTHON, C)}
"""Every backend by name, in the order messages and the CLI list them."""
DEFAULT_BACKEND = PYTHON.name
"""The backend of a robot and a hook table that name none."""


def backend_names() -> tuple[str, ...]:
    return tuple(BACKENDS)


def get_backend(name: str) -> Backend:
    """The backend ``name`` (KeyError for an unknown one: a bug, specs are checked)."""
    return BACKENDS[name]
