"""The training section of docs/benchmarks.md, from the rows of a training measurement.

The rows are measured by ``hps_gym_agents.throughput`` (``hps-gym bench --training``,
which needs the agents extra); this module only turns their numbers into Markdown.
A row is a mapping with the setup's ``algo`` (``ppo``, ``sac``, ``td3``), ``group``
(``a`` SB3 as its docs show on HPSQuarterCar-v0, ``b`` the same on the peer env,
``c`` the shipped config, ``d`` the shipped config with overrides), ``label``,
``env_id``, its settings (``cars``, ``threads``, ``net``, ``batch``,
``grads_per_1k``), the medians over the rounds (``steps``, ``wall``, ``cpu``,
``load``, ``sps``, ``cpu_sps``), their extremes (``sps_min``, ``sps_max``,
``cpu_sps_min``, ``cpu_sps_max``), ``rounds``, ``capped``, and the ratios to the
algorithm's row (a), ``vs_a`` and ``cpu_vs_a``.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from typing import Any

from hps_gym.bench.markdown import TRAIN_BEGIN, TRAIN_END, table

__all__ = ["TRAINING_HOW", "peer_table", "spread_line", "training_reading",
           "training_section", "training_table"]


def _rate(x: float) -> str:
    """Steps per second with thousands separators, e.g. ``12,345``."""
    return f"{x:,.0f}"


def _pair(x: float, y: float) -> str:
    """``"1.23x (CPU 1.10x)"``: a wall-clock ratio and its CPU-time ratio."""
    return f"{x:.2f}x (CPU {y:.2f}x)"


def _row(rows: Sequence[Mapping[str, Any]], algo: str, group: str) -> Mapping[str, Any]:
    """The first row of an algorithm and group."""
    return next(r for r in rows if r["algo"] == algo and r["group"] == group)


def training_table(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """The Markdown table of every row (a min-max column when there are several rounds)."""
    spread = any(r["rounds"] > 1 for r in rows)
    header = ["algo", "setup", "env", "cars", "torch threads", "net", "batch",
              "grad steps / 1k env steps", "env steps timed", "wall s", "steps/s",
              *(["min-max over rounds"] if spread else []), "vs (a)", "steps / CPU s",
              "CPU vs (a)", "load 1 min"]
    body = [[r["algo"].upper(), r["label"], r["env_id"], r["cars"], r["threads"], r["net"],
             r["batch"], f"{r['grads_per_1k']:.1f}",
             f"{r['steps']:.0f}{' (cap)' if r['capped'] else ''}", f"{r['wall']:.2f}",
             _rate(r["sps"]),
             *([f"{_rate(r['sps_min'])}-{_rate(r['sps_max'])}"] if spread else []),
             f"{r['vs_a']:.2f}x", _rate(r["cpu_sps"]), f"{r['cpu_vs_a']:.2f}x",
             f"{r['load']:.2f}"] for r in rows]
    return table(header, body)


def peer_table(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """(a) against its classic-control peer (b), per algorithm."""
    body = []
    for algo in dict.fromkeys(r["algo"] for r in rows):
        a, b = _row(rows, algo, "a"), _row(rows, algo, "b")
        body.append([algo.upper(), _rate(a["sps"]), b["env_id"], _rate(b["sps"]),
                     f"{a['sps'] / b['sps']:.2f}x", f"{a['cpu_sps'] / b['cpu_sps']:.2f}x"])
    return table(["algo", "(a) HPSQuarterCar-v0, steps/s", "peer (b)", "peer, steps/s",
                  "(a) / (b)", "(a) / (b) in CPU time"], body)


def spread_line(rows: Sequence[Mapping[str, Any]]) -> str | None:
    """Round-to-round spread of the rates (max / min - 1), or None for one round."""
    if not any(r["rounds"] > 1 for r in rows):
        return None
    wall = {f"{r['algo'].upper()} {r['label']}": r["sps_max"] / r["sps_min"] - 1 for r in rows}
    cpu = [r["cpu_sps_max"] / r["cpu_sps_min"] - 1 for r in rows]
    worst = max(wall, key=wall.get)
    mid_wall, mid_cpu = statistics.median(wall.values()), statistics.median(cpu)
    return (f"- Noise: between rounds the same row's steps/s differed by {mid_wall:.0%} in "
            f"the median row and by {wall[worst]:.0%} at most ({worst}); its steps per CPU "
            f"second by {mid_cpu:.0%} in the median row and {max(cpu):.0%} at most. Ratios "
            "within that spread do not separate two setups.")


def training_reading(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """One paragraph per algorithm and one on the noise, every figure taken from the rows."""
    out = []
    for algo in dict.fromkeys(r["algo"] for r in rows):
        mine = [r for r in rows if r["algo"] == algo]
        a, b, c = (_row(mine, algo, g) for g in "abc")
        best = max(mine, key=lambda r: r["sps"])
        knobs = ", ".join(f"{r['label'][4:]} "
                          f"{_pair(r['sps'] / c['sps'], r['cpu_sps'] / c['cpu_sps'])}"
                          for r in mine if r["group"] == "d")
        out.append(
            f"- {algo.upper()}: SB3's documented setup runs HPSQuarterCar-v0 at "
            f"{_rate(a['sps'])} env steps/s, "
            f"{_pair(a['sps'] / b['sps'], a['cpu_sps'] / b['cpu_sps'])} its peer {b['env_id']} "
            f"({_rate(b['sps'])}/s). configs/{algo}.yml as `hps-gym train` builds it runs "
            f"at {_pair(c['vs_a'], c['cpu_vs_a'])} (a), with {c['cars']} cars and "
            f"{c['grads_per_1k']:.1f} gradient steps per 1k env steps against "
            f"{a['grads_per_1k']:.1f} for (a). Against (c): {knobs}. Fastest row: "
            f"{best['label']}, {best['vs_a']:.2f}x (a), at {best['grads_per_1k']:.1f} gradient "
            "steps per 1k env steps.")
    noise = spread_line(rows)
    return out + ([noise] if noise else [])


TRAINING_HOW = """\
How: every row is one `model.learn` of the SB3 class named in its algo column,
timed with `time.perf_counter` (wall) and `time.process_time` (CPU of this
process, all its threads), in one process, the setups back to back in the
order of the table after one short warm-up learn of each kind of setup (numba
and torch first calls). Steps/s are env steps (summed over the cars) per
second of the timed call, including rollouts, gradient steps and SB3's
bookkeeping; validation, checkpoints and the run folder's CSV/TensorBoard
logger of `hps-gym train` are not part of it (SB3's default logger, no output).
PPO learns from a fresh model (SB3 completes the last rollout, so the step
count is a whole number of rollouts); SAC and TD3 first learn untimed through
`learning_starts` and their first gradient step, then the timed call goes on
for the step budget or until the time cap, whichever comes first ("(cap)"
after the step count; the rate is then over the steps done).

- (a) SB3 as its docs show: `make_vec_env("HPSQuarterCar-v0", n_envs=8)`
  (DummyVecEnv over `gym.make`, default env keywords and reward) and
  `Algo("MlpPolicy", env, seed=0)` with SB3's default hyperparameters.
- (b) the same on the peer: CartPole-v1 for PPO; Pendulum-v1 for SAC and TD3,
  which need a Box action space.
- (c) configs/<algo>.yml built by `agents.build` as `hps-gym train` builds it
  (batched native vector env, VecNormalize, the config's hyperparameters and
  torch threads), with `env_kwargs.reward` removed, i.e. the env's default reward.
- (d) (c) with the `hps-gym train --set` overrides named in the setup column.

All rows run torch with one thread except `torch_threads=2`: rows (a) and (b)
call `torch.set_num_threads(1)` (the machine line gives torch's thread count at
the start of the process, its default unless OMP_NUM_THREADS is set).
"grad steps / 1k env steps" is what the settings prescribe (PPO: n_epochs x
minibatches per rollout; SAC/TD3: gradient_steps per train_freq x cars); a row
with fewer of them learns less per env step, so its speed is not a free gain.
Ratios "vs (a)" divide by row (a) of the same algorithm. Other processes share
the machine; the load column is the 1-minute load average when each timed call
started.
"""
"""The method paragraph of the training section."""


def training_section(rows: Sequence[Mapping[str, Any]], meta: Mapping[str, Any]) -> str:
    """The marked training section of docs/benchmarks.md.

    Args:
        rows: The measured rows (see the module's docstring), in table order.
        meta: ``command``, ``date``, ``cpu``, ``cores``, ``versions``,
            ``torch_default_threads``, ``thread_env``, ``load_before``, ``load_after``,
            ``rounds``, ``elapsed`` (seconds) and ``budget`` (the budgets in words).

    Returns:
        The section, from :data:`TRAIN_BEGIN` to :data:`TRAIN_END`.
    """
    lines = [
        TRAIN_BEGIN,
        "## Training throughput (SB3 learn loop)",
        "",
        f"Generated by `{meta['command']}` on {meta['date']} ({meta['cpu']}, "
        f"{meta['cores']} cores; {meta['versions']}; torch threads at start "
        f"{meta['torch_default_threads']}; {meta['thread_env']}).",
        f"Load average before / after: {meta['load_before']} / {meta['load_after']} "
        f"(1, 5, 15 min); {meta['rounds']} round(s), {meta['elapsed']:.0f} s in all.",
        meta["budget"],
        "",
        TRAINING_HOW,
        "### Every setup",
        "",
        *training_table(rows),
        "",
        "### HPSQuarterCar-v0 (a) against its classic-control peer (b)",
        "",
        *peer_table(rows),
        "",
        "### Reading (figures from the tables above)",
        "",
        *training_reading(rows),
        TRAIN_END,
    ]
    return "\n".join(lines)


