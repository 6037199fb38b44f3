"""Registers the ``kinmodels`` build hook with hatchling (entry point group ``hatch``)."""

from __future__ import annotations

from hatchling.plugin import hookimpl

from .hatch.plugin import KinModelsBuildHook


@hookimpl
def hatch_register_build_hook() -> type[KinModelsBuildHook]:
    return KinModelsBuildHook
