"""The wrapper printer: the Python module of a robot whose functions run compiled C.

``CWrapperPrinter().doprint(module)`` prints ``<name>.py`` for ``backend = "c"``: the
same public API, docstrings, constants, argument checks and error messages as the
Python printer's module (it is a subclass that only replaces the lines that compute),
with ``BACKEND = 'c'``. Where the Python module computes, it calls the extension
``_kinmodels_<name>`` (``emit/c.py``), loaded from the file beside it
(``emit/runtime/extension.py``), which returns new numpy arrays. One configuration is
one C call: the extension returns None unless every argument is already in its fast
form (a C-contiguous float64 ndarray of one configuration, a float mass, a tuple of 3
floats), and only then does the wrapper run the Python module's checks, in its order
and with its errors, and call again; no arithmetic runs in Python. The seed's pose
function hands ``tcp`` and ``out`` to C too: without a tool, the whole result comes
from that one call. A batch is one C call (the extension makes its arrays C-contiguous
float64 itself).
"""

from __future__ import annotations

from collections.abc import Sequence

from ..routines.model import IkFunction, ModelFunction, ModelModule, SeedGravity
from ..routines.routine import ArgumentKind, Routine
from .c import extension_name
from .python import PythonModulePrinter, indent
from .runtime import Helper, helper

__all__ = ["CWrapperPrinter"]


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
        """One C call when T (and q_near) are float64 arrays already."""
        return [
            "res = _c.ik(T, q_near, limits, False)",
            "if res is None:  # not float64 arrays: converted, then passed strictly",
            f"    res = {self._ik_solve(function)}",
            "return res",
        ]

    def _ik_solve(self, function: IkFunction) -> str:
        """The compiled solver (``emit/runtime/ik.c``); arguments in another form are
        converted and passed again, strictly (its errors are the Python solver's)."""
        return "_ik_c(T, q_near, limits)"

    @staticmethod
    def _call(routine: Routine, arrays: Sequence[str] | None = None) -> str:
        """``_c.<name>(q, ..., load, com)``: the arrays (or ``arrays``), then the payload."""
        names = [a.name for a in routine.arguments if a.per_configuration]
        shared = [a.name for a in routine.arguments if not a.per_configuration]
        return f"_c.{routine.name}({', '.join([*(arrays or names), *shared])})"

    @staticmethod
    def _contiguous(routine: Routine) -> list[str]:
        return [
            f"_np.ascontiguousarray({a.name}, dtype=_F8)"
            for a in routine.arguments
            if a.per_configuration
        ]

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

    def _slow_path(self, routine: Routine, checks: list[str]) -> list[str]:
        """``if res is None:`` the Python module's checks and conversions, then the call
        again with arguments the extension takes."""
        return [
            "if res is None:  # not one float64 configuration: checked as in the Python module",
            *indent(checks),
            *indent(self._payload_conversion(routine)),
            f"    res = {self._call(routine, self._contiguous(routine))}",
        ]

    # -- one configuration ------------------------------------------------------------
    def _print_ModelFunction(self, function: ModelFunction) -> str:
        single = function.single
        body = [
            f"res = {self._call(single)}",
            *self._slow_path(single, self._checks(single)),
            "return res",
        ]
        lines = [
            self._signature(single),
            *indent(self._print(single.doc).split("\n")),
            *indent(body),
        ]
        return "\n".join(lines) + "\n\n\n" + self._batch_function(function.batch)

    def _batch_function(self, routine: Routine) -> str:
        arrays = [a.name for a in routine.arguments if a.per_configuration]
        shared = [str(s) for a in routine.arguments if not a.per_configuration for s in a.symbols]
        params = ", ".join(arrays + shared)
        call = f"_c.{routine.name}_batch({params})"
        return f"def _{routine.name}_batch({params}):\n    return {call}"

    # -- the seed's functions ---------------------------------------------------------
    def _seed_checks(self, routine: Routine) -> list[str]:
        nj = routine.configuration.size
        return [self._fast_path(routine), f"    q = {self._vector_call(nj)}"]

    def _seed_pose_body(self, routine: Routine, extra: Sequence[str] = ()) -> list[str]:
        """One C call does it all without a tool (C returns None otherwise); else the
        Python module's check of q, the pose from C, then its tool and ``out``."""
        (q,) = self._contiguous(routine)
        return [
            f"res = _c.{routine.name}(q, tcp, out)",
            "if res is not None:  # one float64 configuration, no tool, a valid out",
            "    return res",
            *self._seed_checks(routine),
            f'p, R, J = _c.{routine.name}({q}, None, "pR")',
            "if tcp is not None:",
            "    p, R, J = _with_tool(p, R, J, tcp)",
            "return _select(p, R, J, out)",
        ]

    def _print_SeedGravity(self, function: SeedGravity) -> str:
        routine = function.routine
        body = [
            f"res = {self._call(routine)}",
            *self._slow_path(routine, self._seed_checks(routine)),
            "return res",
        ]
        lines = [
            f"def {routine.name}(q, load=None, COM=None):",
            *indent(self._print(routine.doc).split("\n")),
        ]
        return "\n".join(lines + indent(body))

    def _prelude(self) -> list[str]:
        return ["_F8 = _np.dtype(_np.float64)"]
