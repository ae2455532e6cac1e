"""The scenarios of the ceiling study: three roads per evaluation family, both plants."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["AXLE_LOADS_ALL", "AXLE_LOADS_SUBSET", "FAMILIES", "FIGURE_SCENARIO", "FIRST_ROADS",
           "PLANTS", "ROADS", "Case", "case_of", "cases"]


def _bump(speed: float) -> dict[str, Any]:
    return {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": speed,
            "start_time": 0.5}


def _sine(frequency: float) -> dict[str, Any]:
    return {"type": "sine", "frequency": frequency, "amplitude": 0.05}


def _iso(cls: str, speed: float, seed: int) -> dict[str, Any]:
    return {"type": "iso8608", "class": cls, "speed": speed, "seed": seed}


ROADS: dict[str, tuple[str, dict[str, Any]]] = {
    "sine-2hz": ("sine", _sine(2.0)),
    "bump-5ms": ("bump", _bump(5.0)),
    "iso-d12": ("iso", _iso("D", 12.0, 8608006)),
    "sine-1hz": ("sine", _sine(1.0)),
    "sine-4hz": ("sine", _sine(4.0)),
    "bump-2ms": ("bump", _bump(2.0)),
    "bump-10ms": ("bump", _bump(10.0)),
    "iso-c8": ("iso", _iso("C", 8.0, 8608010)),
    "iso-e8": ("iso", _iso("E", 8.0, 8608010)),
}
"""Road name -> (family, road): three roads of each evaluation family, of the suite's shapes
(the paper's 5 cm sine at 1, 2 and 4 Hz; the paper's 0.065 m half-sine bump at 2, 5 and
10 m/s, reached at 0.5 s; ISO 8608 classes C, D and E at the suite's speeds). The ISO
seeds are outside the evaluation suite's, chosen so that the profile starts within 3 mm
of the rest level (the episode is not dominated by a start-up step)."""


FIRST_ROADS = ("sine-2hz", "bump-5ms", "iso-d12")
"""The first road of each family: solved on every axle and load with ``--all``."""


PLANTS = ("paper", "field")


AXLE_LOADS_ALL = (("front", "full"), ("front", "empty"), ("rear", "full"), ("rear", "empty"))


AXLE_LOADS_SUBSET = (("front", "full"), ("rear", "empty"))


FAMILIES = ("sine", "bump", "iso")


FIGURE_SCENARIO = "field-bump-5ms-front-full"


@dataclass(frozen=True)
class Case:
    """One scenario of the run."""

    plant: str
    road_name: str
    axle: str
    load: str
    duration: float

    @property
    def family(self) -> str:
        return ROADS[self.road_name][0]

    @property
    def name(self) -> str:
        return f"{self.plant}-{self.road_name}-{self.axle}-{self.load}"

    @property
    def env_kwargs(self) -> dict[str, Any]:
        return {"plant": self.plant, "axle": self.axle, "load": self.load,
                "duration": self.duration}

    @property
    def road(self) -> dict[str, Any]:
        return dict(ROADS[self.road_name][1])


def cases(full: bool, duration: float, only: Sequence[str] = ()) -> list[Case]:
    """The scenarios: per plant and road, the front-full and rear-empty cases, and with
    ``full`` (or for ``only``) every axle and load of the first road of each family;
    ``only`` picks scenarios by name among all of them."""
    def pairs(road: str) -> tuple[tuple[str, str], ...]:
        return AXLE_LOADS_ALL if (full or only) and road in FIRST_ROADS else AXLE_LOADS_SUBSET

    out = [Case(p, r, a, lo, duration) for p in PLANTS for r in ROADS for a, lo in pairs(r)]
    if only:
        unknown = sorted(set(only) - {c.name for c in out})
        if unknown:
            raise SystemExit(f"unknown scenario(s) {unknown}; valid: {[c.name for c in out]}")
        out = [c for c in out if c.name in only]
    return out


def case_of(row: dict[str, Any]) -> Case:
    """The :class:`Case` of a ``ceiling.csv`` row.

    Raises:
        SystemExit: A family or plant this script does not know.
    """
    if row.get("road") not in ROADS or row["plant"] not in PLANTS:
        raise SystemExit(f"scenario {row['scenario']!r}: road {row.get('road')!r} / plant "
                         f"{row['plant']!r}; valid: {list(ROADS)} / {list(PLANTS)}")
    return Case(row["plant"], row["road"], row["axle"], row["load"], float(row["duration"]))

