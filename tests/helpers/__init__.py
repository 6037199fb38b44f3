"""Test helpers, as a package: robots and references (``robots``), random description
files (``random_files``), throwaway downstream projects (``projects``)."""

from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
"""The repository root (robot_specs/, example_project/, README.md)."""
