"""What the wheelbase preview buys the half-truck's rear axle (docs/environment.md).

Usage:
    python scripts/half_truck_preview.py

Each base law per strut, without and with the rear feed-forward from the front axle
(gain and look-ahead chosen on training roads), on held-out roads, both plants
(``hps_gym.half_truck.rollout.preview_study``). Prints a markdown table.
"""

from __future__ import annotations

from hps_gym.half_truck.rollout import preview_study

COLUMNS = ("cost", "cost_comfort", "cost_tire_load_rear", "cost_travel_rear",
           "rear_body_acc_rms")


def main() -> int:
    print("| plant | law | rear feed-forward (gain, look-ahead) | " + " | ".join(COLUMNS) + " |")
    print("|---" * (3 + len(COLUMNS)) + "|")
    for plant in ("paper", "field"):
        for r in preview_study(plant):
            ff = f"{r['gain']:g}, {r['lookahead']:g} s" if r["preview"] else "none"
            print(f"| {plant} | {r['base']} | {ff} | "
                  + " | ".join(f"{r[c]:.3f}" for c in COLUMNS) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
