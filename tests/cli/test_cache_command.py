"""``hatch-kinmodels cache``: the folder, its size and entry count; ``--clear`` empties it.

Run in process (``cli.main``); the cache folder is ``$HATCH_KINMODELS_CACHE_DIR`` in a
temporary folder. ``generate`` prunes entries unused for longer than
``$HATCH_KINMODELS_CACHE_DAYS`` when it writes to the cache.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from hatch_kinmodels.cli import main
from hatch_kinmodels.pipeline.cache import Cache

DH_SPEC = """name = "two"
models = ["kinematics"]
[dh]
a = [0.5, 0.4]
alpha = [0.0, 0.0]
d = [0.0, 0.0]
"""


@pytest.fixture
def cache_dir(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DIR", str(folder))
    monkeypatch.delenv("HATCH_KINMODELS_CACHE_DAYS", raising=False)
    return folder


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def fill(cache_dir: Path, count: int) -> Cache:
    cache = Cache(cache_dir / "modules")
    for i in range(count):
        cache.put(f"{i:064x}", "x = 1\n" * 100)
    return cache


def test_empty_cache(cache_dir, capsys):
    status, out, err = run(capsys, "cache")
    assert status == 0 and err == ""
    assert out.splitlines() == [
        f"folder:  {cache_dir / 'modules'}",
        "entries: 0",
        "size:    0 bytes",
        "pruning: entries unused for more than 30 days are removed when a build or generate "
        "writes to the cache (set by $HATCH_KINMODELS_CACHE_DAYS; 0 keeps them)",
    ]
    assert not cache_dir.exists()  # looking does not create it


def test_entries_and_size(cache_dir, capsys):
    cache = fill(cache_dir, 3)
    size = sum(p.stat().st_size for p in cache.folder.rglob("*.json"))
    status, out, _ = run(capsys, "cache")
    assert status == 0
    lines = out.splitlines()
    assert lines[1] == "entries: 3"
    assert lines[2] == f"size:    {size / 1000:.1f} kB ({size} bytes)"


def test_pruning_off(cache_dir, capsys, monkeypatch):
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DAYS", "0")
    _, out, _ = run(capsys, "cache")
    assert out.splitlines()[-1] == (
        "pruning: off ($HATCH_KINMODELS_CACHE_DAYS=0): entries are kept until "
        "`hatch-kinmodels cache --clear`"
    )


def test_clear(cache_dir, capsys):
    cache = fill(cache_dir, 2)
    size = cache.stats().bytes
    status, out, err = run(capsys, "cache", "--clear")
    assert status == 0 and err == ""
    assert out == f"removed 2 entries, {size / 1000:.1f} kB ({size} bytes), from {cache.folder}\n"
    _, out, _ = run(capsys, "cache")
    assert "entries: 0" in out.splitlines()
    status, out, _ = run(capsys, "cache", "--clear")
    assert status == 0 and out == f"removed 0 entries, 0 bytes, from {cache.folder}\n"


def test_bad_days_is_one_error_line(cache_dir, capsys, monkeypatch):
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DAYS", "a month")
    status, out, err = run(capsys, "cache")
    assert status == 1 and out == ""
    assert err == (
        "error: $HATCH_KINMODELS_CACHE_DAYS is 'a month'; give a whole number of days an "
        "unused cache entry is kept (0 keeps every entry)\n"
    )


def test_cache_folder_that_is_a_file(cache_dir, capsys):
    cache_dir.mkdir()
    (cache_dir / "modules").write_text("not a folder")
    status, _, err = run(capsys, "cache")
    assert status == 1
    assert err == f"error: {cache_dir / 'modules'}: is not a folder; the cache needs a folder\n"


def test_unknown_option_is_one_error_line(cache_dir, capsys):
    status, _, err = run(capsys, "cache", "--purge")
    assert status == 1 and err.count("\n") == 1 and err.startswith("error: ")
    assert "--purge" in err


def test_help_cache(capsys):
    status, out, _ = run(capsys, "help", "cache")
    assert status == 0 and out.startswith("usage: hatch-kinmodels cache [-h] [--clear]")
    assert "--clear" in out
    with pytest.raises(SystemExit):  # argparse's --help exits 0
        main(["--help"])
    assert "    cache     Show the cache of generated modules" in capsys.readouterr().out


def test_generate_prunes_old_entries(cache_dir, capsys, tmp_path):
    old = fill(cache_dir, 2)
    when = time.time() - 31 * 24 * 3600
    os.utime(old._path(f"{0:064x}"), (when, when))
    spec = tmp_path / "two.toml"
    spec.write_text(DH_SPEC)
    status, out, _ = run(capsys, "generate", str(spec), "--output", str(tmp_path / "out"))
    assert status == 0 and "wrote" in out
    assert old.get(f"{0:064x}") is None and old.get(f"{1:064x}") is not None
    _, out, _ = run(capsys, "cache")
    assert "entries: 2" in out.splitlines()  # the new module and the recent entry
