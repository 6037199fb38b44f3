"""numpy statements that reuse their arrays: ``x = a*b - c*d`` as in-place operations.

A batch expression printed as one line (``x7 = c2*x0 - s0*s2``) makes numpy allocate a
new array for every operation and, for an output entry, copy the last one into the
strided output. ``binding`` computes a binding's expression into the array of its first
operation and applies the rest there (``x7 = c2*x0``, ``x7 -= s0*s2``); ``output`` writes
an output entry's last operation straight into the output
(``_np.subtract(x19*x58, x21*x57, J[i:j, 0, 4])``). The results are bit for bit those
of the line: the tree is Python's parse of that very line, every operand is that line's
own text, and every operation is the ufunc Python's operator calls, on the same
operands, the only exchange being of the two operands of ``+`` or ``*``, which is exact
in IEEE arithmetic. An operation the rewriting does not know (a power) is assigned as
it was.
"""

from __future__ import annotations

import ast
from collections.abc import Collection

__all__ = ["binding", "output"]

_OPERATORS: dict[type, tuple[str, str]] = {
    ast.Add: ("+", "add"),
    ast.Sub: ("-", "subtract"),
    ast.Mult: ("*", "multiply"),
    ast.Div: ("/", "divide"),
}
"""Python's operators of the printed expressions: their symbol and numpy ufunc."""

_COMMUTATIVE = (ast.Add, ast.Mult)


class _Writer:
    """The lines of one statement over the parse of ``text``."""

    def __init__(self, text: str, scalars: Collection[str]) -> None:
        self.text, self.scalars = text, scalars
        self.tree = ast.parse(text, mode="eval").body
        self.arrays: set[int] = set()  # the ids of the tree's nodes that are arrays
        self._mark(self.tree)
        self.lines: list[str] = []

    def _mark(self, node: ast.AST) -> bool:
        """Record which nodes are arrays (they read a name that is not a number: not a
        scalar argument, not a module such as ``_np``); whether ``node`` is one."""
        if isinstance(node, ast.Name):
            array = node.id not in self.scalars and not node.id.startswith("_")
        else:
            array = False
            for child in ast.iter_child_nodes(node):
                array = self._mark(child) or array
        if array:
            self.arrays.add(id(node))
        return array

    def source(self, node: ast.AST) -> str:
        """``node``'s own text in the line (a whole expression wherever it is used)."""
        segment = ast.get_source_segment(self.text, node)
        assert segment is not None
        return segment

    def computed(self, node: ast.AST) -> bool:
        """Whether ``node`` is an array that an operation makes (not a name)."""
        return id(node) in self.arrays and not isinstance(node, ast.Name)

    def operation(self, node: ast.AST) -> tuple[str, list[ast.AST]] | None:
        """``node`` as (ufunc, operands) when it is an operation on arrays numpy can write
        into a given array; None otherwise."""
        if not self.computed(node):
            return None
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return f"_np.{_OPERATORS[type(node.op)][1]}", [node.left, node.right]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return "_np.negative", [node.operand]
        if isinstance(node, ast.Call) and _is_ufunc(node):
            return ast.unparse(node.func), list(node.args)
        return None

    def into(self, target: str, node: ast.AST) -> None:
        """Lines computing ``node`` into the new array ``target``: the first operation of
        the first computed operand makes it, the others apply there."""
        found = self.operation(node)
        mine = [k for k, x in enumerate(found[1]) if self.computed(x)] if found else []
        if not found or not mine:
            self.lines.append(f"{target} = {self.source(node)}")
            return
        ufunc, operands = found
        first = mine[0]
        self.into(target, operands[first])
        if isinstance(node, ast.BinOp):
            other = self.source(operands[1 - first])
            if first == 0 or isinstance(node.op, _COMMUTATIVE):
                self.lines.append(f"{target} {_OPERATORS[type(node.op)][0]}= {other}")
                return
        texts = [target if k == first else self.source(x) for k, x in enumerate(operands)]
        self.lines.append(f"{ufunc}({', '.join(texts)}, {target})")


def _is_ufunc(node: ast.Call) -> bool:
    """``_np.cos(x)``: a numpy function of the printer's (every one a ufunc, which takes
    its output array after its inputs)."""
    func = node.func
    return (
        not node.keywords
        and isinstance(func, ast.Attribute)
        and isinstance(func.value, ast.Name)
        and func.value.id == "_np"
    )


def binding(target: str, text: str, scalars: Collection[str] = ()) -> list[str]:
    """The lines computing the batch expression ``text`` into the new array ``target``,
    reusing the array its first operation makes. ``scalars`` names the arguments that are
    numbers, not arrays (a payload's mass): an operation on numbers alone stays as it is."""
    writer = _Writer(text, scalars)
    writer.into(target, writer.tree)
    return writer.lines


def output(view: str, text: str, scalars: Collection[str] = ()) -> str:
    """The line writing the batch expression ``text`` into the output ``view``
    (``J[i:j, 0, 4]``): its last operation's ufunc with ``view`` as the output, or an
    assignment of a name or a number."""
    writer = _Writer(text, scalars)
    found = writer.operation(writer.tree)
    if found is None:
        return f"{view} = {text}"
    ufunc, operands = found
    return f"{ufunc}({', '.join(writer.source(x) for x in operands)}, {view})"
