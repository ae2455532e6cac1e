"""The evaluation layer: suites, rollouts, metrics, statistics, the frontier, the report.

Imports point one way: ``suite`` and ``metrics`` need nothing of this package;
``rollout`` runs policies over a suite; ``statistics`` and ``frontier`` are pure
numbers; ``summary`` turns rollout rows into the report's numbers; ``ceiling``
reads the committed offline optimum (package data) and its yardsticks; ``figures``
draws those numbers (it never imports ``report`` or ``rollout``); ``report``
writes the Markdown and CSV; ``evaluate`` is the ``hps-gym evaluate`` command.
``plant_sweep`` sweeps fixed openings on both plants and ``plant_sweep_report``
writes that sweep as docs/field-plant.md.
Agents are never imported: they are passed in, or found through the
``hps_gym.policies`` entry points.
"""

from __future__ import annotations

__all__ = ["ceiling", "evaluate", "figures", "frontier", "metrics", "plant_sweep",
           "plant_sweep_report", "report", "rollout", "statistics", "suite", "summary"]
