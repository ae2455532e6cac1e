"""Agents trained elsewhere: an SB3 ``.zip``, an rl-baselines3-zoo log folder, and the loader
``hps-gym evaluate`` calls for every agent spec it cannot resolve itself.

:func:`load_agent` (the ``hps_gym.agent_loaders`` entry point of this package) takes, in
order: an SB3 model ``.zip``; a folder with an exported agent (``agent.yml``, or a run
folder's ``export/``); an rl-baselines3-zoo log folder (``logs/<algo>/<env>_<n>/``, or
``logs/<algo>/`` for its latest run); a shipped agent's name. Whatever the way in, the
result has SB3's ``predict`` on the env's raw observations, the env keywords it observes
with (``env_kwargs``) and a ``describe()`` of what it knows.

What an SB3 model observes is not in its zip: it comes from the zoo's saved config
(``<env>/config.yml``: ``env_kwargs``, ``frame_stack``), or must be given
(``env_kwargs=``); the observation size in the zip must match it, else the load fails
with both sizes named. The algorithm is read from the zip (its policy class's module).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .describe import Description, observation_text, reward_record
from .pretrained import FrameStack, load, load_pretrained

__all__ = ["AgentLoadError", "SB3Agent", "load_agent", "load_sb3", "load_zoo"]

ENV_ID = "HPSQuarterCar-v0"
ALGO_PACKAGES = ("stable_baselines3", "sb3_contrib", "sbx")
"""Packages whose model zips load here (``sbx``: SBX's JAX algorithms, the ``sbx`` extra)."""


class AgentLoadError(FileNotFoundError):
    """An agent spec that names nothing loadable; the message says what was looked for."""


ACTOR_CRITIC = {"n_epochs": "PPO", None: "A2C"}
"""SB3's on-policy algorithms share ActorCriticPolicy; PPO's saved data has ``n_epochs``."""


def _algo_class(zip_path: Path) -> type:
    """The SB3 (sb3-contrib, SBX) algorithm class that saved ``zip_path``: the package and
    algorithm of its policy class's module (``stable_baselines3.td3.policies`` -> TD3), and
    for the shared ``ActorCriticPolicy`` PPO when its data has ``n_epochs``, else A2C."""
    import importlib

    from stable_baselines3.common.save_util import load_from_zip_file

    data, _, _ = load_from_zip_file(zip_path, load_data=True, device="cpu")
    data = data or {}
    policy = data.get("policy_class")
    module = getattr(policy, "__module__", "") or ""
    parts = module.split(".")
    if len(parts) < 2 or parts[0] not in ALGO_PACKAGES:
        raise AgentLoadError(f"{zip_path}: not an SB3 model zip (policy class module "
                             f"{module!r}; expected {ALGO_PACKAGES[0]}.<algo>.policies)")
    try:
        package = importlib.import_module(parts[0])
    except ImportError as err:
        raise AgentLoadError(f"{zip_path}: saved by {parts[0]}, which is not installed "
                             f"({err})") from None
    if parts[1] == "common":
        if "recurrent" in module:
            raise AgentLoadError(f"{zip_path}: a recurrent policy ({module}) keeps a state "
                                 "the benchmark's rollouts do not pass; not supported")
        name = ACTOR_CRITIC["n_epochs"] if "n_epochs" in data else ACTOR_CRITIC[None]
    else:
        name = next((n for n in dir(package) if n.lower() == parts[1]), None)
    if name is None or not hasattr(package, name):
        raise AgentLoadError(f"{zip_path}: algorithm {parts[1]!r} is not in {parts[0]}")
    return getattr(package, name)


class SB3Agent:
    """An SB3 model as an evaluation policy: observation normalisation and history as in
    training, deterministic actions.

    Args:
        model: The SB3 model (``predict``).
        env_kwargs: The env keywords it observes with.
        obs_rms: ``(mean, var, clip, epsilon)`` of its VecNormalize, or None.
        frame_stack: Observations side by side (VecFrameStack), 1 for none.
        source: Where it was loaded from (for ``describe``).
        trained_env: The env keywords it was trained on, when recorded (zoo config).
    """

    def __init__(self, model: Any, env_kwargs: Mapping[str, Any], obs_rms: Any = None,
                 frame_stack: int = 1, source: str = "",
                 trained_env: Mapping[str, Any] | None = None) -> None:
        self.model = model
        self.env_kwargs = dict(env_kwargs)
        self.obs_rms = obs_rms
        self.frame_stack = int(frame_stack)
        self._stack = FrameStack(self.frame_stack) if self.frame_stack > 1 else None
        self.source = source
        self.trained_env = dict(trained_env) if trained_env is not None else None
        self.name = Path(source).stem or "sb3"

    def reset(self) -> None:
        """Forget the observation history (every episode group starts from rest)."""
        if self._stack is not None:
            self._stack.reset()

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3's predict on raw observations (one (n_obs,) or a batch (N, n_obs))."""
        obs = np.asarray(observation, dtype=np.float32)
        if self._stack is not None:
            obs = self._stack(obs, episode_start)
        if self.obs_rms is not None:
            mean, var, clip, eps = self.obs_rms
            obs = np.clip((obs - mean) / np.sqrt(var + eps), -clip, clip).astype(np.float32)
        action, _ = self.model.predict(obs, deterministic=True)
        return np.asarray(action, dtype=np.float32), state

    def describe(self) -> Description:
        """What it observes (its env keywords) and, when the zoo recorded it, what it was
        trained on and for."""
        algo = type(self.model).__name__
        sees = observation_text(self.env_kwargs, self.frame_stack)
        if self.trained_env is None:
            return Description(sees, f"an unrecorded env ({algo} from {self.source})",
                               "an unrecorded reward", False, ())
        trained = self.trained_env
        plant = str(trained.get("plant", "paper"))
        case = f"{trained.get('axle', 'front')} {trained.get('load', 'full')}"
        reward = reward_record(trained.get("reward"), trained.get("dt", 0.01),
                               trained.get("substeps", 10))
        same = reward == reward_record(None)
        return Description(sees, f"the {plant} plant ({case}; {algo}, rl-baselines3-zoo)",
                           "the benchmark reward" if same else "another reward", False,
                           (plant,))


def _obs_size(env_kwargs: Mapping[str, Any]) -> int:
    from hps_gym.envs.config import EnvConfig
    from hps_gym.envs.layout import observation_table

    return len(observation_table(EnvConfig.coerce(**{k: v for k, v in env_kwargs.items()
                                                     if k != "road"})))


def _check_size(model: Any, env_kwargs: Mapping[str, Any], frame_stack: int, where: str) -> None:
    want = int(np.prod(model.observation_space.shape))
    have = _obs_size(env_kwargs) * frame_stack
    if want != have:
        raise AgentLoadError(
            f"{where}: the model observes {want} values, the env keywords {dict(env_kwargs)} "
            f"with frame_stack={frame_stack} give {have}; give the env keywords it was "
            "trained with (observation, preview, strut_pressure)")


def _vecnormalize(path: Path, env_kwargs: Mapping[str, Any]) -> tuple:
    """(mean, var, clip, epsilon) of a saved VecNormalize (SB3's public ``load``)."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    import hps_gym  # noqa: F401 - registers the env

    kw = {k: v for k, v in env_kwargs.items() if k != "road"}
    venv = VecNormalize.load(str(path), DummyVecEnv([lambda: gym.make(ENV_ID, **kw)]))
    if not venv.norm_obs:
        return None
    return (np.asarray(venv.obs_rms.mean), np.asarray(venv.obs_rms.var),
            float(venv.clip_obs), float(venv.epsilon))


def load_sb3(zip_path: str | Path, vecnormalize: str | Path | None = None,
             env_kwargs: Mapping[str, Any] | None = None, frame_stack: int = 1,
             trained_env: Mapping[str, Any] | None = None) -> SB3Agent:
    """An SB3 model zip (the algorithm read from it) with its optional VecNormalize.

    Args:
        zip_path: The model.
        vecnormalize: A saved VecNormalize (``vecnormalize.pkl``); None: none, or the file
            of that name beside the zip.
        env_kwargs: The env keywords it observes with (default: the default sensors; the
            zip's observation size must match them).
        frame_stack: Observations side by side it was trained with.
        trained_env: The env keywords of its training, when known.

    Raises:
        AgentLoadError: No such zip, not an SB3 model, or a size that does not match.
    """
    zip_path = Path(zip_path)
    if not zip_path.is_file():
        raise AgentLoadError(f"{zip_path}: no such SB3 model zip")
    algo = _algo_class(zip_path)
    model = algo.load(str(zip_path), device="cpu")
    kwargs = dict(env_kwargs or {})
    _check_size(model, kwargs, frame_stack, str(zip_path))
    if vecnormalize is None and (zip_path.parent / "vecnormalize.pkl").is_file():
        vecnormalize = zip_path.parent / "vecnormalize.pkl"
    rms = _vecnormalize(Path(vecnormalize), kwargs) if vecnormalize is not None else None
    return SB3Agent(model, kwargs, rms, frame_stack, str(zip_path), trained_env)


def _zoo_run(folder: Path) -> Path | None:
    """The zoo run folder of ``folder``: itself (``<env>_<n>`` holding ``<env>.zip``), or
    the latest run below an algorithm folder."""
    if (folder / f"{ENV_ID}.zip").is_file() or (folder / "best_model.zip").is_file():
        return folder
    runs = sorted((p for p in folder.glob(f"{ENV_ID}_*") if p.name.rsplit("_", 1)[-1].isdigit()),
                  key=lambda p: int(p.name.rsplit("_", 1)[-1]))
    return runs[-1] if runs else None


def load_zoo(folder: str | Path, env_kwargs: Mapping[str, Any] | None = None,
             best: bool = False) -> SB3Agent:
    """An rl-baselines3-zoo log folder: its model, its saved hyperparameters (the env
    keywords it observes with, ``frame_stack``) and its VecNormalize, read with the zoo's
    own ``get_saved_hyperparams``.

    Raises:
        AgentLoadError: Not a zoo log folder (the message says what one holds).
    """
    folder = Path(folder)
    run = _zoo_run(folder)
    if run is None:
        raise AgentLoadError(
            f"{folder}: not an rl-baselines3-zoo log folder: a run folder holds "
            f"{ENV_ID}.zip (or best_model.zip) and {ENV_ID}/config.yml (an algorithm folder "
            f"holds {ENV_ID}_<n>/ runs)")
    from rl_zoo3.utils import get_saved_hyperparams

    stats = run / ENV_ID
    hyper, _ = get_saved_hyperparams(str(stats))
    trained = dict(hyper.get("env_kwargs") or {})
    observes = {k: trained[k] for k in ("observation", "preview", "strut_pressure", "plant",
                                        "axle", "load", "dt", "substeps") if k in trained}
    observes.update(env_kwargs or {})
    model = run / ("best_model.zip" if best and (run / "best_model.zip").is_file()
                   else f"{ENV_ID}.zip")
    vecnorm = stats / "vecnormalize.pkl"
    return load_sb3(model, vecnorm if vecnorm.is_file() else None, observes,
                    int(hyper.get("frame_stack") or 1), trained)


def load_agent(spec: str | Path | None = None, vecnormalize: str | Path | None = None,
               env_kwargs: Mapping[str, Any] | None = None) -> Any:
    """Any agent of this package's ways in (see the module docstring), by spec.

    Args:
        spec: A model zip, an exported or zoo folder, or a shipped agent's name (None: the
            default shipped agent).
        vecnormalize: With a zip: its VecNormalize file.
        env_kwargs: What the agent observes, when its files do not say.

    Raises:
        AgentLoadError: Nothing loadable; the message says what was looked for.
    """
    if spec is None:
        return load_pretrained(None)
    path = Path(spec)
    if path.suffix == ".zip":
        return load_sb3(path, vecnormalize, env_kwargs)
    if path.is_dir():
        if (path / "agent.yml").is_file() or (path / "export" / "agent.yml").is_file():
            return load(path)
        if _zoo_run(path) is None:
            raise AgentLoadError(
                f"{path}: neither an exported agent (agent.yml and policy.npz, or a training "
                f"run's export/) nor an rl-baselines3-zoo log folder ({ENV_ID}.zip and "
                f"{ENV_ID}/config.yml, or an algorithm folder of {ENV_ID}_<n>/ runs)")
        return load_zoo(path, env_kwargs)
    try:
        return load_pretrained(str(spec))
    except FileNotFoundError as err:
        raise AgentLoadError(
            f"{spec!r} is no SB3 model zip, no folder (an exported agent holds agent.yml and "
            f"policy.npz; an rl-baselines3-zoo run folder holds {ENV_ID}.zip and "
            f"{ENV_ID}/config.yml) and no shipped agent ({err})") from None
