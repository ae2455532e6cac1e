"""The committed benchmark report (docs/evaluation/summary.csv) matches a fresh run.

A subset is rerun here (two families, two plants, the passive strut, the best fixed
opening and two continuous laws, no frontier sweep): a family's rows depend only on that
family's episodes, so they must equal the committed rows.

Tolerance across machines: :data:`OBJECTIVE_TOL` points of objective and
:data:`METRIC_TOL` relative on the metric changes. The kernels call the C library's exp
and log, whose CPU-dispatched variants can differ in the last bit between machines; a
closed-loop law feeds such a difference back into its next command, and over a 13 s
episode it grows to about 1e-9 of the return (measured on the ceiling's open-loop
replays: 1.9e-9). The tolerances leave room for that growth and for the 6 significant
digits the CSV keeps, and are far below any difference the report calls a finding
(its intervals are 0.1 points wide and more).
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from hps_gym.analysis import main_job as evaluate

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "docs" / "evaluation" / "summary.csv"
OBJECTIVE_TOL = 0.01
"""Absolute tolerance on objective columns [% points]."""
METRIC_TOL = 1e-4
"""Relative tolerance on the other numeric columns."""
CONTROLLERS = "best_passive,skyhook_continuous,hybrid"
SUBSET = (("paper", "sine"), ("field", "bump"))


def _read(path: Path) -> dict[tuple[str, str, str], dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return {(r["controller"], r["plant"], r["family"]): r for r in csv.DictReader(fh)}


@pytest.mark.parametrize(("plant", "family"), SUBSET)
def test_a_fresh_subset_reproduces_the_committed_summary(tmp_path, plant, family):
    out = tmp_path / "report"
    assert evaluate.main(["--plants", plant, "--families", family, "--controllers",
                          CONTROLLERS, "--no-agent", "--no-frontier", "--no-plots", "--quiet",
                          "--jobs", "1", "--out", str(out)]) == 0
    fresh = _read(out / "summary.csv")
    committed = _read(COMMITTED)
    keys = [k for k in fresh if k[2] == family]
    assert {k[0] for k in keys} == {"passive", *CONTROLLERS.split(",")}
    for key in keys:
        new, old = fresh[key], committed[key]
        assert new["n_seeds"] == old["n_seeds"] and new["n_episodes"] == old["n_episodes"]
        for col in ("objective", "objective_lo", "objective_hi"):
            assert float(new[col]) == pytest.approx(float(old[col]), abs=OBJECTIVE_TOL), \
                (key, col)
        for col in ("wk_change", "dlc_change", "stops_s", "liftoff_s", "peak_travel_change",
                    "vdv_change", "valve_activity"):
            if old[col] != "":
                assert float(new[col]) == pytest.approx(float(old[col]), rel=METRIC_TOL,
                                                        abs=1e-6), (key, col)
