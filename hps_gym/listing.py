"""``hps-gym list``: what can be chosen, and what is shipped.

Sections: the car presets (axles, loads, gas models), the plants, the road
types with their keys and defaults, and what other installed packages declare
in the entry point group :data:`CATALOG_GROUP` (this project's agents package
declares the shipped agents and the training configs there). The library never
imports those packages by name; an entry point that fails to load is listed
with its error.

    hps-gym list            # every section
    hps-gym list roads      # one section: a word of its title, or its start, is enough
    hps-gym list agents configs
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Mapping
from importlib import metadata
from typing import Any

from hps_gym.cli import plain

__all__ = ["CATALOG_GROUP", "format_sections", "main", "matches", "sections"]

CATALOG_GROUP = "hps_gym.catalog"
"""Entry point group: each entry point is a callable returning
``{section title: [(name, description), ...]}``."""

_GAS_NOTES = {
    "balanced": "static gas pressure carries the sprung load (default)",
    "paper": "Table II read literally: 14 bar charge, softer, does not carry the load",
}
_LOAD_NOTES = {"full": "the paper's loaded truck (default)", "empty": "empty truck"}
_AXLE_NOTES = {"front": "front strut, i = 1 of Table II (default)",
               "rear": "rear strut, i = 2 of Table II"}


def _choices(options: Iterable[str], notes: Mapping[str, str]) -> list[tuple[str, str]]:
    return [(name, notes.get(name, "")) for name in options]


def _plants(params: Any) -> list[tuple[str, str]]:
    """``params.PLANTS`` (a sequence of names or a mapping name -> description)."""
    plants = params.PLANTS
    if isinstance(plants, Mapping):
        return [(str(k), str(v)) for k, v in plants.items()]
    return [(str(p), "") for p in plants]


def _road_rows() -> list[tuple[str, str]]:
    from hps_gym import roads

    rows = []
    for kind in roads.REQUIRED_KEYS:
        keys = roads.road_keys(kind)
        required = [k for k, v in keys.items() if v is None]
        optional = ", ".join(f"{k}={v!r}" for k, v in keys.items() if v is not None)
        text = f"required: {', '.join(required) or '-'}; optional: {optional or '-'}"
        if kind == "sine":
            text += "; or by amplitude, wavelength [m], speed [m/s] (f = v / L)"
        if kind == "half_sine":
            text += ("; or the timing in seconds: start_time [s], period [s] (bumps repeat to "
                     "the episode end)")
        if kind == "iso8608":
            text += ("; length 0 = the default period max(200 m, 20 s x speed); without seed "
                     "a new profile every episode")
        rows.append((kind, text))
    rows.append(("mixture", "roads: [spec, ...] (required), weights: [w, ...] (equal)"))
    rows.append(("random fields", "any numeric key: [v1, v2, ...], {uniform: [lo, hi]} or "
                                   "{loguniform: [lo, hi]}"))
    return rows


def _entry_point_sections() -> dict[str, list[tuple[str, str]]]:
    out: dict[str, list[tuple[str, str]]] = {}
    for ep in sorted(metadata.entry_points(group=CATALOG_GROUP), key=lambda e: e.name):
        try:
            found = ep.load()()
        except Exception as err:  # noqa: BLE001 - a broken plugin is listed, not fatal
            out.setdefault(f"{ep.name} (entry point {ep.value})", []).append(
                ("unavailable", f"{type(err).__name__}: {err}"))
            continue
        for title, rows in found.items():
            out.setdefault(str(title), []).extend((str(n), str(d)) for n, d in rows)
    return out


def sections() -> dict[str, list[tuple[str, str]]]:
    """Every section of ``hps-gym list``, in order."""
    from hps_gym import params

    out = {
        "axles (axle=)": _choices(params.AXLES, _AXLE_NOTES),
        "loads (load=)": _choices(params.LOADS, _LOAD_NOTES),
        "gas models (gas=)": _choices(params.GAS_MODELS, _GAS_NOTES),
        "plants": _plants(params),
        "road types (road={'type': ...}, SI units)": _road_rows(),
    }
    found = _entry_point_sections()
    for title in ("shipped agents", "configs"):
        out[title] = found.pop(title, None) or [
            ("(none)", "install the agents extra from a checkout: pip install -e '.[agents]'")]
    out.update(found)
    return out


def format_sections(found: Mapping[str, list[tuple[str, str]]]) -> str:
    """Plain-text listing: a title line per section, then indented name and description."""
    lines: list[str] = []
    for title, rows in found.items():
        lines.append(f"{title}:")
        width = max((len(name) for name, _ in rows), default=0)
        lines += [f"  {name:<{width}}  {text}".rstrip() for name, text in rows]
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _stem(word: str) -> str:
    return word.lower().rstrip("s")


def matches(title: str, query: str) -> bool:
    """A section title matches a query when the title starts with it or one of its words
    starts with it, singular and plural alike (``roads`` finds "road types", ``agents``
    "shipped agents")."""
    words = title.lower().replace("(", " ").split()
    q = _stem(query)
    return bool(q) and (title.lower().startswith(query.lower())
                        or any(_stem(w).startswith(q) for w in words))


def main(argv: list[str] | None = None) -> int:
    """Print the listing (or the sections whose titles start with the given words)."""
    parser = argparse.ArgumentParser(prog="hps-gym list",
                                     description=plain(__doc__.splitlines()[0]))
    parser.add_argument("section", nargs="*", help="only sections whose title starts with this")
    args = parser.parse_args(argv)
    found = sections()
    if args.section:
        found = {t: r for t, r in found.items() if any(matches(t, w) for w in args.section)}
        if not found:
            print(f"hps-gym list: no section starts with {args.section}; sections: "
                  f"{[t.split(' (')[0] for t in sections()]}", file=sys.stderr)
            return 2
    sys.stdout.write(format_sections(found))
    return 0
