"""The backend registry: one object per backend, asked by every stage, never a name compared."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

from hatch_kinmodels.emit import BACKENDS, DEFAULT_BACKEND, emit_sources, get_backend
from hatch_kinmodels.emit.backends import extension_name
from tests.helpers import REPO
from tests.helpers.robots import panda_request

PACKAGE = REPO / "hatch_kinmodels"
OWN = {"emit/backends.py", "emit/c.py", "emit/wrapper.py"}
"""The C backend's own modules: the only ones that may name it."""


def test_the_registry_says_what_each_backend_needs():
    assert list(BACKENDS) == ["python", "c"] and DEFAULT_BACKEND == "python"
    python, c = get_backend("python"), get_backend("c")
    assert not python.toolchain and not python.platform_wheel and python.requirements == ()
    assert python.extension_name("ur5") is None and python.cache_parts({"cc": "x"}) is None
    assert c.toolchain and c.platform_wheel and c.requirements == ("numpy>=2",)
    assert c.extension_name("ur5") == extension_name("ur5") == "_kinmodels_ur5"
    assert c.cache_parts({"cc": "x"}) == {"cc": "x"}


@pytest.mark.parametrize("name", sorted(BACKENDS))
def test_each_backend_prints_its_files(name):
    text, native = emit_sources(panda_request(), name)
    assert f"BACKEND = {name!r}" in text
    assert (native is not None) == get_backend(name).toolchain
    if native is not None:
        assert f"PyInit_{extension_name('panda')}(void)" in native


def test_no_module_but_the_backends_own_compares_a_backend_name():
    pattern = re.compile(r"""(==|!=|\bin)\s*\(?["']c["']|["']c["']\s*(==|!=)""")
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        if rel in OWN:
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            assert not pattern.search(line), f"{rel}:{number}: {line.strip()}"


def test_the_registry_imports_no_printer():
    """Spec validation and the hook's dependencies() ask the registry: it must not import
    sympy (the printers are imported when they print)."""
    code = (
        "import sys, hatch_kinmodels.emit.backends, hatch_kinmodels.spec;"
        "print(sorted(m for m in ('sympy', 'hatch_kinmodels.emit.c') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("printer", ["emit/python.py", "emit/wrapper.py", "emit/c.py"])
def test_printers_dispatch_on_an_arguments_kind_not_its_name(printer):
    """Arguments carry a kind (configuration, mass, point, DH table, ...): no printer
    recognises one by its name or its size."""
    text = (PACKAGE / printer).read_text(encoding="utf-8")
    for needle in ('"DH"', "q.ndim", "if not load", "size == 3", '== "load"', '== "COM"'):
        assert needle not in text, f"{printer} reads {needle}"


def test_the_expression_printers_share_one_set_of_rules():
    from hatch_kinmodels.emit.c import CExpressionPrinter
    from hatch_kinmodels.emit.expressions import BatchPrinter, ScalarPrinter
    from hatch_kinmodels.emit.rules import ExactRules

    for cls in (CExpressionPrinter, ScalarPrinter, BatchPrinter):
        assert issubclass(cls, ExactRules)
        for rule in ("_print_Pow", "_print_Float", "_print_Rational"):
            assert getattr(cls, rule) is getattr(ExactRules, rule), (cls, rule)
