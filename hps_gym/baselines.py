"""``hps-gym baselines``: episode returns of the trivial policies, to tell learning apart.

A learner that only opens or closes the valve scores like one of these rows;
one that learned something beats all three. The policies hold one action for
the whole episode: passive (0, the paper's 7.5 mm orifice), fully open (+1)
and fully closed (-1).

Roads: the env's default road distribution (``DEFAULT_ROADS``) is a finite
grid, so every road of it is run once and the means are weighted by each
road's probability, the exact expectation under the distribution. An env
whose roads are continuous (``--config`` with a training config's
``env_kwargs``) is sampled: ``--episodes`` resets with seeds 0, 1, ...

    hps-gym baselines                                     # default env and roads
    hps-gym baselines --config configs/zoo/ppo.yml --episodes 200
    hps-gym baselines --default --config configs/zoo/ppo.yml --out docs/baselines.md
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.cli import plain

__all__ = ["POLICIES", "enumerate_roads", "evaluate", "format_rows", "main", "run_baselines"]

POLICIES: tuple[tuple[str, float], ...] = (("passive", 0.0), ("fully open", 1.0),
                                           ("fully closed", -1.0))
"""(name, constant normalised action) of each trivial policy."""


def enumerate_roads(spec: Any) -> list[tuple[float, Any]] | None:
    """(probability, road mapping) of every road of a finite spec, or None.

    A finite spec is a road mapping whose fields are constants or lists of
    choices, or a mixture (or list) of such specs; anything else returns None.
    """
    if isinstance(spec, Mapping) and spec.get("type") == "mixture":
        children = list(spec.get("roads", ()))
        weights = spec.get("weights") or [1.0] * len(children)
        total = float(sum(weights))
        out = []
        for w, child in zip(weights, children):
            sub = enumerate_roads(child)
            if sub is None:
                return None
            out += [(p * w / total, road) for p, road in sub]
        return out
    if isinstance(spec, (list, tuple)):
        return enumerate_roads({"type": "mixture", "roads": list(spec)})
    if not isinstance(spec, Mapping) or any(isinstance(v, Mapping) for v in spec.values()):
        return None
    if spec.get("type") == "iso8608" and "seed" not in spec:
        return None
    keys = list(spec)
    choices = [v if isinstance(v, list) else [v] for v in spec.values()]
    combos = list(itertools.product(*choices))
    return [(1.0 / len(combos), dict(zip(keys, c))) for c in combos]


def _episodes(env: Any, roads: list[tuple[float, Any]] | None, n: int
              ) -> Iterator[tuple[float, dict[str, Any]]]:
    """(weight, reset options) of each episode: every enumerated road, or n sampled."""
    if roads is not None:
        for p, road in roads:
            yield p, {"road": road}
    else:
        for _ in range(n):
            yield 1.0 / n, {}


def _run(env: Any, act: Callable[[np.ndarray], Any], options: dict[str, Any], seed: int
         ) -> tuple[float, float, str]:
    """(episode return, Wk RMS / passive Wk RMS, road type) of one episode of ``act``."""
    obs, info = env.reset(seed=seed, options=options or None)
    total, aw2, steps, done = 0.0, 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, step_info = env.step(act(obs))
        total += float(reward)
        aw2 += step_info["body_acc_weighted_ms"]
        steps += 1
        done = terminated or truncated
    return total, math.sqrt(aw2 / steps) / info["reference_acceleration"], info["road"]["type"]


def evaluate(act: Callable[[np.ndarray], Any], env_kwargs: Mapping[str, Any] | None = None,
             episodes: int = 200, name: str = "policy") -> dict[str, Any]:
    """Weighted mean and std of the episode return of ``act`` (obs -> action), per road type.

    Args:
        act: The policy, raw observation in, action out.
        env_kwargs: Keywords of ``gym.make("HPSQuarterCar-v0", ...)`` (None: defaults).
        episodes: Sampled episodes when the roads are not a finite grid.
        name: The row's ``policy`` entry.
    """
    import gymnasium as gym

    import hps_gym  # noqa: F401 - registers the env
    from hps_gym.envs.road_dist import DEFAULT_ROADS

    kwargs = dict(env_kwargs or {})
    env = gym.make("HPSQuarterCar-v0", **kwargs)
    roads = enumerate_roads(kwargs.get("road") or DEFAULT_ROADS)
    results = [(w, *_run(env, act, opts, seed))
               for seed, (w, opts) in enumerate(_episodes(env, roads, episodes))]
    env.close()
    w = np.array([r[0] for r in results])
    ret = np.array([r[1] for r in results])
    mean = float(np.sum(w * ret) / np.sum(w))
    row = {"policy": name, "episodes": len(results), "return": mean,
           "std": float(np.sqrt(np.sum(w * (ret - mean) ** 2) / np.sum(w))),
           "wk_ratio": float(np.sum(w * np.array([r[2] for r in results])) / np.sum(w))}
    for kind in sorted({r[3] for r in results}):
        sel = np.array([r[3] == kind for r in results])
        row[f"return_{kind}"] = float(np.sum(w[sel] * ret[sel]) / np.sum(w[sel]))
    return row


def run_baselines(env_kwargs: Mapping[str, Any] | None = None, episodes: int = 200
                  ) -> list[dict[str, Any]]:
    """One :func:`evaluate` row per trivial policy (with its ``action``)."""
    rows = []
    for name, action in POLICIES:
        held = np.array([action], dtype=np.float32)
        row = evaluate(lambda obs, a=held: a, env_kwargs, episodes, name)
        rows.append({"policy": name, "action": action, **row})
    return rows


def format_rows(rows: Sequence[Mapping[str, Any]]) -> str:
    """A Markdown table of :func:`run_baselines` rows."""
    kinds = [k[len("return_"):] for k in rows[0] if k.startswith("return_")]
    head = (["policy", "action", "episodes", "mean return", "std"]
            + [f"mean on {k}" for k in kinds] + ["Wk RMS / passive"])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        action = f"{r['action']:+g}" if "action" in r else "learned"
        cells = [r["policy"], action, str(r["episodes"]), f"{r['return']:.1f}",
                 f"{r['std']:.1f}"] + [f"{r['return_' + k]:.1f}" for k in kinds] \
            + [f"{r['wk_ratio']:.3f}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _config_env_kwargs(path: Path) -> dict[str, Any]:
    """``env_kwargs`` of a YAML config keyed by the env id (train or zoo format)."""
    import yaml

    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    entry = data.get("HPSQuarterCar-v0") if isinstance(data, dict) else None
    if not isinstance(entry, dict):
        raise SystemExit(f"hps-gym baselines: {path} has no 'HPSQuarterCar-v0' entry")
    return dict(entry.get("env_kwargs") or {})


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(text)
    os.replace(tmp, path)


def main(argv: list[str] | None = None) -> int:
    """Print (and with ``--out`` write) the trivial policies' returns."""
    parser = argparse.ArgumentParser(prog="hps-gym baselines",
                                     description=plain(__doc__.splitlines()[0]))
    parser.add_argument("--config", type=Path, action="append", default=[],
                        help="a YAML config's env_kwargs instead of the default env "
                             "(repeatable)")
    parser.add_argument("--default", action="store_true",
                        help="the default env as well when --config is given")
    parser.add_argument("--episodes", type=int, default=200,
                        help="sampled episodes for continuous road distributions")
    parser.add_argument("--out", type=Path, help="write the Markdown here as well")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes={args.episodes} must be >= 1")
    cases = []
    if args.default or not args.config:
        cases.append(("the default env (`gym.make(\"HPSQuarterCar-v0\")`, `DEFAULT_ROADS`)", {}))
    cases += [(f"the env of `{p.as_posix()}` (its `env_kwargs`)", _config_env_kwargs(p))
              for p in args.config]
    command = " ".join(["hps-gym baselines"] + (argv if argv is not None else sys.argv[1:]))
    parts = [f"<!-- generated by: {command} -->", "", "# Trivial policies", "",
             "Episode returns of three policies that hold one action for the whole episode: "
             "passive (0, the paper's 7.5 mm orifice), fully open (+1) and fully closed (-1). "
             "A learner that beats the best of them has learned more than where to park the "
             "valve. Finite road grids are run road by road and weighted by their probability "
             "(the exact expectation); continuous ones are sampled (`episodes` resets, seeds "
             "0, 1, ...). The mean is over episodes, std their spread; 'Wk RMS / passive' is "
             "the mean ratio of the ISO 2631-1 Wk-weighted body acceleration to the passive "
             "strut's on the same road. Front axle, full load.", ""]
    for title, kwargs in cases:
        rows = run_baselines(kwargs, args.episodes)
        part = f"### {title}\n\n{format_rows(rows)}"
        print(part, flush=True)
        parts.append(part)
    if args.out is not None:
        _write_atomic(args.out, "\n".join(parts))
    return 0
