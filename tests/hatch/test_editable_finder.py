"""``hatch/editable_finder.py``, the import hook of editable installs, run as installed.

The file reads ``_editable.json`` beside itself when it is imported, so each test lays
out what an editable wheel installs: ``_kinmodels_<dist>/__init__.py`` (the finder,
copied verbatim), its ``_editable.json`` and ``models/``, next to a source tree whose
package the models belong to; then imports the support package, as the ``.pth`` file
does at interpreter start. ``sys.meta_path`` and ``sys.modules`` are restored after.
"""

from __future__ import annotations

import hashlib
import importlib
import itertools
import json
import shutil
import sys
import warnings
from pathlib import Path
from types import ModuleType

import pytest

from hatch_kinmodels.hatch import editable
from tests.helpers import write

FINDER = Path(editable.__file__).with_name(editable.FINDER)
_count = itertools.count()


@pytest.fixture(autouse=True)
def isolated_imports(monkeypatch: pytest.MonkeyPatch):
    """Finders and modules a test installs are gone after it."""
    monkeypatch.setattr(sys, "meta_path", list(sys.meta_path))
    before = set(sys.modules)
    yield
    for name in set(sys.modules) - before:
        del sys.modules[name]


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class Install:
    """An editable install of package ``<pkg>`` with one generated robot, ``arm``."""

    def __init__(self, root: Path, monkeypatch: pytest.MonkeyPatch, *, init: bool) -> None:
        n = next(_count)
        self.pkg = f"edpkg{n}"
        self.package = f"{self.pkg}.models"
        self.support = f"_kinmodels_edpkg{n}"
        self.source = root / "src"
        self.site = root / "site"
        self.description = write(root / "descriptions" / "arm.urdf", "<robot name='arm'/>\n")
        self.spec = write(root / "robot_specs" / "arm.toml", 'urdf = "../descriptions/arm.urdf"\n')
        write(self.source / self.pkg / "__init__.py", "")
        # the source tree's own models folder: a helper module, and an arm.py that the
        # generated one must shadow
        write(self.source / self.pkg / "models" / "extra.py", "WHERE = 'source tree'\n")
        write(self.source / self.pkg / "models" / "arm.py", "WHERE = 'source tree'\n")
        if not init:
            write(self.source / self.pkg / "models" / "__init__.py", "WHERE = 'source tree'\n")
        folder = self.site / self.support
        self.models = folder / "models"
        write(self.models / "arm.py", "WHERE = 'generated'\nNJ = 2\n")
        if init:
            write(self.models / "__init__.py", "WHERE = 'generated'\nROBOTS = ('arm',)\n")
        shutil.copy(FINDER, folder / "__init__.py")
        self.regenerate = f"pip install -e {root}"
        config = {
            "init": init,
            "modules": {
                f"{self.package}.arm": {
                    "file": "arm.py",
                    "inputs": [
                        [str(self.description), sha256(self.description)],
                        [str(self.spec), sha256(self.spec)],
                    ],
                }
            },
            "package": self.package,
            "regenerate": self.regenerate,
            "source_dirs": [str(self.source / self.pkg / "models")],
        }
        (folder / "_editable.json").write_text(json.dumps(config), encoding="utf-8")
        monkeypatch.syspath_prepend(str(self.source))
        monkeypatch.syspath_prepend(str(self.site))

    def start(self) -> ModuleType:
        """What the install's .pth does at interpreter start."""
        return importlib.import_module(self.support)

    def import_arm(self) -> tuple[ModuleType, list[warnings.WarningMessage]]:
        sys.modules.pop(f"{self.package}.arm", None)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            module = importlib.import_module(f"{self.package}.arm")
        return module, caught


@pytest.fixture
def install(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Install:
    return Install(tmp_path, monkeypatch, init=True)


def test_finder_serves_the_generated_package_and_modules(install: Install) -> None:
    finder_module = install.start()
    assert sys.meta_path[0] is finder_module._Finder  # ahead of the source tree
    package = importlib.import_module(install.package)
    assert package.WHERE == "generated" and package.ROBOTS == ("arm",)
    assert package.__file__ == str(install.models / "__init__.py")
    assert list(package.__path__) == [
        str(install.models),
        str(install.source / install.pkg / "models"),
    ]
    arm, caught = install.import_arm()
    assert caught == []
    assert arm.WHERE == "generated" and arm.NJ == 2
    assert arm.__file__ == str(install.models / "arm.py")
    # a module the hook did not generate comes from the source tree, found by the package path
    extra = importlib.import_module(f"{install.package}.extra")
    assert extra.WHERE == "source tree"


def test_finder_finds_exactly_the_generated_names(install: Install) -> None:
    finder = install.start()._Finder
    assert finder.find_spec(f"{install.package}.extra") is None
    assert finder.find_spec(install.pkg) is None
    assert finder.find_spec("json") is None
    spec = finder.find_spec(f"{install.package}.arm")
    assert spec is not None and spec.origin == str(install.models / "arm.py")
    assert finder.invalidate_caches() is None


def test_without_its_own_init_the_source_package_is_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    install = Install(tmp_path, monkeypatch, init=False)
    finder = install.start()._Finder
    assert finder.find_spec(install.package) is None
    package = importlib.import_module(install.package)
    assert package.WHERE == "source tree"
    arm, caught = install.import_arm()
    assert arm.WHERE == "generated" and caught == []


@pytest.mark.parametrize("change", ["edit the description", "edit the spec", "delete the spec"])
def test_a_changed_input_warns_once_naming_the_command(install: Install, change: str) -> None:
    install.start()
    if change == "edit the description":
        changed = install.description
        changed.write_text("<robot name='arm2'/>\n", encoding="utf-8")
    elif change == "edit the spec":
        changed = install.spec
        changed.write_text(changed.read_text() + "# note\n", encoding="utf-8")
    else:
        changed = install.spec
        changed.unlink()
    arm, caught = install.import_arm()
    assert arm.WHERE == "generated"  # still the model of the install
    (warning,) = caught
    assert warning.category.__name__ == "StaleModelWarning"
    assert issubclass(warning.category, UserWarning)
    assert str(warning.message) == (
        f"kinmodels: model {install.package}.arm is stale: {changed} changed since it was "
        f"generated; regenerate with `{install.regenerate}`"
    )
    again, caught = install.import_arm()  # imported again (e.g. reloaded): no second warning
    assert again.WHERE == "generated" and caught == []


def test_unchanged_inputs_never_warn(install: Install) -> None:
    install.start()
    for _ in range(2):
        _, caught = install.import_arm()
        assert caught == []


def test_finder_source_is_this_file_verbatim() -> None:
    assert editable.finder_source() == FINDER.read_text(encoding="utf-8")
