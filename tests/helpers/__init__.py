"""Test helpers, as a package: robots and references (``robots``), random description
files (``random_files``), throwaway downstream projects (``projects``), a stand-in for
hatchling's side of the build hook (``hooks``); small file helpers here."""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from types import ModuleType

import pytest

REPO = Path(__file__).resolve().parents[2]
"""The repository root (robot_specs/, example_project/, README.md)."""


def require(module: str) -> ModuleType:
    """Import a reference (``pinocchio``, ``mujoco``, ``yourdfpy``, ...): skipped with the
    reason when it is missing, but when ``CI`` is set (``.ci/run`` sets it) a missing
    reference fails the run instead of silently dropping a suite."""
    if os.environ.get("CI"):
        return importlib.import_module(module)
    return pytest.importorskip(module)


def write(path: Path, data: str | bytes) -> Path:
    """Write ``data`` (text as UTF-8) to ``path``, making its folders; returns ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data.encode("utf-8") if isinstance(data, str) else data)
    return path


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative POSIX path -> bytes); {} when it does not exist."""
    if not folder.exists():
        return {}
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }
