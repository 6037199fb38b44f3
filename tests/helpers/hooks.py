"""The build hook driven directly, without pip or hatchling's builder.

``make_hook(root, config)`` makes a ``KinModelsBuildHook`` as hatchling would, with a
``FakeApp`` that records what the hook displays and raises ``Aborted`` where hatchling's
``abort`` would exit.
"""

from __future__ import annotations

import types
from pathlib import Path
from typing import Any

import pytest

from hatch_kinmodels.hatch.plugin import KinModelsBuildHook


class Aborted(Exception):
    """What FakeApp.abort raises (hatchling's real abort calls sys.exit)."""


class FakeApp:
    """hatchling's ``app``: messages are kept in ``info``, ``warnings`` and ``aborted``."""

    def __init__(self) -> None:
        self.info: list[str] = []
        self.warnings: list[str] = []
        self.aborted: list[str] = []

    def display_info(self, message: str = "", **kwargs: Any) -> None:
        self.info.append(message)

    def display_warning(self, message: str = "", **kwargs: Any) -> None:
        self.warnings.append(message)

    def abort(self, message: str = "", code: int = 1, **kwargs: Any) -> None:
        self.aborted.append(message)
        raise Aborted(message)


def make_hook(
    root: Path,
    config: dict[str, Any] | None = None,
    target: str = "wheel",
    sources: dict[str, str] | None = None,
    distribution: str = "demo-robots",
) -> tuple[KinModelsBuildHook, FakeApp]:
    """The hook of the project at ``root`` with hook table ``config`` (the demo project's,
    ``projects.HOOK_CONFIG``, when None), and its app."""
    if config is None:
        from tests.helpers.projects import HOOK_CONFIG

        config = HOOK_CONFIG
    app = FakeApp()
    build_config = types.SimpleNamespace(sources=sources or {})
    metadata = types.SimpleNamespace(core=types.SimpleNamespace(name=distribution))
    hook = KinModelsBuildHook(str(root), config, build_config, metadata, "", target, app)
    return hook, app


def error_of(hook: KinModelsBuildHook, app: FakeApp, version: str = "standard") -> str:
    """The one line the hook aborts ``initialize`` with (its temporary folder removed)."""
    with pytest.raises(Aborted):
        run_initialize(hook, version)
    (message,) = app.aborted
    assert "\n" not in message and message.startswith("kinmodels: ")
    assert hook._temp is None
    return message


def run_initialize(hook: KinModelsBuildHook, version: str = "standard") -> dict[str, Any]:
    """``hook.initialize`` on fresh build data, as hatchling calls it; returns the data."""
    build_data: dict[str, Any] = {"force_include": {}}
    hook.initialize(version, build_data)
    return build_data


def install_editable(hook: KinModelsBuildHook, build_data: dict[str, Any], site: Path) -> str:
    """Put an editable build's files into the folder ``site`` as pip would and finalize;
    returns the lines a script starts with to use it (``site`` added, warnings kept)."""
    import shutil

    for source, target in build_data["force_include"].items():
        (site / target).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(source, site / target)
    hook.finalize("editable", build_data, "")
    return (
        "import site, sys, warnings\n"
        f"site.addsitedir({str(site)!r})\n"
        f"sys.path.append({hook.root!r})\n"
        "warnings.simplefilter('always')\n"
    )
