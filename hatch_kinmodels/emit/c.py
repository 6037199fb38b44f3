"""The C printer: a ModelModule (``routines``) becomes the source of a CPython extension.

``CExtensionPrinter().doprint(module)`` returns the text of one C file; the build stage
compiles it (``pipeline/toolchain.py``). It prints the same routines as the Python printer
(no second derivation): each public function's one-configuration routine (and its
payload-free variant) becomes a kernel, straight-line C over doubles, and the pasted
runtime (``emit/runtime/extension.c``, over NumPy's C API) runs it for one configuration
or loops it over a batch with the GIL released (a ``wide`` function's batch runs its wide
kernel, the same statements over ``km_v`` vectors, one configuration per lane, printed by
:class:`CWideExpressionPrinter`); the seed's pose function also applies
its ``out`` there when it has no tool. The Python wrapper module that keeps the public API,
docstrings and argument checks is printed by ``emit/wrapper.py``.

Expressions are printed by :class:`CExpressionPrinter`: the rules every printer shares
(``rules.ExactRules``: strict, floats that round-trip, small powers as products, in the
same operation order as the Python printer, so that with ``-ffp-contract=off`` the
compiled code rounds as the Python module does) in C's syntax: integers and rationals
as double literals (``2.0``, ``1.0/3.0``), ``pow(b, e)``.

Output is deterministic and ASCII; identifiers are the printer's own (``k_fk``,
``q0``, ``x12``) or come from the validated robot name (ASCII letters, digits, ``_``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import sympy as sp
from sympy.printing.c import C99CodePrinter, known_functions_C99
from sympy.printing.printer import Printer

from .. import __version__
from ..errors import KinModelsError
from ..routines.model import IkFunction, ModelFunction, ModelModule, SeedGravity, SeedPose
from ..routines.routine import ArgumentKind, Doc, Output, Routine
from .fastprint import FastText
from .ik import c_solver
from .python import (
    HEADER,
    SEED_GRAVITY_PARAMETERS,
    SEED_POSE_PARAMETERS,
    PythonModulePrinter,
    _ik_general,
    doc_lines,
)
from .rules import FUNCTIONS, ExactRules
from .runtime import c_helper, extension_name

__all__ = [
    "ZERO_FILL",
    "ZERO_SHARE",
    "ZERO_STORES",
    "CExpressionPrinter",
    "CExtensionPrinter",
    "extension_name",
]

ZERO_FILL = 16
ZERO_SHARE = 0.4
ZERO_STORES = 256
"""An output with at least ``ZERO_FILL`` structural zeros (the Jacobian columns of joints
that do not move a frame, M between branches) is zero-filled by one ``memset`` and only its
other entries are stored: a frames Jacobian of a 30-joint tree is mostly zeros, and one
store each doubled the kernel the compiler has to optimise. Except a small output (at most
``ZERO_STORES`` entries) with fewer than ``ZERO_SHARE`` zeros, such as the poses of a few
frames (a quarter zeros: their last rows), whose zeros are stored one by one: the ``memset``
of its whole block before its stores made the Panda's ``fk_frames`` batch 0.17 instead of
0.13 us per configuration."""


SINCOS_GROUP = 4
"""A kernel's angles go to the runtime's ``km_sincos`` in groups of this many (the lanes
of a vector on x86: four; two on arm64, which divides it), padded with zeros."""


def sincos_angles(routine: Routine) -> tuple[Any, ...]:
    """The angles of the routine's bindings ``cos(angle)`` and ``sin(angle)`` whose angle
    reads only its arguments, in their order: a kernel computes their cosines and sines
    together, up front, by the runtime's ``km_sincos`` (a wide kernel by ``kmv_sincos``,
    the same operations in each lane), not one libm call each. Any other sine or cosine
    is libm's, in a kernel and a wide kernel alike."""
    inputs = {symbol for argument in routine.arguments for symbol in argument.symbols}
    angles: dict[Any, None] = {}
    for _, expr in routine.bindings:
        if expr.func in (sp.cos, sp.sin) and expr.args[0].free_symbols <= inputs:
            angles.setdefault(expr.args[0])
    return tuple(angles)


STREAM_ENTRIES = 256
"""A wide kernel's output of at least this many entries (a multiple of four) also gets the
non-temporal stores of a batch whose outputs do not fit in the caches (``wide_kernel``):
a floating humanoid's mass matrix (1296 entries a row) and the like; smaller outputs keep
one copy of their stores (their batches reach the runtime's ``KM_STREAM_BYTES`` only from
thousands of rows, and the copies would cost compile time)."""


FAST_LINES = 1000
"""A kernel of at most this many lines (bindings and outputs) also gets a fast copy,
compiled for AVX on x86 (``x_<name>``), which one configuration runs where the processor
has AVX: VEX's three-operand instructions need fewer register copies (about 8% off one call
of the Panda's ``fk_jacobian``). Larger kernels do not: their compile time would double for
a gain that their arithmetic, not the call, dwarfs (a wide function has one anyway)."""


def fast_kernel(routine: Routine) -> bool:
    """Whether ``routine``'s kernel gets a fast (AVX) copy: ``FAST_LINES``."""
    lines = len(routine.bindings) + sum(len(o.entries) for o in routine.outputs)
    return lines <= FAST_LINES


def within_limits(routine: str, **sizes: int) -> None:
    """Refuse (one line) a routine that needs more than the C runtime's fixed stack arrays
    hold: ``arrays`` per-configuration arguments (``KM_MAX_ARRAYS``), ``shared`` numbers
    (``KM_MAX_SHARED``), ``outputs`` (``KM_MAX_OUTPUTS``), ``dims`` of an output with its
    batch axis (``KM_MAX_DIMS``); the limits are read from the runtime that is pasted."""
    runtime = c_helper("extension")
    for name, size in sizes.items():
        limit = runtime.limit(name.upper())
        if size > limit:
            raise KinModelsError(
                f"function {routine} needs {size} {name}, more than the C runtime holds "
                f'(KM_MAX_{name.upper()} = {limit}); use backend = "python" for this robot'
            )


class CExpressionPrinter(ExactRules, C99CodePrinter):
    """C99 over doubles for one configuration; refuses what it cannot print exactly."""

    printmethod = "_kinmodels_c"

    def __init__(self, settings: dict | None = None) -> None:
        # order "none": sympy's canonical argument order, as the Python printer prints
        super().__init__({"strict": True, "order": "none", **(settings or {})})
        self.known_functions = {name: name for name in FUNCTIONS}
        self._printed: dict = {}
        self.fast = FastText(self)
        """sympy's text of the derivations' expressions, without its per-node dispatch."""

    def doprint(self, expr, assign_to=None) -> str:  # type: ignore[override]
        """The text of ``expr``, remembered (one module prints the same bindings often)."""
        if assign_to is not None:
            return super().doprint(expr, assign_to)
        text = self._printed.get(expr)
        if text is None:
            text = self._printed[expr] = self.fast.text(expr)
        return text

    # -- the target's syntax (the rules are ExactRules') ------------------------
    def integer(self, value: int) -> str:
        return f"{value}.0"

    def function(self, name: str) -> str:
        return name

    def power(self, base, exp) -> str:
        return f"pow({self._print(base)}, {self._print(exp)})"

    _print_Function = ExactRules._print_Function_like
    _print_cos = _print_sin = _print_atan2 = _print_Function

    def _print_Symbol(self, expr) -> str:
        return expr.name


class CWideExpressionPrinter(CExpressionPrinter):
    """The same C text over ``km_v``, a vector of doubles, one configuration in each lane:
    the functions through the runtime's lane-by-lane ``kmv_<name>`` (each lane calls the
    same libm function as the kernel), numbers as scalars (C widens them to every lane)."""

    def function(self, name: str) -> str:
        return f"kmv_{name}"

    def vector(self, expr) -> str:
        """``expr`` as a ``km_v`` value: a number (no symbol) splatted, since a vector is
        not initialised by a double; anything else as printed."""
        text = self.doprint(expr)
        return text if getattr(expr, "free_symbols", None) else f"(km_v)KM_SPLAT({text})"

    def power(self, base, exp) -> str:
        if not exp.is_Number:
            raise ValueError(f"a power of a symbolic exponent in a wide kernel: {exp}")
        return f"kmv_pow({self._print(base)}, {self._print(exp)})"


# C99CodePrinter has its own printers for many functions (exp, log, ...); only the listed
# functions print, every other one is refused by name
for _name in dir(C99CodePrinter):
    if _name.startswith("_print_") and _name[7:] in known_functions_C99:
        setattr(CExpressionPrinter, _name, CExpressionPrinter._print_Function)


def _refuse(self, expr) -> str:
    return self._print_not_supported(expr)


# no infinities, NaN or named constants (M_PI, ...): the routines hold only finite floats
for _name in (
    "Infinity",
    "NegativeInfinity",
    "NaN",
    "ComplexInfinity",
    "NumberSymbol",
    "Pi",
    "Exp1",
    "EulerGamma",
    "GoldenRatio",
    "Catalan",
    "ImaginaryUnit",
):
    setattr(CExpressionPrinter, f"_print_{_name}", _refuse)


class CExtensionPrinter(Printer):
    """Prints a ModelModule as the C source of its extension module."""

    printmethod = "_kinmodels_cext"

    def __init__(self, settings: dict | None = None) -> None:
        super().__init__(settings)
        self.expr = CExpressionPrinter()
        self.wide = CWideExpressionPrinter()
        self.entries: list[str] = []
        """``{"name", (PyCFunction)..., METH_FASTCALL, doc}`` lines of the method table."""
        self.slots = 0
        """The public functions printed so far (``km_entry``), each with its pool of
        results (``KM_ENTRIES``)."""

    def doprint(self, node: Any) -> str:  # type: ignore[override]
        return self._print(node)

    # -- the module -------------------------------------------------------------------
    def _print_ModelModule(self, module: ModelModule) -> str:
        self.entries = []
        self.slots = 0
        name = extension_name(module.name)
        runtime = c_helper("extension")
        pose = any(isinstance(f, SeedPose) for f in module.functions)  # km_pose is used
        functions = [text for f in module.functions if (text := self._print(f))]
        header = [
            f"/* {HEADER.format(version=__version__)}",
            f"   The compiled functions of robot {module.name} (called by {module.name}.py).",
            "   Inputs (sha256):",
            *(f"     {digest}" for digest in module.digests),
            "*/",
            "",
            runtime.head.rstrip("\n"),
            "",
            f"#define KM_NJ {module.nj}",
            f"#define KM_NQ {module.nq}",
            f"#define KM_NV {module.nv}",
            *(["#define KM_POSE"] if pose else []),
            f"#define KM_ENTRIES {max(self.slots, 1)}",
            "",
            runtime.text.rstrip("\n"),
        ]
        table = [
            "static PyMethodDef km_methods[] = {",
            *(f"    {entry}" for entry in self.entries),
            '    {"_bind", (PyCFunction)(void (*)(void))km_bind, METH_FASTCALL, NULL},'
            "    {NULL, NULL, 0, NULL},",
            "};",
            "",
            "static PyModuleDef_Slot km_slots[] = {",
            "    {Py_mod_exec, (void *)km_exec},",
            "    {0, NULL},",
            "};",
            "",
            "static struct PyModuleDef km_module = {",
            f'    PyModuleDef_HEAD_INIT, "{name}", NULL, sizeof(km_state), km_methods, km_slots,',
            "    km_traverse, km_clear, km_free,",
            "};",
            "",
            f"PyMODINIT_FUNC PyInit_{name}(void) {{ return PyModuleDef_Init(&km_module); }}",
        ]
        return "\n\n".join(["\n".join(header), *functions, "\n".join(table)]) + "\n"

    # -- kernels ------------------------------------------------------------------------
    def kernel(self, cname: str, routine: Routine, fast: bool = False) -> str:
        """``static void k_<cname>(a, s, o)``: the routine's outputs for one configuration
        (``fast``: ``x_<cname>``, the same statements compiled for AVX, x86 only)."""
        head = "KM_WIDE static void x_" if fast else "static void k_"
        signature = "(const double *const *a, const double *s, double *const *o) {"
        lines = self._body(routine, f"{head}{cname}{signature}", "double", self.expr, fast)
        for k, output in enumerate(routine.outputs):
            zeros = sum(1 for e in output.entries if e == 0)
            size = len(output.entries)
            fill = zeros >= ZERO_FILL and (zeros >= ZERO_SHARE * size or size > ZERO_STORES)
            if fill:
                lines.append(f"    memset(o[{k}], 0, {len(output.entries)} * sizeof(double));")
            for i, entry in enumerate(output.entries):
                if not (fill and entry == 0):
                    lines.append(f"    o[{k}][{i}] = {self.expr.doprint(entry)};")
        lines.append("}")
        if fast:
            return "\n".join(["#ifdef KM_X86", *lines, "#endif"])
        return "\n".join(lines)

    def wide_kernel(self, cname: str, routine: Routine) -> str:
        """``static void w_<cname>(a, s, o, stream)``: the kernel's statements over ``km_v``
        for ``KM_LANES`` configurations (``a[l]``, ``o[l]`` lane l's arrays and outputs), the
        same operations in each lane; a batch runs it (the runtime's ``km_run``). Its
        outputs are stored four entries at a time (``km_store4``: a transpose, then one
        store of four numbers a lane; one store a number was the largest cost of a
        floating humanoid's mass matrix), zeros too, after the bindings, each lane's rows
        from first to last. An output of at least ``STREAM_ENTRIES`` entries, a multiple of
        four, also has the stores of a batch too large for the caches (``stream``, the
        runtime's ``km_streams``): non-temporal, in groups of four entries 32-byte aligned
        (``km_stream4``; from entry 2, after a pair, when its rows are 16 bytes off, bit
        ``k + 1`` of ``stream``), so each line of memory is written whole by two
        consecutive stores (groups across lines, or of 16-byte halves, made the humanoid's
        batch slower than ordinary stores)."""
        head = (
            f"KM_WIDE static void w_{cname}(const double *(*a)[KM_MAX_ARRAYS], const double *s, "
            "double *(*o)[KM_MAX_OUTPUTS], int stream) {"
        )
        lines = self._body(routine, head, "km_v", self.wide)
        lines.insert(3, "    (void)stream;")
        for k, output in enumerate(routine.outputs):
            values = [self.wide.vector(entry) for entry in output.entries]
            size = len(values)
            blocks = size // 4 * 4
            ordinary = [
                f"km_store4(o, {k}, {i}, {', '.join(values[i : i + 4])});"
                for i in range(0, blocks, 4)
            ] + [
                f"{{ const km_v e = {values[i]}; KM_STORE(o, {k}, {i}, e); }}"
                for i in range(blocks, size)
            ]
            if size < STREAM_ENTRIES or size % 4:
                lines += [f"    {line}" for line in ordinary]
                continue
            aligned = [
                f"km_stream4(o, {k}, {i}, {', '.join(values[i : i + 4])});"
                for i in range(0, size, 4)
            ]
            shifted = [
                f"km_stream2(o, {k}, 0, {values[0]}, {values[1]});",
                *(
                    f"km_stream4(o, {k}, {i}, {', '.join(values[i : i + 4])});"
                    for i in range(2, size - 2, 4)
                ),
                f"km_stream2(o, {k}, {size - 2}, {values[size - 2]}, {values[size - 1]});",
            ]
            lines.append(f"    if (stream & {2 << k}) {{")
            lines += [f"        {line}" for line in shifted]
            lines.append("    } else if (stream) {")
            lines += [f"        {line}" for line in aligned]
            lines.append("    } else {")
            lines += [f"        {line}" for line in ordinary]
            lines.append("    }")
        lines.append("}")
        return "\n".join(lines)

    def _body(
        self, routine: Routine, head: str, kind: str, printer: Any, fast: bool = False
    ) -> list[str]:
        """A kernel's head, the arguments it uses and its bindings, in C type ``kind``
        (``double``: one configuration, its angles' cosines and sines by the runtime's
        ``km_sincos``, or with ``fast`` (the AVX copy) in vectors of four, two at a time
        by ``km_sincos2_x`` and one by ``kmv_sincos``, inlined; ``km_v``: one per lane,
        read by KM_LOAD and the shared numbers by KM_SPLAT), each printed by
        ``printer``."""
        used = routine.used_symbols()
        lines = [head, "    (void)a;", "    (void)s;"]
        lane = kind == "km_v"
        arrays = [arg for arg in routine.arguments if arg.per_configuration]
        shared = [s for arg in routine.arguments if not arg.per_configuration for s in arg.symbols]
        for k, argument in enumerate(arrays):
            for i, symbol in enumerate(argument.symbols):
                if symbol in used:
                    value = f"KM_LOAD(a, {k}, {i})" if lane else f"a[{k}][{i}]"
                    lines.append(f"    const {kind} {symbol} = {value};")
        for i, symbol in enumerate(shared):
            if symbol in used:
                value = f"KM_SPLAT(s[{i}])" if lane else f"s[{i}]"
                lines.append(f"    const {kind} {symbol} = {value};")
        angles = sincos_angles(routine)
        if angles and lane:
            for k, angle in enumerate(angles):
                lines.append(f"    km_v km_c{k}, km_s{k};")
                lines.append(f"    kmv_sincos({printer.doprint(angle)}, &km_c{k}, &km_s{k});")
        elif angles and fast:
            size = -(-len(angles) // SINCOS_GROUP) * SINCOS_GROUP
            values = [printer.doprint(a) for a in angles] + ["0.0"] * (size - len(angles))
            vectors = size // SINCOS_GROUP
            for v in range(vectors):
                group = ", ".join(values[v * SINCOS_GROUP : (v + 1) * SINCOS_GROUP])
                lines.append(f"    const km_v km_x{v} = {{{group}}};")
                lines.append(f"    km_v km_c{v}, km_s{v};")
            for v in range(0, vectors - 1, 2):
                lines.append(
                    f"    km_sincos2_x(km_x{v}, km_x{v + 1}, &km_c{v}, &km_s{v}, &km_c{v + 1}, "
                    f"&km_s{v + 1});"
                )
            if vectors % 2:
                v = vectors - 1
                lines.append(f"    kmv_sincos(km_x{v}, &km_c{v}, &km_s{v});")
        elif angles:
            size = -(-len(angles) // SINCOS_GROUP) * SINCOS_GROUP
            values = [printer.doprint(a) for a in angles] + ["0.0"] * (size - len(angles))
            lines.append(f"    double km_x[{size}] = {{{', '.join(values)}}};")
            lines.append(f"    double km_c[{size}], km_s[{size}];")
            lines.append(f"    km_sincos({size}, km_x, km_c, km_s);")
        index = {angle: k for k, angle in enumerate(angles)}
        for symbol, expr in routine.bindings:
            k = index.get(expr.args[0]) if expr.func in (sp.cos, sp.sin) else None
            if k is None:
                text = printer.vector(expr) if lane else printer.doprint(expr)
            else:
                part = "c" if expr.func is sp.cos else "s"
                if lane:
                    text = f"km_{part}{k}"
                elif fast:
                    text = f"km_{part}{k // SINCOS_GROUP}[{k % SINCOS_GROUP}]"
                else:
                    text = f"km_{part}[{k}]"
            lines.append(f"    const {kind} {symbol} = {text};")
        return lines

    def descriptor(
        self,
        cname: str,
        routine: Routine,
        outputs: Sequence[Output],
        zero: str | None = None,
        none_is_zero: bool = False,
        out: bool = False,
        wide: bool = False,
        fast: bool = False,
    ) -> str:
        """The km_function of kernel ``k_<cname>`` and its output sizes and shapes
        (``zero``: the descriptor of its payload-free variant; ``none_is_zero``: a mass of
        None runs it too, as the seed's gravity function has it; ``out``: a model
        function, which takes ``out=`` and batches; ``wide``: a batch runs ``w_<cname>``,
        ``KM_LANES`` configurations at a time; ``fast``: on x86 one configuration (and a
        batch's rows without a wide kernel) runs ``x_<cname>``, the kernel compiled for
        AVX, where it can)."""
        arrays = sum(1 for a in routine.arguments if a.per_configuration)
        kinds = [a.kind for a in routine.arguments if not a.per_configuration]
        if kinds not in ([], [ArgumentKind.MASS, ArgumentKind.POINT]):  # what the runtime reads
            raise ValueError(f"{routine.name}: shared arguments {[k.value for k in kinds]}")
        shared = [a.size for a in routine.arguments if not a.per_configuration]
        dims = max((len(o.shape) + 1 for o in outputs), default=0)  # the batch axis too
        within_limits(
            routine.name, arrays=arrays, shared=sum(shared), outputs=len(outputs), dims=dims
        )
        shared = sum(shared)
        sizes = ", ".join(str(len(o.entries)) for o in outputs)
        dims = ", ".join(str(k) for o in outputs for k in (len(o.shape), *o.shape))
        variant = f"&f_{zero}" if zero else "NULL"
        # the kernel's statements: helper threads start from the same work (km_min_batch)
        cost = len(routine.bindings) + sum(1 for o in outputs for e in o.entries if e != 0)
        return "\n".join(
            [
                f"static const npy_intp z_{cname}[] = {{{sizes}}};",
                f"static const npy_intp d_{cname}[] = {{{dims}}};",
                f'static const km_function f_{cname} = {{"{routine.name}", k_{cname}, {arrays}, '
                f"{shared}, {len(outputs)}, z_{cname}, {variant}, d_{cname}, "
                f"{int(none_is_zero)}, {int(out)}, {f'w_{cname}' if wide else 'NULL'}, "
                f"{f'KM_X86_ONLY(x_{cname})' if fast else 'NULL'}, {cost}}};",
            ]
        )

    def entry_point(
        self, name: str, runner: str, names: Sequence[str], parameters: str, doc: Doc
    ) -> str:
        """The public C function ``<name>`` (its text signature ``parameters`` and docstring
        ``doc``, the Python module's) and the strict ``_<name>``: ``runner`` over the
        parameters ``names`` of ``f_<name>`` (``km_dispatch``)."""
        if len(names) > c_helper("extension").limit("PARAMS"):
            raise ValueError(f"{name}: {len(names)} parameters")
        text = "\n".join([f"{name}($module, {parameters})", "--", "", *doc_lines(doc)])
        flags = "METH_FASTCALL | METH_KEYWORDS"
        self.entries += [
            f'{{"{name}", (PyCFunction)(void (*)(void))py_{name}, {flags}, doc_{name}}},',
            f'{{"_{name}", (PyCFunction)(void (*)(void))ps_{name}, {flags}, NULL}},',
        ]
        quoted = ", ".join(f'"{n}"' for n in names)
        slot, self.slots = self.slots, self.slots + 1
        lines = [
            f"static const char *const n_{name}[] = {{{quoted}}};",
            f"static PyObject *i_{name}[{len(names)}];",
            f"static const km_entry e_{name} = {{&f_{name}, {int(runner == 'km_pose')}, "
            f"{len(names)}, n_{name}, i_{name}, {slot}}};",
            f"static const char doc_{name}[] =",
            *(f"    {line}" for line in c_string(text)),
            "    ;",
        ]
        # the public one inlines km_dispatch (its descriptor folded in); the strict one,
        # called after the wrapper's conversions, runs the shared km_dispatch_any
        for prefix, strict, dispatch in (("py", 0, "km_dispatch"), ("ps", 1, "km_dispatch_any")):
            lines += [
                f"static PyObject *{prefix}_{name}(PyObject *self, PyObject *const *args, "
                "Py_ssize_t nargs,",
                "                         PyObject *kwnames) {",
                f"    return {dispatch}(self, &e_{name}, {strict}, args, nargs, kwnames);",
                "}",
            ]
        return "\n".join(lines)

    def _function(
        self,
        routine: Routine,
        parameters: str,
        doc: Doc,
        runner: str = "km_call",
        none_is_zero: bool = False,
        out: bool = False,
        names: Sequence[str] | None = None,
        wide: bool = False,
        copy: bool = True,
    ) -> str:
        """Kernel, descriptor and entry points of one routine (and the kernel of its
        payload-free variant, run when the mass is 0), run by ``runner``; with ``out``,
        it takes ``out=`` and batches (the kernel for each row; with ``wide``, its wide
        kernel over ``KM_LANES`` configurations at a time, the kernel for the rest, and
        its fast kernel, compiled for AVX on x86, unless ``copy`` is false). ``names``: its
        parameters when they are not the routine's arguments (and ``out``)."""
        name = routine.name
        parts = []
        zero = routine.zero_load
        fast = (wide and copy) or fast_kernel(routine)
        if zero is not None:
            cname = f"{name}_zero"
            if wide:
                parts.append(self.wide_kernel(cname, zero))
            if fast:
                parts.append(self.kernel(cname, zero, fast=True))
            parts += [
                self.kernel(cname, zero),
                self.descriptor(cname, zero, zero.outputs, out=out, wide=wide, fast=fast),
            ]
        variant = f"{name}_zero" if zero is not None else None
        if wide:
            parts.append(self.wide_kernel(name, routine))
        if fast:
            parts.append(self.kernel(name, routine, fast=True))
        parts += [
            self.kernel(name, routine),
            self.descriptor(name, routine, routine.outputs, variant, none_is_zero, out, wide, fast),
        ]
        if names is None:
            names = [a.name for a in routine.arguments] + (["out"] if out else [])
        parts.append(self.entry_point(name, runner, names, parameters, doc))
        return "\n\n".join(parts)

    def _print_ModelFunction(self, function: ModelFunction) -> str:
        # the batch runs the one-configuration kernel for each row (or its wide kernel,
        # the same operations lane by lane): batch equals scalar
        single = function.single
        parameters = PythonModulePrinter.parameters(single)
        wide, copy = function.wide, function.fast
        return self._function(single, parameters, function.doc, out=True, wide=wide, copy=copy)

    def _print_SeedPose(self, function: SeedPose) -> str:
        # km_pose(q, tcp, out): the whole result when there is no tool
        routine = function.routine
        if [o.shape for o in routine.outputs][:2] != [(3,), (3, 3)]:
            raise ValueError(f"{routine.name}: the outputs are not p, R, J")
        names = ("q", "tcp", "out")  # the seed's parameters, not the routine's
        return self._function(routine, SEED_POSE_PARAMETERS, routine.doc, "km_pose", names=names)

    def _print_IkFunction(self, function: IkFunction) -> str:
        """The chain's references and limits, the runtime (``emit/runtime/ik.c``: the
        subproblems' helpers, the entry point ``ik``) and the class's solver with the
        chain's constants folded in (``emit/ik.py``)."""
        g = function.geometry

        def number(v: float) -> str:
            return ("-INFINITY" if v < 0 else "INFINITY") if math.isinf(v) else repr(float(v))

        n = len(g.H)
        lines = [
            f"#define KM_IK_N {n}",
            f"#define KM_IK_MAX {g.max_solutions}",
            f"#define KM_IK_PIVOT {int(g.pivot is not None)}",
            *(
                f"static const double KM_IK_{name}[{n}] = "
                f"{{{', '.join(number(v) for v in values)}}};"
                for name, values in (("REF", g.reference), ("LO", g.lower), ("HI", g.upper))
            ),
            f"static const int KM_IK_SLIDE[{n}] = {{{', '.join(str(int(v)) for v in g.slide)}}};",
            c_helper("ik").text.rstrip("\n"),
            "",
            c_solver(function.program),
        ]
        self.entries.append('{"_ik", (PyCFunction)(void (*)(void))py_ik, METH_FASTCALL, NULL},')
        if not _ik_general(function):  # the public ik itself: no Python call in between
            text = "\n".join(
                ["ik($module, T, q_near=None, limits=True)", "--", "", *doc_lines(function.doc)]
            )
            lines[0:0] = ["#define KM_IK_DIRECT"]
            lines += [
                "static const char doc_ik[] =",
                *(f"    {x}" for x in c_string(text)),
                "    ;",
            ]
            flags = "METH_FASTCALL | METH_KEYWORDS"
            self.entries.append(
                f'{{"ik", (PyCFunction)(void (*)(void))py_ik_direct, {flags}, doc_ik}},'
            )
        return "\n".join(lines)

    def _print_SeedGravity(self, function: SeedGravity) -> str:
        # the seed's load=None is no payload, as 0 is
        routine = function.routine
        return self._function(routine, SEED_GRAVITY_PARAMETERS, routine.doc, none_is_zero=True)


def c_string(text: str) -> list[str]:
    """``text`` as the lines of a C string literal: ASCII, one ``"...\\n"`` a line, with
    quotes, backslashes, ``?`` (no trigraphs) and every other byte escaped."""
    lines = []
    for line in text.split("\n"):
        out = []
        for byte in line.encode("utf-8"):
            char = chr(byte)
            if char in '"\\?':
                out.append("\\" + char)
            elif 32 <= byte < 127:
                out.append(char)
            else:
                out.append(f"\\{byte:03o}")
        lines.append(f'"{"".join(out)}\\n"')
    lines[-1] = lines[-1][:-3] + '"'  # no newline after the last line
    return lines
