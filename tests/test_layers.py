"""Data flows one way: no stage of the package imports a stage after it.

Every module's imports (at the top and inside functions) are read from its source and
checked against the stages it may use; the stages are the package's folders (and a
few single modules), in the order data flows:

    errors, paths, model, options -> describe -> derive -> routines -> emit -> spec
        -> pipeline -> verify -> hatch, cli, seed, hooks

(spec comes after the stages whose registries it validates against: the description
formats, the model kinds and the backends; none of them knows spec.)
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tests.helpers import REPO

PACKAGE = REPO / "hatch_kinmodels"

BASE = {"__init__", "errors", "paths"}
ALLOWED: dict[str, set[str]] = {
    "__init__": set(),
    "errors": set(),
    "paths": set(),
    "model": BASE,
    "options": BASE | {"model"},
    "describe": BASE | {"model", "options"},
    "spec": BASE | {"model", "options", "describe", "derive", "emit"},
    "derive": BASE | {"model"},
    "routines": BASE | {"model", "derive"},
    "emit": BASE | {"model", "derive", "routines"},
    "pipeline": BASE | {"model", "options", "describe", "spec", "derive", "routines", "emit"},
    "verify": BASE | {"model", "options", "describe", "spec", "derive", "emit", "pipeline"},
    "hatch": BASE | {"model", "options", "describe", "spec", "emit", "pipeline", "verify"},
    "cli": BASE | {"model", "options", "describe", "spec", "derive", "emit", "pipeline", "verify"},
    "seed": BASE | {"model", "options", "describe", "derive", "routines", "emit", "pipeline"},
    "gen_models": BASE | {"seed"},
    "hooks": BASE | {"hatch"},
    "__main__": BASE | {"cli"},
}


def stage_of(module: str) -> str:
    """``hatch_kinmodels.emit.python`` -> ``emit``; the package itself -> ``__init__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _is_module(name: str) -> bool:
    """Whether dotted ``name`` is a module or package of this package (not an attribute)."""
    path = PACKAGE.parent.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def imports_of(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module) of every ``hatch_kinmodels`` import in the file."""
    package = list(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            target = ".".join([*base, *([node.module] if node.module else [])])
            for alias in node.names:  # ``from . import x``: x may be a submodule
                sub = f"{target}.{alias.name}"
                found.append((node.lineno, sub if _is_module(sub) else target))
    return [(line, name) for line, name in found if name.split(".")[0] == "hatch_kinmodels"]


MODULES = sorted(p for p in PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_no_stage_imports_a_later_one(path: Path) -> None:
    rel = path.relative_to(PACKAGE)
    stage = rel.parts[0].removesuffix(".py")
    assert stage in ALLOWED, f"{rel}: a new stage; add it to ALLOWED in {Path(__file__).name}"
    for line, module in imports_of(path):
        target = stage_of(module)
        if target == stage:
            continue
        assert target in ALLOWED[stage], f"{rel}:{line}: stage {stage} imports {module}"


def test_the_check_sees_relative_and_lazy_imports() -> None:
    """A later stage imported lazily, relatively, is found (so the check can fail)."""
    source = PACKAGE / "model" / "robot.py"
    found = {m for _, m in imports_of(source)}
    assert "hatch_kinmodels.errors" in found
    lazy = [m for _, m in imports_of(PACKAGE / "pipeline" / "generate.py")]
    assert "hatch_kinmodels.routines.model" in lazy  # imported inside generate_one
    assert "hatch_kinmodels.emit" not in {
        m for _, m in imports_of(PACKAGE / "derive" / "derivation.py")
    }
    assert stage_of("hatch_kinmodels.emit.python") == "emit"
    assert "emit" not in ALLOWED["derive"]


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def test_no_two_modules_import_each_other() -> None:
    """No import cycle between modules, lazy imports included (a package importing its
    own modules is not one: it re-exports them)."""
    graph = {_module_name(p): {m for _, m in imports_of(p)} for p in MODULES}
    for module, targets in graph.items():
        for target in targets:
            if (
                target == module
                or module.startswith(target + ".")
                or target.startswith(module + ".")
            ):
                continue  # a package and its own modules
            back = graph.get(target, set())
            assert module not in back, f"{module} and {target} import each other"
