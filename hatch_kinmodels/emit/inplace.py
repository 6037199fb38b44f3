"""numpy statements that reuse their temporaries: ``x = a*b - c*d`` as in-place operations.

A batch expression printed as one line (``x7 = c2*x0 - s0*s2``) makes numpy allocate a
new array for every operation and, for an output entry, copy the last one into the
strided output. ``statements`` writes the same operations, in the same order on the
same operands, as three-address code that computes into arrays it already holds
(``x7 = c2 * x0``, ``_t1 = s0 * s2``, ``_np.subtract(x7, _t1, x7)``) and writes an
output entry's last operation straight into the output (``_np.subtract(_t1, _t2,
J[i:j, 0, 4])``). The results are bit for bit those of the line: the expression's tree
is Python's parse of that very line, each operation the ufunc Python's operator calls,
on the same operands in the same order. Anything the rewriting does not know (a power,
a comparison) keeps the line as it was.
"""

from __future__ import annotations

import ast
from collections.abc import Collection

__all__ = ["statements"]

_OPERATORS: dict[type, tuple[str, str]] = {
    ast.Add: ("+", "add"),
    ast.Sub: ("-", "subtract"),
    ast.Mult: ("*", "multiply"),
    ast.Div: ("/", "divide"),
}
"""Python's operators of the printed expressions: their symbol and numpy ufunc."""


class _Unknown(Exception):
    """The expression holds a node the rewriting leaves alone."""


class _Writer:
    """The lines of one statement: ``target`` takes the first new array, or the output
    view ``into`` takes the last operation."""

    def __init__(self, target: str | None, into: str | None, scalars: Collection[str]) -> None:
        self.target, self.into, self.scalars = target, into, scalars
        self.lines: list[str] = []
        self.temporaries: list[str] = []
        self.arrays: set[int] = set()  # the ids of the tree's nodes that are arrays

    def new(self) -> str:
        """A name for a new array: the target first, then ``_t1``, ``_t2`` ..."""
        if self.target is not None and self.target not in self.temporaries:
            name = self.target
        else:
            name = f"_t{len(self.temporaries) + (self.target is None)}"
        self.temporaries.append(name)
        return name

    def mark(self, node: ast.AST) -> bool:
        """Record which nodes of ``node``'s tree are arrays (they read a name that is not a
        number: not a scalar argument, not a module such as ``_np``); whether it is one."""
        if isinstance(node, ast.Name):
            array = node.id not in self.scalars and not node.id.startswith("_")
        else:
            array = False
            for child in ast.iter_child_nodes(node):
                array = self.mark(child) or array
        if array:
            self.arrays.add(id(node))
        return array

    def is_array(self, node: ast.AST) -> bool:
        return id(node) in self.arrays

    def value(self, node: ast.AST, last: bool = False) -> tuple[str, bool]:
        """The text of ``node``'s value and whether it is an array this statement made
        (so later operations may overwrite it); ``last`` writes it into ``into``."""
        if isinstance(node, ast.Name):
            return node.id, False
        if isinstance(node, ast.Constant):
            return repr(node.value), False
        if not self.is_array(node):  # numbers only: as it was, as one operand
            text = ast.unparse(node)
            return (text if _is_signed_number(node) else f"({text})"), False
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            x = self.value(node.operand)
            return self._apply("_np.negative", [x], f"-{x[0]}", last)
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            left, right = self.value(node.left), self.value(node.right)
            symbol, ufunc = _OPERATORS[type(node.op)]
            text = f"{left[0]} {symbol} {right[0]}"
            return self._apply(f"_np.{ufunc}", [left, right], text, last)
        if isinstance(node, ast.Call) and _is_ufunc(node):
            values = [self.value(a) for a in node.args]
            function = ast.unparse(node.func)
            text = f"{function}({', '.join(t for t, _ in values)})"
            return self._apply(function, values, text, last)
        raise _Unknown

    def _apply(
        self, ufunc: str, operands: list[tuple[str, bool]], text: str, last: bool
    ) -> tuple[str, bool]:
        """One operation: ``ufunc`` of the operands written into the output view (the
        statement's last operation), else over the first operand this statement made,
        else ``text`` (the operation in Python's syntax) into a new array."""
        mine = [name for name, own in operands if own]
        out = self.into if last and self.into else mine[0] if mine else None
        if out is None:
            out = self.new()
            self.lines.append(f"{out} = {text}")
        else:
            self.lines.append(f"{ufunc}({', '.join(t for t, _ in operands)}, {out})")
        return out, True


def _is_signed_number(node: ast.AST) -> bool:
    """``-0.316``: an operand that needs no parentheses next to ``+ - * /``."""
    return (
        isinstance(node, ast.UnaryOp)
        and isinstance(node.op, ast.USub)
        and isinstance(node.operand, ast.Constant)
    )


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


def statements(
    target: str | None, text: str, scalars: Collection[str] = (), into: str | None = None
) -> list[str]:
    """The lines computing the batch expression ``text`` into ``target`` (a new name) or
    into the output view ``into`` (``J[i:j, 0, 4]``), reusing the arrays they make.

    ``scalars`` names the arguments that are numbers, not arrays (a payload's mass): an
    operation on numbers alone stays as it is. Temporaries (``_t1`` ...) are deleted at
    the end; the target keeps its array."""
    plain = [f"{into} = {text}" if into else f"{target} = {text}"]
    writer = _Writer(target, into, scalars)
    try:
        tree = ast.parse(text, mode="eval").body
        writer.mark(tree)
        result, own = writer.value(tree, last=True)
    except _Unknown:
        return plain
    if not own or (target is not None and result != target):
        return plain  # a name, a number, or an expression of numbers only
    lines = writer.lines
    temporaries = [t for t in writer.temporaries if t != target]
    return [*lines, "del " + ", ".join(temporaries)] if temporaries else lines
