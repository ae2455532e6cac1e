"""The benchmark's training env, declared once: what to train a candidate on to be comparable.

:func:`benchmark_env_kwargs` gives the env keywords of ``gym.make("HPSQuarterCar-v0",
...)`` whose episodes are the training split of the benchmark
(:func:`hps_gym.analysis.suite.training_scenarios` draws the laws' training roads from the
same distributions): both plants, the front and rear strut, full and empty (``variants``,
one drawn per episode), the default reward (the declared objective), and roads of the
three evaluation families that are none of the validation, evaluation or held-out roads:

* the paper's sine roads on the env's default grid (0.5-5 Hz in 0.25 Hz steps, 1-5 cm),
  but not at the suite's 5 cm at 1, 2, 3 and 4 Hz;
* the paper's half-sine bump series (0.065 m x 0.64 m, a bump every 3 s from 1 s) at
  3, 4, 6, 7, 8, 9, 11 and 12 m/s (the suite's bumps run at 2, 5 and 10 m/s);
* ISO 8608 roads of class C, D or E at 6-14 m/s, a new random profile every episode.

``tests/test_training_env.py`` checks that no road of this distribution has the shape of
a validation, evaluation or held-out road, and that the configs' ``benchmark_env: true`` and the zoo
configs carry exactly these keywords.

>>> import gymnasium as gym, hps_gym
>>> from hps_gym.analysis import benchmark_env_kwargs
>>> env = gym.make("HPSQuarterCar-v0", **benchmark_env_kwargs())
>>> sorted(env.reset(seed=0)[1]["variant"])
['axle', 'load', 'plant']
"""

from __future__ import annotations

from typing import Any

from hps_gym.analysis import suite

__all__ = ["TRAINING_VARIANTS", "benchmark_env_kwargs", "training_roads"]

TRAINING_VARIANTS: tuple[dict[str, str], ...] = tuple(
    {"plant": plant, "axle": axle, "load": load}
    for plant in ("paper", "field") for axle, load in suite.AXLE_LOADS)
"""Every plant, strut and payload of the training split (the held-out mid payload is not
among them)."""

SINE_FREQUENCIES = tuple(round(0.5 + 0.25 * k, 2) for k in range(19))
SINE_AMPLITUDES = (0.01, 0.02, 0.03, 0.04, 0.05)
BUMP_SPEEDS = tuple(float(v) for v in range(2, 13) if float(v) not in suite.BUMP_SPEEDS)


def training_roads() -> dict[str, Any]:
    """The road distribution of the training env (a mixture spec, SI units)."""
    free = [f for f in SINE_FREQUENCIES if f not in suite.SINE_FREQUENCIES]
    low = [a for a in SINE_AMPLITUDES if a != suite.SINE_AMPLITUDE]
    n_low, n_high = len(SINE_FREQUENCIES) * len(low), len(free)
    sines = n_low + n_high  # the sine family as likely as the bumps and the ISO roads
    return {"type": "mixture", "weights": [n_low, n_high, sines, sines],
            "roads": [
                {"type": "sine", "frequency": list(SINE_FREQUENCIES), "amplitude": low},
                {"type": "sine", "frequency": free, "amplitude": suite.SINE_AMPLITUDE},
                {"type": "half_sine", "height": suite.BUMP_HEIGHT, "length": suite.BUMP_LENGTH,
                 "speed": list(BUMP_SPEEDS), "start_time": 1.0, "period": 3.0},
                {"type": "iso8608", "class": list(suite.ISO_CLASSES),
                 "speed": {"uniform": list(suite.TRAINING_SPEEDS)}},
            ]}


def benchmark_env_kwargs() -> dict[str, Any]:
    """Env keywords of the benchmark's training env (the default reward: no ``reward`` key)."""
    return {"road": training_roads(), "variants": [dict(v) for v in TRAINING_VARIANTS]}
