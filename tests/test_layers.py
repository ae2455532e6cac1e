"""Import layers: the library ``hps_gym`` never imports ``agents``; no import cycle in either.

The static checks parse every module with :mod:`ast`. "Never imports" counts
every import statement, function-level ones included. The cycle checks build
the graph between the modules of one package twice: of the imports a module runs
when it is imported (module-level statements), and of every import statement,
function-level ones included, so that a lazy import cannot hide a circle between
layers (a module that imports another inside a function still depends on it).
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("hps_gym", "agents")


def _modules(package: str) -> dict[str, Path]:
    """Dotted module name -> source file, for every module of a package."""
    out = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def _resolve(module: str, path: Path, node: ast.ImportFrom) -> str:
    """The absolute module named by a (possibly relative) ``from ... import``."""
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if path.name != "__init__.py":
        base = base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(module: str, path: Path, nodes: Iterator[ast.AST]
             ) -> Iterator[tuple[tuple[str, ...], int]]:
    """(candidate module names, line) of each name imported by the statements ``nodes``.

    ``import a.b`` gives ``("a.b",)``; ``from a.b import c`` gives ``("a.b.c", "a.b")``:
    the submodule ``a.b.c`` if there is one, else the module ``a.b`` that defines ``c``.
    """
    for node in nodes:
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield (alias.name,), node.lineno
        elif isinstance(node, ast.ImportFrom):
            base = _resolve(module, path, node)
            for alias in node.names:
                yield (f"{base}.{alias.name}", base), node.lineno


def _top_level(tree: ast.Module) -> Iterator[ast.AST]:
    """Statements run at import: the module body, into if/try/with blocks, not functions."""
    todo = list(tree.body)
    while todo:
        node = todo.pop(0)
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            if isinstance(node, ast.ClassDef):
                todo.extend(node.body)
            continue
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        yield node
        for field in ("body", "orelse", "finalbody", "handlers"):
            todo.extend(getattr(node, field, []) or [])


def _graph(package: str, every: bool = False) -> dict[str, set[str]]:
    """Module -> the modules of the same package it imports at import time (``every``:
    in any statement, function-level ones included)."""
    mods = _modules(package)
    graph = {}
    for name, path in mods.items():
        tree = ast.parse(path.read_text(), str(path))
        nodes = ast.walk(tree) if every else _top_level(tree)
        targets = (next((c for c in cands if c in mods), None)
                   for cands, _ in _imports(name, path, nodes))
        graph[name] = {t for t in targets if t is not None and t != name}
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as its path (first module repeated at the end), or None."""
    state: dict[str, int] = {}  # 1 = on the current path, 2 = done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[node] = 2
        return None

    for start in sorted(graph):
        if start not in state and (found := visit(start)):
            return found
    return None


def test_library_never_imports_agents_statically():
    offenders = []
    for name, path in _modules("hps_gym").items():
        tree = ast.parse(path.read_text(), str(path))
        offenders += [f"{path.relative_to(ROOT)}:{line}: {cands[-1]}"
                      for cands, line in _imports(name, path, ast.walk(tree))
                      if any(c == "agents" or c.startswith("agents.") for c in cands)]
    assert not offenders, "hps_gym imports agents:\n" + "\n".join(offenders)


def test_library_never_imports_agents_when_imported():
    """Import hps_gym and every submodule in a fresh interpreter: agents stays unloaded."""
    code = (
        "import importlib, json, pkgutil, sys\n"
        "import hps_gym\n"
        "names = [m.name for m in pkgutil.walk_packages(hps_gym.__path__, 'hps_gym.')]\n"
        "for name in names:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps({'modules': names,\n"
        "                  'agents': sorted(m for m in sys.modules\n"
        "                                   if m == 'agents' or m.startswith('agents.'))}))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert set(out["modules"]) >= set(_modules("hps_gym")) - {"hps_gym"}
    assert out["agents"] == []


@pytest.mark.parametrize("package", PACKAGES)
@pytest.mark.parametrize("every", [False, True], ids=["import-time", "every-import"])
def test_no_import_cycle(package, every):
    cycle = _cycle(_graph(package, every))
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_function_level_imports_count_as_edges(tmp_path, monkeypatch):
    """A lazy import (inside a function) closes a circle the import-time graph misses."""
    pkg = tmp_path / "lazy"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from lazy import b\n")
    (pkg / "b.py").write_text("def f():\n    from lazy import a\n    return a\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert _cycle(_graph("lazy")) is None
    assert _cycle(_graph("lazy", every=True)) == ["lazy.a", "lazy.b", "lazy.a"]


def test_cycle_finder_reports_the_path():
    graph = {"p.a": {"p.b"}, "p.b": {"p.c"}, "p.c": {"p.a"}, "p.d": set()}
    assert _cycle(graph) == ["p.a", "p.b", "p.c", "p.a"]
    assert _cycle({"p.a": {"p.b"}, "p.b": set()}) is None
