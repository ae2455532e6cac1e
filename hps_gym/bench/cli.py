"""``hps-gym bench``: measure the env's speed and write docs/benchmarks.md.

Three figures, each against its target:

1. single env through ``gym.make`` (default wrappers) vs ``gym.make("CartPole-v1")``,
   steps per second measured interleaved in the same process (target: >= 3x),
   with the lower bound of any env of this API and integrator: an API floor (the
   same step without physics) plus the physics of one step in compiled code;
2. the native vector env, car-steps per second for N = 1 ... 16384 (target:
   >= 1.5 M at N = 4096 on 2 cores), next to the bare physics kernel;
3. first import plus first step in a fresh interpreter on a warm numba cache
   (target: < 2 s).

Usage::

    hps-gym bench                 # everything, writes docs/benchmarks.md
    hps-gym bench --quick         # fewer repetitions, no file written
    hps-gym bench --no-write
    hps-gym bench --plants        # field vs paper plant, docs/benchmarks-plants.md
    hps-gym bench --training      # SB3 training throughput only (needs [agents])
    hps-gym bench --training-quick --doc /tmp/b.md   # tiny budgets

``--training`` times ``model.learn`` of PPO, SAC and TD3 (``hps_gym_agents.throughput``)
and rewrites only the marked training section of docs/benchmarks.md; the other
modes keep that section.

Every step uses pre-generated random actions; episodes end and reset as they
would in training (CartPole every ~20 steps, HPSQuarterCar every 1000 steps),
so reset costs are included in both figures. Run it on a quiet machine: the
command prints the load average before and after and records them in the doc.
Documents are written under the working directory (``docs/``).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

from hps_gym.bench.kernel import bench_physics_one_car
from hps_gym.bench.machine import loadavg, machine_meta, versions
from hps_gym.bench.markdown import keep_training
from hps_gym.bench.plants import PLANT_ROADS, bench_plants
from hps_gym.bench.report import render_benchmarks, render_plants
from hps_gym.bench.single import bench_single
from hps_gym.bench.startup import bench_first_step
from hps_gym.bench.vector import VECTOR_SIZES, bench_vector
from hps_gym.cli import plain
from hps_gym.files import write_atomic

__all__ = ["DOC", "PLANTS_DOC", "TRAINING_MODULE", "main"]

DOC = Path("docs") / "benchmarks.md"
"""The env and training figures, relative to the root folder."""
PLANTS_DOC = Path("docs") / "benchmarks-plants.md"
"""The plant comparison, relative to the root folder."""
TRAINING_MODULE = "hps_gym_agents.throughput"
"""The module that measures ``--training`` (the agents extra)."""


def _parser(prog: str) -> argparse.ArgumentParser:
    """The options of the command (``prog`` names it in the usage line)."""
    parser = argparse.ArgumentParser(prog=prog, description=plain(__doc__.split("\n\n")[0]))
    parser.add_argument("--quick", action="store_true", help="short run, no doc written")
    parser.add_argument("--no-write", action="store_true", help="do not write the doc")
    parser.add_argument("--sizes", type=int, nargs="*", default=list(VECTOR_SIZES))
    parser.add_argument("--plants", action="store_true",
                        help="only the field vs paper plant step cost (docs/benchmarks-plants.md)")
    parser.add_argument("--training", action="store_true",
                        help="only SB3 training throughput (the training section of the doc)")
    parser.add_argument("--training-quick", action="store_true",
                        help="the --training setups with tiny budgets (a test of the command; "
                             "writes only to an explicit --doc)")
    parser.add_argument("--rounds", type=int, default=None,
                        help="--training: rounds over all setups, medians reported "
                             "(default 2; 1 with --training-quick)")
    parser.add_argument("--doc", type=Path, default=None,
                        help=f"--training: document to write (default {DOC})")
    return parser


def _training_module() -> ModuleType:
    """The training-throughput module (raises ModuleNotFoundError without the agents extra)."""
    return importlib.import_module(TRAINING_MODULE)


def _training(args: argparse.Namespace, argv: Sequence[str], prog: str, root: Path) -> int:
    """``--training`` / ``--training-quick``: measure and rewrite the training section."""
    try:
        throughput = _training_module()
    except ModuleNotFoundError as err:
        print(f"{prog} --training: cannot import {err.name!r}; install the agents extra, "
              "e.g. pip install -e '.[agents]'", file=sys.stderr)
        return 2
    budget = throughput.QUICK_BUDGET if args.training_quick else throughput.FULL_BUDGET
    doc = args.doc if (args.doc or args.training_quick) else root / DOC
    rounds = args.rounds or (1 if args.training_quick else 2)
    throughput.run_training(budget, max(1, rounds), None if args.no_write else doc,
                            " ".join([prog, *argv]))
    return 0


def _plants(quick: bool, write: bool, prog: str, root: Path) -> int:
    """``--plants``: the field plant's step cost against the paper plant's."""
    phys, env_us = bench_plants(quick)
    meta = {**machine_meta(), "command": f"{prog} --plants", "versions": versions(),
            "load": loadavg()}
    text = render_plants(phys, env_us, list(PLANT_ROADS), meta)
    print(text)
    if write:
        (root / PLANTS_DOC).parent.mkdir(parents=True, exist_ok=True)
        write_atomic(root / PLANTS_DOC, text)
    return 0


def _env(sizes: Sequence[int], quick: bool, write: bool, prog: str, root: Path) -> int:
    """The env figures: first step, single env, physics alone, vector env."""
    meta = {**machine_meta(), "command": prog}
    print(f"load average: {meta['load_before']}")
    print("first import + first step (fresh interpreters) ...", flush=True)
    bench_first_step(1)  # make sure the caches are warm
    first, first_cpu = bench_first_step(2 if quick else 5)
    print(f"  wall {', '.join(f'{x:.2f}' for x in first)} s; "
          f"CPU {', '.join(f'{x:.2f}' for x in first_cpu)} s")
    print("single env vs CartPole-v1 ...", flush=True)
    single = bench_single(rounds=3 if quick else 7, n=10_000 if quick else 40_000)
    print(f"  HPSQuarterCar-v0 {single['hps_sps']:,.0f} steps/s ({single['hps_us']:.2f} us), "
          f"CartPole-v1 {single['cartpole_sps']:,.0f} steps/s ({single['cartpole_us']:.2f} us): "
          f"ratio {single['ratio']:.2f}x (target >= 3x); CPU time {single['hps_cpu_us']:.2f} vs "
          f"{single['cartpole_cpu_us']:.2f} us = {single['ratio_cpu']:.2f}x")
    print(f"  API floor (same spaces, obs and info, no physics): {single['floor_us']:.2f} us "
          f"= {single['floor_ratio']:.2f}x CartPole")
    print("physics alone, one car, one control step ...", flush=True)
    single["physics_us"] = bench_physics_one_car(steps=300 if quick else 1000)
    for name, us in single["physics_us"].items():
        print(f"  {name}: {us:.2f} us")
    print("vector env ...", flush=True)
    vector = bench_vector(sizes, steps=200 if quick else 1000, on_row=_print_vector_row)
    meta.update(load_after=loadavg(), versions=versions())
    print(f"load average: {meta['load_after']}")
    if write:
        doc = root / DOC
        doc.parent.mkdir(parents=True, exist_ok=True)
        text = render_benchmarks(single, vector, (first, first_cpu), meta)
        write_atomic(doc, keep_training(text, doc.read_text() if doc.exists() else None))
        print(f"wrote {doc}")
    return 0


def _print_vector_row(r: dict[str, float]) -> None:
    """One progress line of the vector env."""
    print(f"  N = {r['n']:6d}: {r['env_cps'] / 1e6:7.3f} M car-steps/s "
          f"(physics.advance alone {r['kernel_cps'] / 1e6:6.3f} M; "
          f"{r['cpu_ns']:6.0f} CPU-ns per car-step)", flush=True)


def main(argv: Sequence[str] | None = None, prog: str = "hps-gym bench",
         root: Path | None = None) -> int:
    """Run the benchmark the options ask for; returns the exit status.

    Args:
        argv: Command-line arguments (default ``sys.argv[1:]``).
        prog: The command as the documents record it (``Generated by `prog` ...``).
        root: Folder the documents are written under (default: the working directory).

    Returns:
        0, or 2 when ``--training`` cannot import the agents extra.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = _parser(prog).parse_args(argv)
    root = Path.cwd() if root is None else root
    write = not (args.quick or args.no_write)
    if args.training or args.training_quick:
        return _training(args, argv, prog, root)
    if args.plants:
        return _plants(args.quick, write, prog, root)
    return _env(args.sizes, args.quick, write, prog, root)


if __name__ == "__main__":
    sys.exit(main())
