"""The wrapper printer: the Python module of a robot whose functions run compiled C.

``CWrapperPrinter().doprint(module)`` prints ``<name>.py`` for ``backend = "c"``: the
same public API, docstrings, constants, argument checks and error messages as the
Python printer's module (it is a subclass that only replaces the lines that compute),
with ``BACKEND = 'c'``. Where the Python module computes, it calls the extension
``_kinmodels_<name>`` (``emit/c.py``), loaded from the file beside it
(``emit/runtime/extension.py``), and views the bytearray it returns with numpy, as the
Python module views its packed buffer: one configuration is one C call and no
arithmetic in Python; a batch is one C call over C-contiguous float64 arrays.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..routines.model import ModelModule
from ..routines.routine import Output, Routine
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
        return [*super()._helpers(module), helper("extension"), load]

    # -- results ----------------------------------------------------------------------
    @staticmethod
    def _views(
        outputs: Sequence[Output], call: str, target: str = "return", n: str = ""
    ) -> list[str]:
        """Lines that call the extension and view its bytearray as the outputs.

        ``n``: the batch size's name (each output then holds N configurations, one
        output after the other).
        """

        def shape(output: Output) -> str:
            dims = [n] if n else []
            dims += [str(k) for k in output.shape]
            return "(" + ", ".join(dims) + ("," if len(dims) == 1 else "") + ")"

        if len(outputs) == 1:
            return [f"{target} _nd({shape(outputs[0])}, _F8, {call}, 0)"]
        views, offset = [], 0
        for output in outputs:
            start = f"{offset} * {n}" if n and offset else str(offset)
            views.append(f"_nd({shape(output)}, _F8, buf, {start})")
            offset += 8 * len(output.entries)
        return [f"buf = {call}", f"{target} {', '.join(views)}"]

    @staticmethod
    def _arguments(routine: Routine) -> list[str]:
        """The extension's arguments: per-configuration arrays, then shared numbers."""
        arrays = [a.name for a in routine.arguments if a.per_configuration]
        shared = [str(s) for a in routine.arguments if not a.per_configuration for s in a.symbols]
        return arrays + shared

    # -- one configuration ------------------------------------------------------------
    def _single_body(self, single: Routine) -> list[str]:
        name = single.name
        rest: list[str] = []
        if single.zero_load is not None:
            call = f"_c.{name}_zero({', '.join(self._arguments(single.zero_load))})"
            rest += ["if not load:  # no payload (0 or None)"]
            rest += indent(self._views(single.zero_load.outputs, call))
        rest += self._shared_conversions(single)
        call = f"_c.{name}({', '.join(self._arguments(single))})"
        return rest + self._views(single.outputs, call)

    def _batch_function(self, routine: Routine) -> str:
        arrays = [a.name for a in routine.arguments if a.per_configuration]
        shared = [str(s) for a in routine.arguments if not a.per_configuration for s in a.symbols]
        contiguous = [f"_np.ascontiguousarray({a})" for a in arrays]
        call = f"_c.{routine.name}_batch({', '.join(contiguous + shared)})"
        lines = [
            f"def _{routine.name}_batch({', '.join(arrays + shared)}):",
            "    n = q.shape[0]",
            *indent(self._views(routine.outputs, call, n="n")),
        ]
        return "\n".join(lines)

    # -- the seed's functions ---------------------------------------------------------
    def _seed_pose_values(self, routine: Routine, extra: Sequence[str] = ()) -> list[str]:
        call = f"_c.{routine.name}(q)"
        return [*extra, *self._views(routine.outputs, call, "p, R, J =")]

    def _seed_gravity_body(self, routine: Routine) -> list[str]:
        zero = routine.zero_load
        assert zero is not None
        rest = ["if not load:  # no payload (0 or None)"]
        rest += indent(self._views(zero.outputs, f"_c.{routine.name}_zero(q)"))
        rest += [
            "load = float(load)",
            "com0, com1, com2 = (0.0, 0.0, 0.0) if COM is None else _com3(COM)",
        ]
        call = f"_c.{routine.name}({', '.join(self._arguments(routine))})"
        return rest + self._views(routine.outputs, call)
