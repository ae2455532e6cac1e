"""The fast MPC's latency and return on the benchmark's own episodes, two 10 s episodes per
family and plant (``hps_gym.optimal.study.suite_latency``; needs the optimal extra). Writes
the record (JSON) and its table (the same name, ``.md``):

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/fast_mpc_latency.py \
        --out docs/optimal/fast_mpc_latency.json
"""

import argparse
import json
import sys
from pathlib import Path

from hps_gym.files import write_atomic
from hps_gym.optimal.study.suite_latency import measure, render

if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python scripts/fast_mpc_latency.py")
    ap.add_argument("--out", type=Path, required=True, help="the record (.json)")
    ap.add_argument("--per-family", type=int, default=2)
    ap.add_argument("--duration", type=float, default=10.0, help="seconds per episode")
    args = ap.parse_args()
    record = measure(per_family=args.per_family, duration=args.duration)
    write_atomic(args.out, json.dumps(record) + "\n")
    write_atomic(args.out.with_suffix(".md"), render(record))
    print(render(record))
    sys.exit(0)
