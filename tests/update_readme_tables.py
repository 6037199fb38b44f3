"""Write the README's two option tables from the options tables (``spec/fields.py``).

Run from the repository root after a change of an option (``python -m
tests.update_readme_tables``); tests/spec/test_options_table.py fails until it has run.
"""

from __future__ import annotations

import sys

from hatch_kinmodels.spec import HookConfig, RobotSpec
from hatch_kinmodels.spec.fields import markdown_table
from tests.helpers import REPO

TABLES = (
    (RobotSpec, ("key", "type", "default", "rules")),
    (HookConfig, ("key", "type", "default", "meaning")),
)
"""Each options table with the header of its README table (a header names one table)."""


def with_tables(text: str) -> str:
    """``text`` (the README) with each table, found by its header line, written anew."""
    for cls, header in TABLES:
        start = text.index("| " + " | ".join(header) + " |")
        end = text.index("\n\n", start)
        text = text[:start] + markdown_table(cls, header) + text[end:]
    return text


def main() -> int:
    readme = REPO / "README.md"
    readme.write_text(with_tables(readme.read_text(encoding="utf-8")), encoding="utf-8")
    print(f"wrote the option tables of {readme.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
