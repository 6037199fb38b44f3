"""The wrapper printer: the Python module of a robot whose functions run compiled C.

``CWrapperPrinter().doprint(module)`` prints ``<name>.py`` for ``backend = "c"``: the
same public API, docstrings, constants, argument checks and error messages as the
Python printer's module (it is a subclass that only replaces the lines that compute),
with ``BACKEND = 'c'``. Its public functions are the C functions of the extension
``_kinmodels_<name>`` (``emit/c.py``), loaded from the file beside it
(``emit/runtime/extension.py``), with the Python module's names, signatures and
docstrings: a call with every argument in the fast form (C-contiguous float64 ndarrays
of one configuration or a batch, a float mass, a tuple of 3 floats, a valid ``out``)
runs no Python code at all. For anything else the C function calls the function this
module binds to its name (``_c._bind``), a Python function of that name: the Python module's
checks and conversions, in its order and with its errors, then the strict C function
``_c._<name>``; no arithmetic runs in Python. The seed's pose function computes its
tool and output form here when it has a tool.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..routines.model import IkFunction, ModelFunction, ModelModule, SeedGravity, SeedPose
from ..routines.routine import ArgumentKind, Routine
from .c import extension_name
from .python import (
    SEED_GRAVITY_PARAMETERS,
    SEED_POSE_PARAMETERS,
    PythonModulePrinter,
    _ik_general,
    indent,
)
from .runtime import Helper, helper

__all__ = ["CWrapperPrinter"]

PR = '"pR"'
"""The seed's output form (p, R, J), as a literal."""


class CWrapperPrinter(PythonModulePrinter):
    """Prints the Python module of the C backend: checks in Python, numbers from C."""

    printmethod = "_kinmodels_cwrapper"
    backend = "c"

    def _helpers(self, module: ModelModule) -> list[Helper]:
        name = extension_name(module.name)
        load = Helper(name="extension-load", imports=(), text=f'_c = _load_extension("{name}")\n')
        ik = [helper("ik_extension")] if "ik" in module.kinds else []
        return [*super()._helpers(module), helper("extension"), *ik, load]

    def _ik_solver(self, function: IkFunction) -> str:
        """None: the extension solves."""
        return ""

    def _ik_direct(self, function: IkFunction) -> list[str]:
        """The converted arguments' C call (the extension's public ``ik``, bound to this
        function below, takes float64 arrays without it)."""
        return [f"return {self._ik_solve(function)}"]

    def _print_IkFunction(self, function: IkFunction) -> str:
        """The Python module's ``ik``; a chain solved as it is: the extension's ``ik``
        bound to it (``_bind``: the function is the C one, which calls this one for
        arguments in another form)."""
        text = super()._print_IkFunction(function)
        return text if _ik_general(function) else text + "\n\n\n" + self._bind("ik")

    def _ik_solve(self, function: IkFunction) -> str:
        """The compiled solver (``emit/runtime/ik.c``); arguments in another form are
        converted and passed again, strictly (its errors are the Python solver's)."""
        return "_ik_c(T, q_near, limits)"

    @staticmethod
    def _call(routine: Routine, shared: Sequence[str] | None = None, out: bool = False) -> str:
        """``_c._<name>(q, ..., load, com)``, the strict C function: the arrays made
        C-contiguous, aligned float64, then the payload (or ``shared``), then ``out``."""
        names = [a.name for a in routine.arguments if not a.per_configuration]
        arrays = [
            f"_np.require({a.name}, _F8, 'CA')" for a in routine.arguments if a.per_configuration
        ]
        passed = [*arrays, *(names if shared is None else shared), *(["out"] if out else [])]
        return f"_c._{routine.name}({', '.join(passed)})"

    def _payload_conversion(self, routine: Routine) -> list[str]:
        """The Python module's payload conversions for the extension: none without a
        payload (0 or None) when the routine has a payload-free variant."""
        shared = [a for a in routine.arguments if not a.per_configuration]
        if not shared:
            return []
        load = next(a.name for a in shared if a.kind is ArgumentKind.MASS)
        point = next(a for a in shared if a.kind is ArgumentKind.POINT)
        com = point.name
        default = "None" if point.default is None else ""  # the seed's: None, no payload
        convert = [
            f"{com} = (0.0, 0.0, 0.0) if {com} is None else _com3({com})"
            if default
            else f"{com} = _com3({com})",
            f"{load} = float({load})",
        ]
        if default:
            convert.reverse()  # the seed converts the mass first
        if routine.zero_load is None:
            return convert
        return [
            f"if not {load}:  # no payload (0 or None)",
            f"    {load}, {com} = 0.0, None",
            "else:",
            *indent(convert),
        ]

    @staticmethod
    def _bind(name: str) -> str:
        """The public function: the extension's C function ``name``, which calls the Python
        function defined just above under the same name ( so that Python's own errors,
        a wrong keyword, name it as the Python module's do) for arguments it does not
        take as they are."""
        return f'{name} = _c._bind("{name}", {name})'

    # -- one configuration ------------------------------------------------------------
    def _print_ModelFunction(self, function: ModelFunction) -> str:
        """``<name>``: the Python module's checks and conversions, then the strict
        C call (``_c._<name>``); ``_<name>_batch`` the same for a batch; then the public
        C function bound to them."""
        single = function.single
        body = [
            *self._checks(single),
            *self._payload_conversion(single),
            f"return {self._call(single, out=True)}",
        ]
        lines = [f"def {single.name}({self.parameters(single)}):", *indent(body)]
        return "\n\n\n".join(
            [
                "\n".join(lines),
                self._batch_function(function.batch),
                self._bind(single.name),
            ]
        )

    def _batch_function(self, routine: Routine) -> str:
        """``_<name>_batch(q, ..., load, com0, com1, com2, out)`` (as the Python module's):
        the check of ``out``, then the strict C call (a point passed as a tuple)."""
        arrays = [a.name for a in routine.arguments if a.per_configuration]
        shared = [a for a in routine.arguments if not a.per_configuration]
        params = ", ".join([*arrays, *(str(s) for a in shared for s in a.symbols), "out=None"])
        passed = [
            str(a.symbols[0]) if a.size == 1 else f"({', '.join(map(str, a.symbols))})"
            for a in shared
        ]
        return "\n".join(
            [
                f"def _{routine.name}_batch({params}):",
                "    n = q.shape[0]",
                *indent(self.out_check(routine, batch=True)),
                f"    return {self._call(routine, passed, out=True)}",
            ]
        )

    # -- the seed's functions ---------------------------------------------------------
    def _seed_checks(self, routine: Routine) -> list[str]:
        nj = routine.configuration.size
        return [self._fast_path(routine), f"    q = {self._vector_call(nj)}"]

    def _print_SeedPose(self, function: SeedPose) -> str:
        """The Python module's check of q, the pose from C, then its tool and ``out``."""
        routine = function.routine
        body = [
            *self._seed_checks(routine),
            f"p, R, J = {self._call(routine, ('None', PR))}",  # no tool: (p, R, J)
            "if tcp is not None:",
            "    p, R, J = _with_tool(p, R, J, tcp)",
            "return _select(p, R, J, out)",
        ]
        lines = [f"def {routine.name}({SEED_POSE_PARAMETERS}):", *indent(body)]
        return "\n".join(lines) + "\n\n\n" + self._bind(routine.name)

    def _print_SeedGravity(self, function: SeedGravity) -> str:
        routine = function.routine
        body = [
            *self._seed_checks(routine),
            *self._payload_conversion(routine),
            f"return {self._call(routine)}",
        ]
        lines = [f"def {routine.name}({SEED_GRAVITY_PARAMETERS}):", *indent(body)]
        return "\n".join(lines) + "\n\n\n" + self._bind(routine.name)

    def _prelude(self) -> list[str]:
        return ["_F8 = _np.dtype(_np.float64)"]
