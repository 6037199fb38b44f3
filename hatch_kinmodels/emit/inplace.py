"""numpy statements that reuse their temporaries: ``x = a*b - c*d`` as in-place operations.

A batch expression printed as one line (``x7 = c2*x0 - s0*s2``) makes numpy allocate a
new array for every operation and, for an output entry, copy the last one into the
strided output. ``statements`` writes the same operations, in the same order on the
same operands, as three-address code that computes into arrays it already holds
(``x7 = c2*x0``, ``_t1 = s0*s2``, ``x7 -= _t1``) and writes an output entry's last
operation straight into the output (``_np.subtract(_t1, _t2, J[i:j, 0, 4])``). The
results are bit for bit those of the line: the expression's tree is Python's parse of
that very line, and the only reorderings are of ``+`` and ``*`` of two operands, which
are exact in IEEE arithmetic. Anything the rewriting does not know (a power, a
comparison) keeps the line as it was.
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
"""Python operators numpy computes in place: their symbol and ufunc."""

_COMMUTATIVE = (ast.Add, ast.Mult)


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
            return self._negative(node, last)
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return self._binary(node, last)
        if isinstance(node, ast.Call) and _is_ufunc(node):
            return self._call(node, last)
        raise _Unknown

    def _negative(self, node: ast.UnaryOp, last: bool) -> tuple[str, bool]:
        x, own = self.value(node.operand)
        if last and self.into:
            self.lines.append(f"_np.negative({x}, {self.into})")
            return self.into, True
        if own:
            self.lines.append(f"_np.negative({x}, {x})")
            return x, True
        name = self.new()
        self.lines.append(f"{name} = -{x}")
        return name, True

    def _binary(self, node: ast.BinOp, last: bool) -> tuple[str, bool]:
        left, left_own = self.value(node.left)
        right, right_own = self.value(node.right)
        symbol, ufunc = _OPERATORS[type(node.op)]
        if last and self.into:
            self.lines.append(f"_np.{ufunc}({left}, {right}, {self.into})")
            return self.into, True
        if left_own:
            self.lines.append(f"{left} {symbol}= {right}")
            return left, True
        if right_own and isinstance(node.op, _COMMUTATIVE):
            self.lines.append(f"{right} {symbol}= {left}")
            return right, True
        if right_own:
            self.lines.append(f"_np.{ufunc}({left}, {right}, {right})")
            return right, True
        name = self.new()
        self.lines.append(f"{name} = {left} {symbol} {right}")
        return name, True

    def _call(self, node: ast.Call, last: bool) -> tuple[str, bool]:
        values = [self.value(a) for a in node.args]
        arguments = ", ".join(text for text, _ in values)
        function = ast.unparse(node.func)
        mine = [text for text, own in values if own]
        if last and self.into:
            self.lines.append(f"{function}({arguments}, {self.into})")
            return self.into, True
        if mine:  # a ufunc may write over its own input
            self.lines.append(f"{function}({arguments}, {mine[0]})")
            return mine[0], True
        name = self.new()
        self.lines.append(f"{name} = {function}({arguments})")
        return name, True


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
