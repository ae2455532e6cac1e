"""Keep numba's on-disk caches honest about the modules a kernel inlines.

numba's cache (``cache=True``) is invalidated only when the file that defines a
function changes, not when a function it calls or inlines from another module
changes: a kernel would keep stale physics. :func:`bind_caches` extends each
compiled function's cache stamp with a hash of the sources it depends on
(:func:`source_hash`; every ``.py`` file of a dependency that is a package), so
that editing any of them recompiles it.

numba has no public API for this: the stamp is numba's private attribute
``kernel._cache._cache_file._source_stamp``, which numba compares with the one
saved beside the cached machine code. When a numba release no longer has it,
:func:`bind_caches` warns (:class:`StaleCacheWarning`) and leaves the kernels
keyed on their own file only.

Importing this module also registers :data:`NOTICE`, which says once on stderr
that the kernels are being compiled (20-30 s on a cold cache, silent otherwise).
"""

from __future__ import annotations

import hashlib
import importlib
import sys
import warnings
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numba
from numba.core import event
from numba.extending import is_jitted

COMPILE_NOTICE = ("hps-gym: compiling the numba kernels (the first run after an install or an "
                  "update of hps_gym; 20-40 s on 2 cores, then cached on disk) ...")
"""Printed to stderr once per process, when the first hps_gym kernel is compiled."""


class _CompileNotice(event.Listener):
    """Prints :data:`COMPILE_NOTICE` at the start of the first compile of an hps_gym kernel.

    numba raises a ``numba:compile`` event only when it compiles, i.e. when the
    on-disk cache of that kernel is missing or stale, never on a cache hit.
    """

    def __init__(self) -> None:
        self.shown = False

    def on_start(self, ev: event.Event) -> None:
        if self.shown:
            return
        func = getattr(ev.data.get("dispatcher"), "py_func", None)
        if getattr(func, "__module__", "").startswith("hps_gym."):
            self.shown = True
            print(COMPILE_NOTICE, file=sys.stderr, flush=True)

    def on_end(self, ev: event.Event) -> None:
        """Nothing to do when a compile ends."""


NOTICE = _CompileNotice()
event.register("numba:compile", NOTICE)


class StaleCacheWarning(RuntimeWarning):
    """numba lacks the private cache stamp :func:`bind_caches` extends."""


_STAMP = "_cache._cache_file._source_stamp"
"""The private attribute chain of a numba dispatcher that holds its cache stamp."""


def _module_files(name: str) -> list[tuple[str | None, Path]]:
    """(path inside the package, file) of each source file of module ``name``.

    A plain module gives its own file, with None for the path inside a package.
    """
    module = importlib.import_module(name)
    folders = getattr(module, "__path__", None)
    if folders is None:
        return [(None, Path(module.__file__))]  # type: ignore[arg-type]
    out: list[tuple[str | None, Path]] = []
    for folder in map(Path, folders):
        found = []
        for path in folder.rglob("*.py"):
            inside = path.relative_to(folder)
            if not any(part.startswith(".") for part in inside.parts):
                found.append((inside.as_posix(), path))
        out.extend(sorted(found))
    return out


def source_files(modules: Iterable[str]) -> list[Path]:
    """The source files of the named modules, in the order given.

    A plain module gives its file; a package gives every ``.py`` file below its
    folder (subpackages included, hidden files and folders left out), sorted by
    their path inside the package.

    Args:
        modules: Importable module or package names (``"hps_gym.roads"``).

    Returns:
        The absolute paths of the files.
    """
    return [path for name in modules for _, path in _module_files(name)]


def source_hash(modules: Iterable[str]) -> str:
    """SHA-1 of the source of the named modules (the files of :func:`source_files`).

    A plain module adds its file's bytes. A package adds, for each of its files,
    the file's path inside the package and its bytes, so that adding, removing or
    renaming a file of the package changes the hash too.
    """
    h = hashlib.sha1()
    for name in modules:
        for inside, path in _module_files(name):
            if inside is not None:
                h.update(inside.encode() + b"\0")
            h.update(path.read_bytes())
    return h.hexdigest()


def stamp_holder(kernel: Any) -> Any | None:
    """numba's cache-file object of ``kernel``, the holder of its cache stamp.

    Args:
        kernel: A numba dispatcher (``numba.njit(...)(f)``).

    Returns:
        The object whose ``_source_stamp`` numba checks when it loads the cached
        machine code, or None when ``kernel`` has no on-disk cache (``cache=False``).

    Raises:
        AttributeError: This numba has not got the private attributes ``_cache``,
            ``_cache_file`` or ``_source_stamp`` of a cached kernel.
    """
    cache = kernel._cache
    cache_file = getattr(cache, "_cache_file", None)
    if cache_file is None:
        if cache.cache_path is None:  # numba's NullCache: no disk cache
            return None
        raise AttributeError(f"the cache of {kernel!r} has no attribute '_cache_file'")
    if not hasattr(cache_file, "_source_stamp"):
        raise AttributeError(f"the cache file of {kernel!r} has no attribute '_source_stamp'")
    return cache_file


def bind_caches(namespace: Mapping[str, Any], module: str, dependencies: Iterable[str]) -> None:
    """Extend the cache stamp of every compiled function of ``module`` in ``namespace``.

    Args:
        namespace: The module's globals (``globals()``).
        module: The module's name (``__name__``): only the kernels it defines are bound.
        dependencies: Names of the modules or packages whose code the kernels inline
            or whose constants they read (:func:`source_hash`).

    Warns:
        StaleCacheWarning: numba has not got the private cache stamp; the kernels
            stay keyed on their own file only.
    """
    dependencies = tuple(dependencies)
    digest = source_hash(dependencies)
    unbound = []
    for obj in list(namespace.values()):
        if not is_jitted(obj) or obj.py_func.__module__ != module:
            continue
        try:
            holder = stamp_holder(obj)
        except AttributeError:
            unbound.append(obj.py_func.__name__)
            continue
        if holder is not None:
            holder._source_stamp = (holder._source_stamp, digest)
    if unbound:
        warnings.warn(
            f"hps_gym: numba {numba.__version__} has no private attribute "
            f"kernel.{_STAMP}, which hps_gym extends to recompile kernels when a module they "
            f"inline changes. The kernels {', '.join(sorted(unbound))} of {module} are not "
            f"bound to {', '.join(dependencies)}: after an edit of one of those they may "
            "load stale machine code from numba's cache. Clear the cache after such an "
            "edit (delete the __pycache__ folders of hps_gym, or set NUMBA_CACHE_DIR to a "
            "new folder).", StaleCacheWarning, stacklevel=2)
