"""Cache housekeeping: "last used" times, pruning old entries, clearing, concurrent builds.

An entry's modification time is when it was last used; a read refreshes it only when it
is older than a day; a build that writes to the cache removes entries unused for more
than $HATCH_KINMODELS_CACHE_DAYS days. Readers running beside a pruning or clearing
process get a whole entry or none, never an error or a part of one.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from hatch_kinmodels.errors import KinModelsError
from hatch_kinmodels.pipeline.cache import (
    DAYS_ENV,
    TOUCH_AFTER,
    Cache,
    CacheStats,
    cache_days,
    default_cache,
)
from hatch_kinmodels.pipeline.generate import generate_all
from hatch_kinmodels.spec import load_spec_file

DAY = 24 * 3600.0
DH_SPEC = """name = "{name}"
models = ["kinematics"]
[dh]
a = [0.5, {a}]
alpha = [0.0, 0.0]
d = [0.0, 0.0]
"""


def key(i: int) -> str:
    return f"{i:064x}"


def text(i: int) -> str:
    return f"# module {i}\n" + "x = 1\n" * (50 + i % 7)


def age(cache: Cache, k: str, days: float) -> None:
    """Make entry ``k`` last used ``days`` ago."""
    when = time.time() - days * DAY
    os.utime(cache._path(k), (when, when))


def mtime(cache: Cache, k: str) -> float:
    return cache._path(k).stat().st_mtime


# -- last used -----------------------------------------------------------------------
def test_a_read_refreshes_an_old_entry_and_leaves_a_recent_one_alone(tmp_path):
    cache = Cache(tmp_path)
    cache.put(key(1), text(1))
    cache.put(key(2), text(2))
    age(cache, key(1), 5)
    recent = time.time() - TOUCH_AFTER / 2
    os.utime(cache._path(key(2)), (recent, recent))
    assert cache.get(key(1)) == text(1) and cache.get(key(2)) == text(2)
    assert time.time() - mtime(cache, key(1)) < 60  # refreshed: used now
    assert mtime(cache, key(2)) == recent  # used within the day: no write on this read


def test_a_refreshed_entry_survives_pruning(tmp_path):
    cache = Cache(tmp_path, max_age_days=30)
    cache.put(key(1), text(1))
    age(cache, key(1), 40)
    assert cache.get(key(1)) == text(1)  # used now: not old any more
    assert cache.prune() == 0 and cache.get(key(1)) == text(1)


# -- pruning ---------------------------------------------------------------------------
def test_prune_removes_only_entries_unused_for_longer_than_the_limit(tmp_path):
    cache = Cache(tmp_path, max_age_days=30)
    for i, days in enumerate((0, 29, 31, 400)):
        cache.put(key(i), text(i))
        age(cache, key(i), days)
    stale_tmp = cache._path(key(9)).with_name(".x.json.abc.tmp")  # from a crashed writer
    stale_tmp.write_text("partial")
    old = time.time() - 60 * DAY
    os.utime(stale_tmp, (old, old))
    fresh_tmp = cache._path(key(9)).with_name(".y.json.def.tmp")  # a writer at work
    fresh_tmp.write_text("partial")
    assert cache.prune() == 2
    assert [cache.get(key(i)) is not None for i in range(4)] == [True, True, False, False]
    assert not stale_tmp.exists() and fresh_tmp.exists()
    assert cache.prune() == 0


def test_zero_days_keeps_everything(tmp_path):
    cache = Cache(tmp_path, max_age_days=0)
    cache.put(key(1), text(1))
    age(cache, key(1), 10_000)
    assert cache.prune() == 0 and cache.get(key(1)) == text(1)


def test_prune_and_stats_of_a_missing_folder(tmp_path):
    cache = Cache(tmp_path / "never")
    assert cache.prune() == 0 and cache.stats() == CacheStats(0, 0)
    assert cache.clear() == CacheStats(0, 0)


def test_stats_and_clear(tmp_path):
    cache = Cache(tmp_path / "modules")
    for i in range(5):
        cache.put(key(i), text(i))
    stats = cache.stats()
    assert stats.entries == 5
    assert stats.bytes == sum(p.stat().st_size for p in (tmp_path / "modules").rglob("*.json"))
    (tmp_path / "modules.trash-old").mkdir()  # left by a clear that was interrupted
    assert cache.clear() == stats
    assert cache.stats() == CacheStats(0, 0) and sorted(os.listdir(tmp_path)) == []
    cache.put(key(1), text(1))  # the cache works again after a clear
    assert cache.get(key(1)) == text(1)


@pytest.mark.parametrize(("value", "days"), [(None, 30), ("", 30), ("0", 0), (" 7 ", 7)])
def test_days_from_the_environment(value, days, monkeypatch, tmp_path):
    monkeypatch.setenv("HATCH_KINMODELS_CACHE_DIR", str(tmp_path))
    if value is None:
        monkeypatch.delenv(DAYS_ENV, raising=False)
    else:
        monkeypatch.setenv(DAYS_ENV, value)
    assert cache_days() == days
    assert default_cache() == Cache(tmp_path / "modules", max_age_days=days)


@pytest.mark.parametrize("value", ["x", "-1", "1.5", "30d", "٣"])
def test_bad_days_are_one_line(value, monkeypatch):
    monkeypatch.setenv(DAYS_ENV, value)
    with pytest.raises(KinModelsError, match=rf"^\$HATCH_KINMODELS_CACHE_DAYS is '{value}'; give"):
        default_cache()


# -- a build that writes to the cache prunes it ------------------------------------------
def dh_specs(folder: Path, count: int = 2):
    specs = []
    for i in range(count):
        path = folder / f"r{i}.toml"
        path.write_text(DH_SPEC.format(name=f"r{i}", a=0.3 + 0.1 * i))
        specs.append(load_spec_file(path))
    return specs


def test_a_build_that_writes_prunes_and_a_cached_build_does_not(tmp_path):
    cache = Cache(tmp_path / "cache", max_age_days=30)
    specs = dh_specs(tmp_path)
    cache.put(key(1), text(1))
    age(cache, key(1), 31)
    first = generate_all(specs, cache=cache, jobs=1)
    assert cache.get(key(1)) is None  # pruned by the build that wrote
    assert cache.stats().entries == 2
    cache.put(key(2), text(2))
    age(cache, key(2), 31)
    again = generate_all(specs, cache=cache, jobs=1)
    assert all(r.cached for r in again) and [r.text for r in again] == [r.text for r in first]
    assert cache.get(key(2)) == text(2)  # nothing written: no pruning


# -- concurrency ----------------------------------------------------------------------------
N = 60


def _reader(folder: str, rounds: int) -> tuple[int, int, list[str]]:
    """Read every entry ``rounds`` times: (hits, misses, problems)."""
    cache = Cache(Path(folder), max_age_days=30)
    hits = misses = 0
    problems: list[str] = []
    for _ in range(rounds):
        for i in range(N):
            try:
                got = cache.get(key(i))
            except Exception as exc:  # a reader must never fail
                problems.append(f"{type(exc).__name__}: {exc}")
                continue
            if got is None:
                misses += 1
            elif got != text(i):
                problems.append(f"entry {i} read back wrong: {got[:40]!r}")
            else:
                hits += 1
    return hits, misses, problems


def _pruner(folder: str, rounds: int, clear: bool) -> int:
    """Age, prune (or clear) and rewrite every entry ``rounds`` times; entries removed."""
    cache = Cache(Path(folder), max_age_days=30)
    removed = 0
    for r in range(rounds):
        for i in range(N):
            cache.put(key(i), text(i))
            with_age = time.time() - 40 * DAY
            with contextlib.suppress(FileNotFoundError):  # the other one removed it already
                os.utime(cache._path(key(i)), (with_age, with_age))
        if clear and r % 2:
            removed += cache.clear().entries
        else:
            removed += cache.prune()
    return removed


def test_readers_beside_pruning_and_clearing_builds_get_whole_entries_or_none(tmp_path):
    folder = str(tmp_path / "modules")
    cache = Cache(Path(folder))
    for i in range(N):
        cache.put(key(i), text(i))
    context = multiprocessing.get_context("fork" if os.name == "posix" else "spawn")
    with ProcessPoolExecutor(max_workers=4, mp_context=context) as pool:
        readers = [pool.submit(_reader, folder, 40) for _ in range(2)]
        pruners = [pool.submit(_pruner, folder, 15, clear) for clear in (False, True)]
        removed = sum(p.result(timeout=300) for p in pruners)
        results = [r.result(timeout=300) for r in readers]
    problems = [p for _, _, found in results for p in found]
    assert problems == []
    assert removed > 0
    assert sum(hits for hits, _, _ in results) > 0  # the readers did read entries


def _build(folder: str, spec_folder: str) -> list[str]:
    specs = dh_specs(Path(spec_folder))
    return [r.text for r in generate_all(specs, cache=Cache(Path(folder)), jobs=1)]


def test_two_builds_at_once_with_pruning(tmp_path):
    folder = tmp_path / "modules"
    cache = Cache(folder)
    for i in range(N):
        cache.put(key(i), text(i))
        age(cache, key(i), 31)
    spec_folders = [tmp_path / "a", tmp_path / "b"]
    for spec_folder in spec_folders:
        spec_folder.mkdir()
    context = multiprocessing.get_context("fork" if os.name == "posix" else "spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        builds = [pool.submit(_build, str(folder), str(f)) for f in spec_folders]
        texts = [b.result(timeout=300) for b in builds]
    assert texts[0] == texts[1]
    assert cache.stats().entries == 2  # both builds' modules, every old entry pruned
