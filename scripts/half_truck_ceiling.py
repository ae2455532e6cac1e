"""The half-truck's ceiling study (``hps_gym.optimal.study.half_truck_ceiling``; needs the
optimal extra): passive, the best fixed pair, the best law and its wheelbase-preview law, the
two-valve fast MPC with each preview, and the IPOPT ceiling on short episodes per plant.
Writes the record (JSON) and its table (the same name, ``.md``):

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/half_truck_ceiling.py \
        --gains docs/evaluation/half_truck/run.json --out docs/optimal/half_truck_ceiling.json

``--add-road-models`` runs only the MPC rows with the AR(2) road model on the episodes of
the record at ``--out`` and adds them to it (minutes; the ceiling is not solved again).
``--add-agents NAME,...`` adds the half-truck agents' rows the same way (seconds).
``--refresh-laws --gains RUN_JSON`` runs the law rows again with that run.json's tuning
(seconds; e.g. after the half-truck evaluation's tuning moved). ``--add-heldout --gains
RUN_JSON`` adds the held-out episodes (every row, the ceiling solved on each; tens of
minutes).
"""

import argparse
import json
import sys
from pathlib import Path

from hps_gym.analysis.processes import job_count
from hps_gym.files import write_atomic
from hps_gym.optimal.study.half_truck_ceiling import (
    add_agents,
    add_heldout,
    add_laws,
    add_road_models,
    measure,
    render,
)

if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python scripts/half_truck_ceiling.py")
    ap.add_argument("--gains", type=Path,
                    help="run.json of the half-truck evaluation (its tuning records)")
    ap.add_argument("--out", type=Path, required=True, help="the record (.json)")
    ap.add_argument("--plants", default="paper,field")
    ap.add_argument("--add-road-models", action="store_true",
                    help="add the AR(2) road model's MPC rows to the record at --out")
    ap.add_argument("--add-agents", metavar="NAME,...",
                    help="add these half-truck agents' rows to the record at --out")
    ap.add_argument("--refresh-laws", action="store_true",
                    help="run the law rows of the record at --out again with the tuning of "
                         "--gains")
    ap.add_argument("--add-heldout", action="store_true",
                    help="add the held-out episodes to the record at --out (needs --gains)")
    args = ap.parse_args()
    command = " ".join(["python scripts/half_truck_ceiling.py", *sys.argv[1:]])
    plants = [p.strip() for p in args.plants.split(",") if p.strip()]
    if args.refresh_laws or args.add_heldout:
        if args.gains is None:
            ap.error("--refresh-laws and --add-heldout need --gains")
        records = json.loads(args.gains.read_text())["tuning"]
        given = {p: records[p] for p in plants}
        old = json.loads(args.out.read_text())
        record = add_laws(old, given, command) if args.refresh_laws else \
            add_heldout(old, given, command, job_count(len(plants), None))
    elif args.add_agents:
        specs = [s.strip() for s in args.add_agents.split(",") if s.strip()]
        record = add_agents(json.loads(args.out.read_text()), specs, command)
    elif args.add_road_models:
        record = add_road_models(json.loads(args.out.read_text()), command)
    elif args.gains is None:
        ap.error("--gains is needed to run the study (or --add-road-models)")
    else:
        records = json.loads(args.gains.read_text())["tuning"]
        record = measure(records, plants, job_count(len(plants), None), command)
    write_atomic(args.out, json.dumps(record, indent=1) + "\n")
    write_atomic(args.out.with_suffix(".md"), render(record))
    print(render(record))
