"""Step cost of the env kernel at this checkout against another commit, on this machine.

Checks out ``--base`` (default: the parent commit of the one that moved the reward's
comfort filter to the integration rate) in a temporary git worktree and times the
vector env's compiled step (``Core.step_all``, 512 cars, one thread, an ISO 8608 road)
in alternating subprocesses of both versions; prints the fastest time per car-step of
each and their ratio. Alternating rounds and the minimum over them keep a shared
machine's load out of the comparison as far as it can be.

    python scripts/compare_step_cost.py                    # about 2 minutes
    python scripts/compare_step_cost.py --base HEAD~3 --rounds 10
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_BASE = "334adf7~1"
"""The commit before the comfort filter ran at the integration rate."""

TIMER = r"""
import sys, time, warnings
sys.path.insert(0, sys.argv[1])
warnings.filterwarnings("ignore")
from hps_gym.envs import core
from hps_gym.envs.vector import HPSQuarterCarVectorEnv
n = 512
venv = HPSQuarterCarVectorEnv(num_envs=n, n_threads=1, duration=1000.0,
                              road={"type": "iso8608", "class": "D", "speed": 10.0, "seed": 1})
venv.reset(seed=0)
c = venv._core
c.work[:, core.Work.ACT] = 0.0
for _ in range(20):
    c.step_all()
best = float("inf")
for _ in range(int(sys.argv[2])):
    t = time.perf_counter()
    for _ in range(50):
        c.step_all()
    best = min(best, (time.perf_counter() - t) / 50 / n)
print(best * 1e9)
"""


def time_tree(tree: Path, reps: int) -> float:
    """Fastest ns per car-step of the kernel of the checkout ``tree`` (one subprocess)."""
    out = subprocess.run([sys.executable, "-c", TIMER, str(tree), str(reps)], check=True,
                         capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base", default=DEFAULT_BASE, help="commit to compare with")
    ap.add_argument("--rounds", type=int, default=8, help="alternating rounds")
    ap.add_argument("--reps", type=int, default=10, help="timed blocks per round")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "base"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base),
                        args.base], check=True, capture_output=True)
        try:
            times = {"base": [], "this": []}
            for _ in range(args.rounds):
                times["base"].append(time_tree(base, args.reps))
                times["this"].append(time_tree(ROOT, args.reps))
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                            str(base)], check=False, capture_output=True)
    b, t = min(times["base"]), min(times["this"])
    print(f"base {args.base}: {b:.0f} ns per car-step; this checkout: {t:.0f} ns; "
          f"ratio {t / b:.3f} (fastest of {args.rounds} alternating rounds)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
