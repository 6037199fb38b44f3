"""What the command line prints: one ``error:``/``warning:`` line each, progress on stderr."""

from __future__ import annotations

import sys
from typing import Any

from ..errors import DEBUG_ENV

PROG = "hatch-kinmodels"
__all__ = ["DEBUG_ENV", "PROG", "cache_for", "one_line", "progress", "say_error", "say_warning"]


def one_line(message: str) -> str:
    """``message`` on one line: line breaks (from a library's message) become spaces."""
    return " ".join(message.split())


def say_error(message: str) -> None:
    print(f"error: {one_line(message)}", file=sys.stderr)


def say_warning(message: str) -> None:
    print(f"warning: {one_line(message)}", file=sys.stderr)


def progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def cache_for(disabled: bool) -> Any:
    """The user's cache, or None with ``--no-cache``."""
    if disabled:
        return None
    from ..pipeline.cache import default_cache

    return default_cache()
