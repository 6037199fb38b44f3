"""Record the generated modules' hashes in tests/golden_modules.json.

Run from the repository root after a change that alters generated modules on purpose
(``python -m tests.update_golden``), and say why in the closing note. It prints what
changed.
"""

from __future__ import annotations

import sys

from tests.helpers.golden import GOLDEN, REPO, generate_golden, read_golden, write_golden


def main() -> int:
    old = read_golden()["modules"] if GOLDEN.exists() else {}
    new = generate_golden()
    write_golden(new)
    for key in sorted(set(old) | set(new)):
        if old.get(key) != new.get(key):
            was, now = old.get(key, "(none)")[:12], new.get(key, "(none)")[:12]
            print(f"{key}: {was} -> {now}")
    print(f"wrote {GOLDEN.relative_to(REPO)} ({len(new)} modules)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
