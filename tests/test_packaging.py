"""The agents package under its unambiguous import name ``hps_gym_agents``.

Another widely used package installs the top-level name ``agents``; with both
installed, ``import agents`` may be that one, and ``import hps_gym_agents`` is
always this project's (the same code as the ``agents/`` folder).
"""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

PROBE = """
import sys
import numpy as np
import agents
import hps_gym_agents
assert agents.OTHER is True, agents.__file__
policy = hps_gym_agents.load_pretrained("td3")
action, _ = policy.predict(np.zeros(6, np.float32))
assert action.shape == (1,) and -1 <= action[0] <= 1
from hps_gym_agents import config, train
assert train.load_config is config.load_config
from hps_gym import listing
assert {"td3", "sensors-v2"} <= {n for n, _ in listing.sections()["shipped agents"]}
print(hps_gym_agents.__file__)
"""


def _other_agents(tmp_path: Path) -> Path:
    """A stand-in for the other package named ``agents``."""
    pkg = tmp_path / "other" / "agents"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("OTHER = True\n")
    return pkg.parent


def _probe(pythonpath: list[Path], cwd: Path) -> str:
    env = {"PYTHONPATH": ":".join(str(p) for p in pythonpath), "PATH": "/usr/bin:/bin",
           "NUMBA_NUM_THREADS": "1"}
    run = subprocess.run([sys.executable, "-c", PROBE], env=env, cwd=cwd, capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stderr
    return run.stdout.strip().splitlines()[-1]


def test_the_editable_install_gives_ours_beside_another_agents(tmp_path) -> None:
    where = _probe([_other_agents(tmp_path)], cwd=tmp_path)
    assert Path(where) == ROOT / "agents" / "__init__.py"


def test_a_built_wheel_gives_ours_beside_another_agents(tmp_path) -> None:
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps",
                            "--no-build-isolation", "-w", str(tmp_path / "dist"), str(ROOT)],
                           capture_output=True, text=True)
    if build.returncode != 0 and "No module named" in build.stderr:
        pytest.skip(f"cannot build a wheel here: {build.stderr.strip()[-200:]}")
    assert build.returncode == 0, build.stderr
    (wheel,) = (tmp_path / "dist").glob("hps_gym-*.whl")
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        zf.extractall(site)
    assert "hps_gym_agents/pretrained/td3/policy.npz" in names
    for top in ("hps_gym", "agents"):  # every package folder, under both names for agents
        for init in (ROOT / top).rglob("__init__.py"):
            rel = init.relative_to(ROOT).as_posix()
            assert rel in names, rel
            if top == "agents":
                assert "hps_gym_agents" + rel[len("agents"):] in names, rel
    for name in ("agents", "hps_gym_agents"):
        assert f"{name}/configs/ppo.yml" in names and f"{name}/configs/zoo/ppo.yml" in names
    assert "hps_gym/data/classical_gains.yaml" in names
    assert "hps_gym/data/classical_gains_field.yaml" in names
    for name in ("ceiling.csv", "ceiling_schedules.csv", "ceiling_meta.json"):
        assert f"hps_gym/data/optimal/{name}" in names
    assert any(n.endswith("entry_points.txt") for n in names)
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    assert "hps_gym_agents.catalog:entries" in (site / entry_points).read_text()
    where = _probe([_other_agents(tmp_path), site], cwd=tmp_path)
    assert Path(where) == site / "hps_gym_agents" / "__init__.py"
