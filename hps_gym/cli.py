"""The ``hps-gym`` command: one entry point, thin subcommands.

Each subcommand forwards its arguments to the ``main(argv)`` of the module
that does the work, imported only when it is used (so ``hps-gym evaluate``
never imports torch):

    hps-gym evaluate   the benchmark (hps_gym.analysis): objective, frontier, report
    hps-gym reproduce  the paper's figures and numbers (docs/reproduction)
    hps-gym list       presets, plants, road types, shipped agents and configs
    hps-gym baselines  returns of the trivial policies (passive, open, closed)
    hps-gym tune-laws  tune the classical laws and fixed openings on the training roads
    hps-gym ceiling    the semi-active ceiling and MPC on short scenarios (needs [optimal])
    hps-gym bench      steps per second of the env (docs/benchmarks.md); --training
                       the SB3 learn loop's throughput (needs [agents])
    hps-gym train      train an SB3 agent from a configs/ file   (needs [agents])
    hps-gym tune       an Optuna study over a configs/ search space (needs [agents])
    hps-gym distill    DAgger from the fast preview MPC into a policy (needs [agents,optimal])
    hps-gym --version  the installed version

The agents commands import the agents package by its unambiguous name
``hps_gym_agents`` (the same code as the ``agents/`` folder), so they work when
another package named ``agents`` is installed.
"""

from __future__ import annotations

import importlib
import re
import sys

COMMANDS = {
    "evaluate": ("hps_gym.analysis.main_job", "the benchmark: every controller on the declared "
                 "objective, per plant and road family"),
    "reproduce": ("hps_gym.paper", "reproduce the paper's figures and numbers"),
    "list": ("hps_gym.listing", "presets, plants, road types, shipped agents and configs"),
    "baselines": ("hps_gym.baselines", "returns of the trivial policies on the default roads"),
    "tune-laws": ("hps_gym.analysis.tuning", "tune the classical laws and the best fixed "
                  "openings on the training roads"),
    "ceiling": ("hps_gym.optimal.study", "the semi-active ceiling and MPC on short scenarios "
                "(extra: optimal)"),
    "bench": ("hps_gym.bench.cli", "steps per second of the env, single and vector "
              "(docs/benchmarks.md)"),
    "train": ("hps_gym_agents.train", "train a Stable-Baselines3 agent (extra: agents)"),
    "tune": ("hps_gym_agents.tune", "Optuna study over hyperparameters (extra: agents)"),
    "distill": ("hps_gym_agents.distill.run", "distil the fast preview MPC into a policy by "
                "DAgger (extras: agents, optimal)"),
}


def plain(text: str) -> str:
    """Docstring text for a terminal: ``x`` and :role:`x` markup reduced to x.

    >>> plain("``hps-gym list``: see :func:`~hps_gym.listing.main`")
    'hps-gym list: see hps_gym.listing.main'
    """
    text = re.sub(r"``([^`]+)``", r"\1", text)
    return re.sub(r":[a-z]+:`~?([^`]+)`", r"\1", text)


def _usage() -> str:
    lines = ["usage: hps-gym <command> [options]", "", "commands:"]
    lines += [f"  {name:<10} {help_}" for name, (_, help_) in COMMANDS.items()]
    lines += ["", "hps-gym <command> --help shows a command's options; hps-gym --version the "
              "version."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run a subcommand; returns its exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage())
        return 0
    if argv[0] in ("-V", "--version"):
        from hps_gym import __version__

        print(f"hps-gym {__version__}")
        return 0
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        print(f"hps-gym: unknown command {name!r}\n\n{_usage()}", file=sys.stderr)
        return 2
    module_name = COMMANDS[name][0]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        print(f"hps-gym {name}: cannot import {err.name!r}; install the extra it needs, "
              "e.g. pip install -e '.[agents]'", file=sys.stderr)
        return 2
    result = module.main(rest)
    return int(result or 0)


if __name__ == "__main__":
    sys.exit(main())
