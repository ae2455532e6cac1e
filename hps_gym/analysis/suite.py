"""The versioned road sets of the benchmark: training, validation, evaluation, held-out.

Four sets, each a list of :class:`Scenario` (one episode: road, axle, load, seed,
duration, metric window), disjoint in road shape (:func:`road_shape`: no training road
has the shape of a validation, evaluation or held-out road, and the validation roads
are none of the evaluation or held-out ones):

* :func:`training_scenarios` - the only roads any tuning may use (the best fixed
  opening, the classical laws' gains): roads drawn from the env's default
  distribution (not the suite's exact roads) and ISO 8608 C-E roads at
  ``TRAINING_SPEEDS`` with profile seeds in ``[0, TRAINING_SEED_LIMIT)``.
* :func:`validation_scenarios` - for choosing between tuned candidates (model
  selection, early stopping, the "best law" of any table): sine frequencies and
  amplitudes and bump speeds off the training grid, other ISO seeds.
* :func:`evaluation_suite` - the benchmark's three in-distribution families
  ``sine``, ``bump`` and ``iso`` on the front and rear strut, full and empty.
* :func:`heldout_scenarios` - the ``heldout`` family that no tuning sees: ISO
  classes B and F, speeds outside ``TRAINING_SPEEDS``, bumps higher and longer
  than any training bump, and a mid payload.

Seeds index road realisations, all random draws by seed: the ISO 8608 profile (its
seed), the sine phase (uniform in [0, 2 pi)) and the bump period (uniform in
:data:`BUMP_PERIODS`), drawn from ``numpy.random.default_rng((base, k))`` for seed k
(:func:`seed_draws`), one draw per seed shared by every road of the family. They are
the replication unit of every interval in the report, so an interval is sampling
uncertainty over road realisations. :func:`suite_fingerprint` hashes a scenario list;
``tests/test_analysis.py`` pins it per :data:`SUITE_VERSION`.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "AXLE_LOADS", "EVAL_ISO_SEED_BASE", "FAMILIES", "HELDOUT_ISO_SEED_BASE", "N_SEEDS",
    "SUITE_VERSION", "Scenario", "evaluation_suite", "heldout_scenarios", "held_out_shapes",
    "road_shape", "seed_draws", "suite_fingerprint", "training_scenarios",
    "validation_scenarios",
]

SUITE_VERSION = "3"
"""Version of :func:`evaluation_suite` and :func:`heldout_scenarios`; bump it whenever a
scenario changes (the fingerprint test fails otherwise)."""

EVAL_ISO_SEED_BASE = 8_608_000
"""ISO 8608 profile seed of evaluation seed k: EVAL_ISO_SEED_BASE + k."""
HELDOUT_ISO_SEED_BASE = 8_609_000
"""ISO 8608 profile seed of held-out seed k: HELDOUT_ISO_SEED_BASE + k."""
VALIDATION_ISO_SEED_BASE = 2_000_000
"""ISO 8608 profile seed of validation seed k: VALIDATION_ISO_SEED_BASE + k."""
TRAINING_SEED_LIMIT = 1_000_000
"""Training ISO profile seeds lie in [0, TRAINING_SEED_LIMIT)."""
TRAINING_SEED = 20240
"""Seed of the generator that draws the training road set."""
TRAINING_SPEEDS = (6.0, 14.0)
"""Speed range of the training ISO roads [m/s]."""
EVAL_DRAW_BASE = 2631
"""Generator key of the evaluation and held-out sine phases and bump periods."""
VALIDATION_DRAW_BASE = 2632
"""Generator key of the validation sine phases and bump periods."""
BUMP_PERIODS = (2.0, 3.0)
"""Range of the time between the bumps of a series [s] (uniform draw per seed)."""

SINE_FREQUENCIES = (1.0, 2.0, 3.0, 4.0)
SINE_AMPLITUDE = 0.05
BUMP_HEIGHT, BUMP_LENGTH = 0.065, 0.64
BUMP_SPEEDS = (2.0, 5.0, 10.0)
ISO_CLASSES = ("C", "D", "E")
ISO_SPEEDS = (8.0, 12.0)
AXLE_LOADS: tuple[tuple[str, Any], ...] = (("front", "full"), ("front", "empty"),
                                           ("rear", "full"), ("rear", "empty"))
"""Strut and payload of every evaluation scenario."""
N_SEEDS = 5

HELDOUT_ISO = (("B", 16.0), ("F", 4.0))
"""Held-out ISO roads (class, speed [m/s]): classes and speeds no tuning sees."""
HELDOUT_BUMP = (0.10, 1.2, (4.0, 14.0))
"""Held-out bumps: height [m], length [m], speeds [m/s] (training: 0.065 m x 0.64 m)."""
MID_PAYLOAD = 0.5
"""Payload fraction of the held-out mid-payload scenarios (needs a plant that takes a
payload fraction)."""
HELDOUT_AXLE_LOADS: tuple[tuple[str, Any], ...] = (*AXLE_LOADS, ("front", MID_PAYLOAD),
                                                   ("rear", MID_PAYLOAD))

FAMILIES = ("sine", "bump", "iso")
"""The evaluation suite's families; ``heldout`` is its own family."""
ALL_FAMILIES = (*FAMILIES, "heldout")

BUMP_WARMUP = 0.5
"""Metric window start on bump roads [s] (flat until the first bump at 1 s)."""
WARMUP = 3.0
"""Metric window start on sine and ISO roads [s] (start-up transient from rest)."""
SHORT, LONG = 13.0, 23.0
"""Episode lengths [s]: sine and bump roads, ISO roads."""


@dataclass(frozen=True)
class Scenario:
    """One evaluation episode: a road, a strut and payload, a seed.

    Attributes:
        family: ``"sine"``, ``"bump"``, ``"iso"``, ``"heldout"`` or ``"train"``/``"val"``.
        road_name: The road without its seed, e.g. ``"ISO D 12 m/s"``.
        axle: The env's ``axle``.
        load: The env's ``load`` (``"full"``, ``"empty"`` or a payload fraction).
        seed: Seed index k (also the env's reset seed).
        road: The road as a plain mapping (``hps_gym.roads.as_road``).
        duration: Episode length [s].
        warmup: Metrics are computed on t >= warmup [s].
    """

    family: str
    road_name: str
    axle: str
    load: Any
    seed: int
    road: Mapping[str, Any] = field(hash=False)
    duration: float
    warmup: float

    @property
    def case(self) -> str:
        """The scenario without its seed: road, strut and load."""
        load = self.load if isinstance(self.load, str) else f"load {self.load:g}"
        return f"{self.road_name}, {self.axle} {load}"


def seed_draws(k: int, base: int = EVAL_DRAW_BASE) -> tuple[float, float]:
    """(sine phase [rad], bump period [s]) of seed k: uniform draws from
    ``numpy.random.default_rng((base, k))`` in [0, 2 pi) and :data:`BUMP_PERIODS`, rounded
    to 6 digits (so that the scenarios print and hash exactly)."""
    rng = np.random.default_rng((base, k))
    phase = float(rng.uniform(0.0, 2.0 * math.pi))
    period = float(rng.uniform(*BUMP_PERIODS))
    return round(phase, 6), round(period, 6)


def _sine(fam: str, f: float, k: int, axle: str, load: Any, amplitude: float = SINE_AMPLITUDE,
          base: int = EVAL_DRAW_BASE, name: str = "sine", duration: float = SHORT) -> Scenario:
    road = {"type": "sine", "frequency": f, "amplitude": amplitude,
            "phase": seed_draws(k, base)[0]}
    label = f"{name} {f:g} Hz" + ("" if amplitude == SINE_AMPLITUDE else f" {100 * amplitude:g} cm")
    return Scenario(fam, label, axle, load, k, road, duration, WARMUP)


def _bump(fam: str, v: float, k: int, axle: str, load: Any, height: float = BUMP_HEIGHT,
          length: float = BUMP_LENGTH, base: int = EVAL_DRAW_BASE) -> Scenario:
    road = {"type": "half_sine", "height": height, "length": length, "speed": v,
            "start": v * 1.0, "count": 3, "spacing": round(v * seed_draws(k, base)[1], 6)}
    name = f"bump {v:g} m/s" if height == BUMP_HEIGHT and length == BUMP_LENGTH else \
        f"bump {100 * height:g} cm x {length:g} m {v:g} m/s"
    return Scenario(fam, name, axle, load, k, road, SHORT, BUMP_WARMUP)


def _iso(fam: str, c: str, v: float, k: int, axle: str, load: Any, base: int) -> Scenario:
    road = {"type": "iso8608", "class": c, "speed": v, "seed": base + k}
    return Scenario(fam, f"ISO {c} {v:g} m/s", axle, load, k, road, LONG, WARMUP)


def _n_seeds(seeds: int | None, quick: bool) -> int:
    n = (2 if quick else N_SEEDS) if seeds is None else seeds
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= N_SEEDS:
        raise ValueError(f"seeds={seeds!r} must be an integer in [1, {N_SEEDS}]")
    return int(n)


def _check_version(version: str) -> None:
    if version != SUITE_VERSION:
        raise ValueError(f"unknown suite version {version!r}; valid: [{SUITE_VERSION!r}]")


def evaluation_suite(version: str = SUITE_VERSION, quick: bool = False,
                     seeds: int | None = None) -> list[Scenario]:
    """The evaluation suite: families ``sine``, ``bump``, ``iso``.

    Version "3" (seeds k = 0 .. N_SEEDS - 1 per road and strut, random draws):

    * ``sine``: the paper's sine roads (Eq. 14) at 1, 2, 3, 4 Hz, q0 = 0.05 m, the
      phase of seed k (:func:`seed_draws`); 13 s, metrics on t >= 3 s;
    * ``bump``: three half-sine bumps (Eq. 15, q0 = 0.065 m, L_E = 0.64 m) at 2, 5,
      10 m/s, the first at 1 s, then one every period of seed k (:func:`seed_draws`,
      2-3 s); 13 s, metrics on t >= 0.5 s;
    * ``iso``: ISO 8608 classes C, D, E at 8 and 12 m/s, profile seed
      EVAL_ISO_SEED_BASE + k (the same realisation on every class and speed);
      23 s, metrics on t >= 3 s;

    each on the front and rear strut, full and empty: 13 roads x 4 x 5 = 260 episodes.

    Args:
        version: Suite version (only :data:`SUITE_VERSION`).
        quick: A CI subset (sine 2 Hz, bump 5 m/s, ISO D 12 m/s; front full; 2 seeds).
        seeds: Use only the first ``seeds`` seeds (None: all, or 2 when quick).

    Raises:
        ValueError: An unknown version or a bad seed count.
    """
    _check_version(version)
    ks = range(_n_seeds(seeds, quick))
    if quick:
        return [s for k in ks for s in (
            _sine("sine", 2.0, k, "front", "full"), _bump("bump", 5.0, k, "front", "full"),
            _iso("iso", "D", 12.0, k, "front", "full", EVAL_ISO_SEED_BASE))]
    out: list[Scenario] = []
    for axle, load in AXLE_LOADS:
        out += [_sine("sine", f, k, axle, load) for f in SINE_FREQUENCIES for k in ks]
        out += [_bump("bump", v, k, axle, load) for v in BUMP_SPEEDS for k in ks]
        out += [_iso("iso", c, v, k, axle, load, EVAL_ISO_SEED_BASE)
                for c in ISO_CLASSES for v in ISO_SPEEDS for k in ks]
    return out


def heldout_scenarios(version: str = SUITE_VERSION, quick: bool = False,
                      seeds: int | None = None, mid_payload: bool = True) -> list[Scenario]:
    """The ``heldout`` family: roads, speeds and payloads that no tuning sees.

    ISO 8608 class B at 16 m/s and class F at 4 m/s (training: C-E at 6-14 m/s;
    profile seed HELDOUT_ISO_SEED_BASE + k; 23 s) and three half-sine bumps of
    0.10 m x 1.2 m (training: 0.065 m x 0.64 m) at 4 and 14 m/s (13 s), on the
    front and rear strut, full, empty and (``mid_payload``) at payload fraction
    :data:`MID_PAYLOAD`. Evaluating a controller on the plant it was not tuned
    for is the remaining held-out axis (a row of the report, not a scenario).

    Args:
        version: Suite version.
        quick: A CI subset (ISO F 4 m/s and the 14 m/s bump, front full, 2 seeds).
        seeds: Use only the first ``seeds`` seeds.
        mid_payload: Include the mid-payload scenarios (they need a plant whose
            ``load`` takes a fraction).
    """
    _check_version(version)
    ks = range(_n_seeds(seeds, quick))
    h, length, speeds = HELDOUT_BUMP
    if quick:
        return [s for k in ks for s in (
            _iso("heldout", "F", 4.0, k, "front", "full", HELDOUT_ISO_SEED_BASE),
            _bump("heldout", speeds[1], k, "front", "full", h, length))]
    out: list[Scenario] = []
    for axle, load in (HELDOUT_AXLE_LOADS if mid_payload else AXLE_LOADS):
        out += [_iso("heldout", c, v, k, axle, load, HELDOUT_ISO_SEED_BASE)
                for c, v in HELDOUT_ISO for k in ks]
        out += [_bump("heldout", v, k, axle, load, h, length) for v in speeds for k in ks]
    return out


def suite_fingerprint(scenarios: Sequence[Scenario] | None = None) -> str:
    """SHA-256 (16 hex digits) of a scenario list (default: the evaluation suite and the
    held-out family of :data:`SUITE_VERSION`)."""
    if scenarios is None:
        scenarios = [*evaluation_suite(), *heldout_scenarios()]
    items = [[s.family, s.road_name, s.axle, s.load, s.seed, dict(sorted(s.road.items())),
              s.duration, s.warmup] for s in scenarios]
    return hashlib.sha256(json.dumps(items, sort_keys=True).encode()).hexdigest()[:16]


TIMING_FIELDS = ("phase", "start", "start_time", "spacing", "period", "count")
"""Road fields that place a road in time (where a sine starts its cycle, when the bumps
come), not its shape."""


def road_shape(road: Mapping[str, Any]) -> tuple:
    """The road without its timing fields (:data:`TIMING_FIELDS`), as a hashable key:
    type, then every other field. Two roads of one shape excite the strut alike at
    every time; an ISO 8608 road's shape includes its profile seed."""
    return tuple(sorted((k, v) for k, v in road.items() if k not in TIMING_FIELDS))


def held_out_shapes() -> frozenset[tuple]:
    """The shapes (:func:`road_shape`) of every validation, evaluation and held-out road:
    the ones no training road may have."""
    scen = [*validation_scenarios(), *evaluation_suite(), *heldout_scenarios()]
    return frozenset(road_shape(x.road) for x in scen)


def training_scenarios(n_default: int = 8, n_iso: int = 6, seed: int = TRAINING_SEED,
                       duration: float = 10.0) -> list[Scenario]:
    """The training road set: the only roads any tuning uses.

    For each strut and load of :data:`AXLE_LOADS`: ``n_default`` roads drawn from the
    env's default distribution (``hps_gym.envs.road_dist.DEFAULT_ROADS``: paper sine
    roads and bump series), skipping every road with the shape of a validation,
    evaluation or held-out road (:func:`held_out_shapes`), and ``n_iso`` ISO 8608
    roads (classes C, D, E in turn, speed uniform in :data:`TRAINING_SPEEDS`, profile
    seed in [0, TRAINING_SEED_LIMIT)). Drawn from ``numpy.random.default_rng(seed)``;
    metrics on t >= 3 s.
    """
    from hps_gym.envs.road_dist import DEFAULT_ROADS, RoadSampler

    rng = np.random.default_rng(seed)
    sampler = RoadSampler(DEFAULT_ROADS, duration)
    taken = held_out_shapes()
    out: list[Scenario] = []
    for axle, load in AXLE_LOADS:
        k = 0
        while k < n_default:
            road = sampler.sample(rng).to_dict()
            if road_shape(road) in taken:
                continue
            fam = "sine" if road["type"] == "sine" else "bump"
            out.append(Scenario(fam, f"train {fam} {k}", axle, load, len(out), road, duration,
                                WARMUP))
            k += 1
        for j in range(n_iso):
            c = ISO_CLASSES[j % len(ISO_CLASSES)]
            v = round(float(rng.uniform(*TRAINING_SPEEDS)), 2)
            s = int(rng.integers(0, TRAINING_SEED_LIMIT))
            road = {"type": "iso8608", "class": c, "speed": v, "seed": s}
            out.append(Scenario("iso", f"train ISO {c} {j}", axle, load, len(out), road,
                                duration, WARMUP))
    return out


def stratified_sine_scenarios(n_sine: int, seed: int = TRAINING_SEED, duration: float = 10.0
                              ) -> list[Scenario]:
    """Training sine roads stratified over the default distribution's frequency grid.

    The default distribution draws sine and bump roads half and half, so a few training
    roads leave whole frequency bands (the body resonance near 1 Hz among them) without a
    sine. Here, for each strut and load of :data:`AXLE_LOADS`, the grid's frequencies
    (``DEFAULT_ROADS``: 0.5 ... 5 Hz in 0.25 Hz steps) are split into ``n_sine``
    contiguous strata of equal count and one sine is drawn in each (frequency and
    amplitude uniform on the grid, phase 0), skipping every road with the shape of a
    validation, evaluation or held-out road (:func:`held_out_shapes`). Drawn from
    ``numpy.random.default_rng(seed)``; metrics on t >= 3 s.
    """
    from hps_gym.envs.road_dist import DEFAULT_ROADS

    if int(n_sine) != n_sine or n_sine < 0:
        raise ValueError(f"n_sine={n_sine!r} must be a non-negative integer")
    sine = next(r for r in DEFAULT_ROADS["roads"] if r["type"] == "sine")
    strata = [list(s) for s in np.array_split(np.asarray(sine["frequency"]), n_sine)
              if len(s)] if n_sine else []
    rng = np.random.default_rng(seed)
    taken = held_out_shapes()
    out: list[Scenario] = []
    for axle, load in AXLE_LOADS:
        for k, freqs in enumerate(strata):
            while True:
                road = {"type": "sine", "frequency": float(rng.choice(freqs)),
                        "amplitude": float(rng.choice(sine["amplitude"])), "phase": 0.0}
                if road_shape(road) not in taken:
                    break
            out.append(Scenario("sine", f"train sine stratum {k}", axle, load, len(out), road,
                                duration, WARMUP))
    return out


VALIDATION_SINES = (1.6, 3.4)
"""Validation sine frequencies [Hz] (off the 0.25 Hz grid of the training roads)."""
VALIDATION_SINE_AMPLITUDE = 0.035
"""Validation sine amplitude [m] (off the 1 cm grid of the training roads)."""
VALIDATION_BUMP_SPEEDS = (3.5, 8.5)
"""Validation bump speeds [m/s] (off the 1 m/s grid of the training roads)."""
VALIDATION_ISO = (("C", 13.0), ("E", 7.0))
"""Validation ISO 8608 roads (class, speed [m/s])."""


def validation_scenarios(seeds: int = 2) -> list[Scenario]:
    """Validation roads (for model selection; never used to report a result).

    Sine roads at 1.6 and 3.4 Hz (q0 = 0.035 m), the paper's bump at 3.5 and 8.5 m/s
    (phases and bump periods drawn per seed from their own generator key,
    :data:`VALIDATION_DRAW_BASE`), ISO C at 13 m/s and E at 7 m/s (profile seeds
    VALIDATION_ISO_SEED_BASE + k), each strut and load, ``seeds`` seeds; 10 s, metrics on
    t >= 3 s (0.5 s on bumps). None of these has the shape of a training, evaluation or
    held-out road (:func:`road_shape`).
    """
    out: list[Scenario] = []
    for axle, load in AXLE_LOADS:
        for k in range(seeds):
            out += [_sine("val", f, k, axle, load, VALIDATION_SINE_AMPLITUDE,
                          VALIDATION_DRAW_BASE, "val sine", 10.0) for f in VALIDATION_SINES]
            for v in VALIDATION_BUMP_SPEEDS:
                b = _bump("val", v, k, axle, load, base=VALIDATION_DRAW_BASE)
                out.append(Scenario("val", f"val bump {v:g} m/s", axle, load, k, b.road, 10.0,
                                    BUMP_WARMUP))
            out += [Scenario("val", f"val ISO {c} {v:g} m/s", axle, load, k,
                             {"type": "iso8608", "class": c, "speed": v,
                              "seed": VALIDATION_ISO_SEED_BASE + k}, 10.0, WARMUP)
                    for c, v in VALIDATION_ISO]
    return out
