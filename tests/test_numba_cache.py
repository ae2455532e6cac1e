"""numba's on-disk cache and hps_gym._numba_cache: editing an inlined module recompiles.

Each step of the first test runs in a fresh interpreter with its own cache folder:
a cached kernel ``kernel`` calls ``helper`` from another module, a plain module
or a submodule of a package. numba alone keys the cache on the kernel's own file,
so after ``helper`` is edited it loads the stale machine code; with
:func:`hps_gym._numba_cache.bind_caches` the edit changes the stamp and the
kernel is recompiled. The other tests pin what the stamp hashes and what
``bind_caches`` needs of numba's private attributes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numba
import pytest

from hps_gym import _numba_cache
from hps_gym._numba_cache import StaleCacheWarning, bind_caches, source_files, source_hash

KERNEL = """
import numba
from {helper_module} import helper
{bind_import}

@numba.njit(cache=True)
def kernel(x):
    return helper(x)

{bind_call}
"""

HELPER = """
import numba

@numba.njit
def helper(x):
    return x + {increment}
"""

PROBE = """
import json, kernel_mod
value = kernel_mod.kernel(1)
from hps_gym._numba_cache import stamp_holder
stamp = stamp_holder(kernel_mod.kernel)._source_stamp
print(json.dumps({"value": value, "hits": sum(kernel_mod.kernel.stats.cache_hits.values()),
                  "stamp": repr(stamp)}))
"""


LAYOUTS = {
    # id: (module the kernel imports helper from, the name it binds, the file helper is in)
    "numba-alone": ("helper_mod", None, "helper_mod.py"),
    "bound": ("helper_mod", "helper_mod", "helper_mod.py"),
    "bound-to-package": ("helper_pkg", "helper_pkg", "helper_pkg/impl.py"),
}


def _write(folder: Path, layout: str, increment: int) -> None:
    helper_module, bound_to, helper_file = LAYOUTS[layout]
    bind = ("from hps_gym._numba_cache import bind_caches",
            f'bind_caches(globals(), __name__, ("{bound_to}",))') if bound_to else ("", "")
    (folder / "kernel_mod.py").write_text(KERNEL.format(
        helper_module=helper_module, bind_import=bind[0], bind_call=bind[1]))
    if helper_file.startswith("helper_pkg/"):
        (folder / "helper_pkg").mkdir(exist_ok=True)
        (folder / "helper_pkg" / "__init__.py").write_text("from helper_pkg.impl import helper\n")
    (folder / helper_file).write_text(HELPER.format(increment=increment))


def _probe(folder: Path) -> dict:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(folder / "cache"), "NUMBA_NUM_THREADS": "1",
           "PYTHONPATH": os.pathsep.join([str(folder), *sys.path])}
    res = subprocess.run([sys.executable, "-c", textwrap.dedent(PROBE)], cwd=folder, env=env,
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(res.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("layout", list(LAYOUTS))
def test_editing_an_inlined_module_recompiles_only_when_bound(tmp_path, layout):
    """The package case edits a submodule: the stamp must hash more than ``__init__.py``."""
    _write(tmp_path, layout, increment=1)
    first = _probe(tmp_path)
    again = _probe(tmp_path)
    assert (first["value"], first["hits"]) == (2, 0)       # compiled and cached
    assert (again["value"], again["hits"]) == (2, 1)       # loaded from the cache
    assert again["stamp"] == first["stamp"]
    (tmp_path / LAYOUTS[layout][2]).write_text(HELPER.format(increment=20))
    edited = _probe(tmp_path)
    if LAYOUTS[layout][1]:
        assert edited["stamp"] != first["stamp"]
        assert (edited["value"], edited["hits"]) == (21, 0)  # recompiled with the new helper
    else:
        assert edited["stamp"] == first["stamp"]
        assert (edited["value"], edited["hits"]) == (2, 1)   # numba alone: the stale code


def test_source_hash_covers_every_file_of_a_package(tmp_path, monkeypatch):
    """A package is hashed file by file, in a fixed order, subpackages included."""
    root = tmp_path / "stamp_pkg"
    (root / "sub").mkdir(parents=True)
    files = {"__init__.py": "from stamp_pkg.b import B\n", "b.py": "B = 1\n",
             "a.py": "A = 1\n", "sub/__init__.py": "", "sub/c.py": "C = 1\n"}
    for name, text in files.items():
        (root / name).write_text(text)
    (root / ".#b.py").write_text("an editor's lock file, not source")
    monkeypatch.syspath_prepend(str(tmp_path))
    inside = [p.relative_to(root).as_posix() for p in source_files(["stamp_pkg"])]
    assert inside == ["__init__.py", "a.py", "b.py", "sub/__init__.py", "sub/c.py"]
    first = source_hash(["stamp_pkg"])
    assert source_hash(["stamp_pkg"]) == first
    seen = {first}
    for name in ("a.py", "sub/c.py"):  # a file the package's __init__ does not import too
        (root / name).write_text(files[name].replace("1", "2"))
        seen.add(source_hash(["stamp_pkg"]))
    (root / "d.py").write_text("")  # a new empty file
    seen.add(source_hash(["stamp_pkg"]))
    assert len(seen) == 4
    mod = tmp_path / "stamp_mod.py"
    mod.write_text("X = 1\n")
    assert source_files(["stamp_mod"]) == [mod]
    assert source_hash(["stamp_mod"]) == source_hash(["stamp_mod"])


def _twice(x):
    return 2 * x


def test_numba_still_has_the_private_cache_stamp():
    """bind_caches rewrites numba's private ``kernel._cache._cache_file._source_stamp``.

    numba has no public API to add to a kernel's cache key, so hps_gym relies on
    these private attributes of numba's dispatcher and cache. If this test fails,
    the installed numba has changed them: bind_caches then only warns
    (StaleCacheWarning) and the kernels would load stale machine code after an edit
    of a module they inline. Adapt hps_gym._numba_cache.stamp_holder to the new numba.
    """
    cached = numba.njit(cache=True)(_twice)
    plain = numba.njit(_twice)
    assert hasattr(cached, "_cache") and hasattr(cached._cache, "_cache_file")
    assert hasattr(cached._cache._cache_file, "_source_stamp")
    assert _numba_cache.stamp_holder(cached) is cached._cache._cache_file
    assert _numba_cache.stamp_holder(plain) is None  # no disk cache, nothing to bind
    stamp = cached._cache._cache_file._source_stamp
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bind_caches({"cached": cached, "plain": plain}, __name__, ["hps_gym.streaming"])
    assert cached._cache._cache_file._source_stamp == (stamp, source_hash(["hps_gym.streaming"]))


@pytest.mark.parametrize("missing", ["_cache", "_cache_file"])
def test_bind_caches_warns_when_numba_lacks_the_stamp(missing):
    """Without numba's private cache stamp, bind_caches says so and what to do."""
    kernel = numba.njit(cache=True)(_twice)
    delattr(kernel if missing == "_cache" else kernel._cache, missing)
    with pytest.warns(StaleCacheWarning) as record:
        bind_caches({"kernel": kernel}, __name__, ["hps_gym.streaming"])
    message = str(record[0].message)
    for part in (f"numba {numba.__version__}", "_twice", "hps_gym.streaming", "stale",
                 "NUMBA_CACHE_DIR", "__pycache__"):
        assert part in message
