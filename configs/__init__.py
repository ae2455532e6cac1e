"""The agents' YAML hyperparameter files, installed as the package ``hps_gym_agents.configs``.

Read them by name with :func:`hps_gym_agents.config.config_path` (``"ppo"`` ->
``ppo.yml``, ``"search/ppo"`` -> ``search/ppo.yml``); see ``setup.py``.
"""
