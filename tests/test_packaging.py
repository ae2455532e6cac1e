"""The agents package installs as ``hps_gym_agents`` only; ``agents`` is the checkout's name.

Another widely used package installs the top-level name ``agents``. An install of
hps-gym (editable or wheel) writes nothing under that name, and
``import hps_gym_agents`` is always this project's package (the ``agents/`` folder).
In a checkout, the repository root on ``sys.path`` imports the same folder as
``agents``, with the shipped configs and agents found under that name too.
"""

from __future__ import annotations

import ast
import importlib.util
import shutil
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
assert {"ppo", "sac", "td3"} <= set(config.config_names()), config.config_names()
assert "ppo" in config.config_names("search") and config.load_config("ppo").algo == "ppo"
from hps_gym import listing
sections = listing.sections()
assert {"td3", "sensors-v2"} <= {n for n, _ in sections["shipped agents"]}
assert "configs/ppo.yml" in {n for n, _ in sections["configs"]}, sections["configs"]
print(config.config_root())
print(hps_gym_agents.__file__)
"""


def _other_agents(tmp_path: Path) -> Path:
    """A stand-in for the other package named ``agents``."""
    pkg = tmp_path / "other" / "agents"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("OTHER = True\n")
    return pkg.parent


def _probe(pythonpath: list[Path], cwd: Path, code: str = PROBE) -> list[str]:
    env = {"PYTHONPATH": ":".join(str(p) for p in pythonpath), "PATH": "/usr/bin:/bin",
           "NUMBA_NUM_THREADS": "1"}
    run = subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stderr
    return run.stdout.strip().splitlines()


def _checkout_copy(dest: Path) -> Path:
    """The tracked and untracked-but-not-ignored files, as a fresh clone has them (a stale
    ``build/`` folder of an earlier build cannot leak into the wheel)."""
    files = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z", "--cached", "--others",
                            "--exclude-standard"], capture_output=True, check=False)
    if files.returncode != 0:
        pytest.skip(f"not a git checkout: {files.stderr.decode().strip()[-200:]}")
    for rel in filter(None, files.stdout.decode().split("\0")):
        src = ROOT / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    return dest


def test_no_module_of_the_folder_imports_it_as_agents() -> None:
    """Within ``agents/``, imports are relative (or ``hps_gym_agents``), never ``agents.``."""
    bad = []
    for path in sorted((ROOT / "agents").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level \
                else []
            bad += [f"{path.relative_to(ROOT)}:{node.lineno}: {name}" for name in names
                    if name == "agents" or name.startswith("agents.")]
    assert not bad, bad


def test_the_checkout_imports_the_folder_as_agents(tmp_path) -> None:
    code = ("from agents import config, pretrained\n"
            "print(config.config_root())\n"
            "print(config.config_names())\n"
            "print(pretrained.PRETRAINED_DIR)\n")
    root, names, pretrained = _probe([ROOT], cwd=tmp_path, code=code)
    assert Path(root) == ROOT / "configs"
    assert names == str(sorted(p.stem for p in (ROOT / "configs").glob("*.yml")))
    assert Path(pretrained) == ROOT / "agents" / "pretrained"


def test_the_editable_install_gives_ours_beside_another_agents(tmp_path) -> None:
    spec = importlib.util.find_spec("hps_gym_agents")
    if spec is None or spec.origin is None:
        pytest.skip("hps-gym is not installed (no hps_gym_agents)")
    if Path(spec.origin) != ROOT / "agents" / "__init__.py":
        pytest.skip(f"hps_gym_agents is installed from {spec.origin}, not from this checkout")
    root, where = _probe([_other_agents(tmp_path)], cwd=tmp_path)[-2:]
    assert Path(where) == ROOT / "agents" / "__init__.py"
    assert Path(root) == ROOT / "configs"


def test_a_built_wheel_gives_ours_beside_another_agents(tmp_path) -> None:
    src = _checkout_copy(tmp_path / "src")
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps",
                            "--no-build-isolation", "-w", str(tmp_path / "dist"), str(src)],
                           capture_output=True, text=True)
    if build.returncode != 0 and "No module named" in build.stderr:
        pytest.skip(f"cannot build a wheel here: {build.stderr.strip()[-200:]}")
    assert build.returncode == 0, build.stderr
    (wheel,) = (tmp_path / "dist").glob("hps_gym-*.whl")
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        zf.extractall(site)
    record = next(n for n in names if n.endswith(".dist-info/RECORD"))
    recorded = [line.split(",")[0] for line in (site / record).read_text().splitlines()]
    tops = {n.split("/")[0] for n in recorded if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"hps_gym", "hps_gym_agents"}, tops
    assert not [n for n in names if n.startswith("agents/")]
    assert "hps_gym_agents/pretrained/td3/policy.npz" in names
    for top, installed in (("hps_gym", "hps_gym"), ("agents", "hps_gym_agents")):
        for init in (ROOT / top).rglob("__init__.py"):  # every package folder
            rel = init.relative_to(ROOT / top).as_posix()
            assert f"{installed}/{rel}" in names, rel
    assert "hps_gym_agents/configs/ppo.yml" in names
    assert "hps_gym_agents/configs/zoo/ppo.yml" in names
    assert "hps_gym/data/classical_gains.yaml" in names
    assert "hps_gym/data/classical_gains_field.yaml" in names
    for name in ("ceiling.csv", "ceiling_schedules.csv", "ceiling_meta.json"):
        assert f"hps_gym/data/optimal/{name}" in names
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    assert "hps_gym_agents.catalog:entries" in (site / entry_points).read_text()
    root, where = _probe([_other_agents(tmp_path), site], cwd=tmp_path)[-2:]
    assert Path(where) == site / "hps_gym_agents" / "__init__.py"
    assert Path(root) == site / "hps_gym_agents" / "configs"
