"""Package layout beyond ``pyproject.toml``: the packages and where their folders are.

* ``hps_gym`` and its subpackages;
* the ``agents/`` folder, installed as ``hps_gym_agents`` (and nothing as ``agents``: that
  top-level name belongs to other distributions, such as the OpenAI Agents SDK; in a
  checkout the folder imports as ``agents`` from the repository root, docs/agents.md);
* the top-level ``configs/`` folder (the agents' YAML hyperparameter files), installed as
  ``hps_gym_agents.configs`` so that ``load_config("ppo")`` and
  ``hps-gym train --config ppo`` find the files in a wheel install as in a checkout
  (``importlib.resources``).
"""

from setuptools import find_namespace_packages, setup

LIBRARY = find_namespace_packages(include=["hps_gym", "hps_gym.*"], exclude=["*__pycache__*"])
AGENTS = ["hps_gym_agents" + name[len("agents"):] for name in find_namespace_packages(
    include=["agents", "agents.*"], exclude=["*__pycache__*", "agents.pretrained*"])]

setup(
    packages=LIBRARY + AGENTS + ["hps_gym_agents.configs"],
    package_dir={"hps_gym_agents": "agents", "hps_gym_agents.configs": "configs"},
)
