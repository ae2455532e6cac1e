"""Compiled NLPs: CasADi's generated C, built once with the system's C compiler and cached.

An IPOPT solve spends its time evaluating the NLP's functions (objective, constraints,
their first and second derivatives). :func:`compiled_nlpsol` has CasADi generate C for
all of them (``Function.generate_dependencies``), compiles it into a shared library with
the system's C compiler (``$CC``, else ``cc``) and loads it as the solver's functions
(``nlpsol(name, "ipopt", "lib.so")``). The library is cached on disk under the SHA-256 of
its C source (:func:`cache_dir`), so a problem of the same structure (same horizon, same
substeps and Wk sections, same limits; the numbers are parameters) compiles once per
machine and then loads in milliseconds, like the numba kernels' cache.

The compiled functions compute what CasADi's virtual machine computes (the same
expressions, measured: the same IPOPT iterates and objective to the last printed digit on
a 0.8 s bump episode, 17 times faster). Without a C compiler, or when
``HPS_GYM_NO_CODEGEN`` is set, :func:`compiled_nlpsol` warns once and returns the
virtual-machine solver.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["CFLAGS", "cache_dir", "compiled_function", "compiled_nlpsol", "compiler"]

CFLAGS = ("-O1", "-fPIC", "-shared")
"""Flags of the compile. -O1: a 2 s episode's NLP (24 MB of C) compiles in about 1 minute
and solves 25 times faster than the virtual machine; -O2 takes much longer to compile for
little more."""

_WARNED: set[str] = set()


def cache_dir() -> Path:
    """Folder of the compiled libraries: ``$HPS_GYM_CACHE_DIR/casadi``, else
    ``$XDG_CACHE_HOME/hps-gym/casadi`` (``~/.cache/hps-gym/casadi``)."""
    root = os.environ.get("HPS_GYM_CACHE_DIR")
    if root:
        return Path(root) / "casadi"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "hps-gym" / "casadi"


def compiler() -> str | None:
    """The C compiler to use (``$CC`` or ``cc``), or None when there is none (or
    ``HPS_GYM_NO_CODEGEN`` is set)."""
    if os.environ.get("HPS_GYM_NO_CODEGEN"):
        return None
    return shutil.which(os.environ.get("CC", "cc"))


def _warn_once(key: str, message: str) -> None:
    if key not in _WARNED:
        _WARNED.add(key)
        warnings.warn(message, RuntimeWarning, stacklevel=3)


def _build(source: Path, target: Path, cc: str) -> None:
    """Compile ``source`` into ``target`` atomically (a temporary file, then a rename)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".so")
    os.close(fd)
    try:
        subprocess.run([cc, *CFLAGS, str(source), "-o", tmp, "-lm"], check=True,
                       capture_output=True, text=True)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _library(name: str, write: Callable[[str], None], what: str) -> Path | None:
    """The cached shared library of the C that ``write(filename)`` generates in a scratch
    folder, built when missing; None (with a warning) without a compiler or when the
    compile fails."""
    cc = compiler()
    if cc is None:
        _warn_once("cc", f"no C compiler (CC or cc) or HPS_GYM_NO_CODEGEN set: the {what} "
                         "runs on CasADi's virtual machine (slower, same results)")
        return None
    with tempfile.TemporaryDirectory() as tmp:
        cwd = os.getcwd()
        os.chdir(tmp)  # CasADi's generators write into the working folder
        try:
            write(f"{name}.c")
        finally:
            os.chdir(cwd)
        source = Path(tmp) / f"{name}.c"
        digest = hashlib.sha256(source.read_bytes() + " ".join(CFLAGS).encode()).hexdigest()
        target = cache_dir() / f"{name}-{digest[:20]}.so"
        if not target.is_file():
            print(f"hps-gym: compiling the {what} {name} ({source.stat().st_size // 1024} kB "
                  f"of C; once per structure and machine, then cached in {target.parent}) ...",
                  file=sys.stderr, flush=True)
            try:
                _build(source, target, cc)
            except (OSError, subprocess.CalledProcessError) as err:
                detail = getattr(err, "stderr", "") or str(err)
                _warn_once("build", f"compiling the {what} failed ({detail[-300:]}); it runs "
                                    "on CasADi's virtual machine (slower, same results)")
                return None
    return target


def compiled_nlpsol(ca: Any, name: str, nlp: dict[str, Any], options: dict[str, Any]
                    ) -> Any:
    """An IPOPT ``nlpsol`` whose functions are compiled C, from the disk cache when built
    before (else the virtual-machine solver, with a warning, when there is no compiler or
    the compile fails).

    Args:
        ca: The casadi module.
        name: The solver's name.
        nlp: CasADi's NLP dict (``x``, ``p``, ``f``, ``g``).
        options: ``nlpsol`` options (IPOPT's and CasADi's).
    """
    vm = ca.nlpsol(name, "ipopt", nlp, options)
    target = _library(name, lambda f: vm.generate_dependencies(f, {"with_header": False}),
                      "NLP")
    return vm if target is None else ca.nlpsol(name, "ipopt", str(target), options)


def compiled_function(ca: Any, function: Any) -> Any:
    """``function`` as compiled C (``Function.generate``, then ``external``), from the disk
    cache when built before; the function itself, with a warning, when there is no
    compiler or the compile fails.

    Args:
        ca: The casadi module.
        function: A CasADi function (its name names the library).
    """
    name = function.name()
    target = _library(name, lambda f: function.generate(f, {"with_header": False}),
                      "function")
    return function if target is None else ca.external(name, str(target))
