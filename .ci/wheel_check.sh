#!/usr/bin/env bash
# Wheel check: build a wheel of the working tree, install it (not editable, pinned by
# constraints.txt) into a fresh virtual environment outside the clone, and from a folder
# outside the clone check that the package data is there and the quick scenario runs:
#   - the tuned classical gains load, equal to the repository's file, from site-packages;
#   - the committed ceiling results load from site-packages, equal to the repository's file;
#   - a training config and a search space load by name, equal to the repository's files;
#   - the shipped agent loads; `hps-gym evaluate --quick` runs every controller and the agent;
#   - `hps-gym train --config td3` (by name) trains a few hundred steps;
#   - beside another package named `agents` (a stand-in put into the venv before the wheel):
#     that package is left as it was, and the wheel's RECORD holds no `agents/` path.
#
#   .ci/wheel_check.sh            # about 2-3 minutes (torch comes from the pinned wheel)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/hps-gym-wheel.XXXXXX")"
trap 'rm -rf "$work"' EXIT
log() { echo "wheel_check: $*" >&2; }
quiet() {  # run a command; show its output (less pip's index warnings) only when it fails
  if ! "$@" >"$work/out.log" 2>&1; then
    grep -v '^WARNING: Location' "$work/out.log" >&2
    log "failed: $*"
    return 1
  fi
}

# The tracked and untracked-but-not-ignored files, as a fresh clone would have them (no
# stale build/ folder can leak into the wheel).
mkdir "$work/src"
git -C "$repo" ls-files -z --cached --others --exclude-standard \
  | tar -C "$repo" --null --ignore-failed-read -T - -cf - 2>/dev/null | tar -xf - -C "$work/src"
log "building the wheel"
python3 -m venv "$work/venv"
quiet "$work/venv/bin/pip" wheel -q --no-deps -w "$work/dist" "$work/src"
wheel="$(ls "$work"/dist/hps_gym-*.whl)"
# Another distribution's top-level `agents` (the name of the OpenAI Agents SDK), installed
# first: installing hps-gym must leave it alone.
site="$("$work/venv/bin/python" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")"
mkdir "$site/agents"
echo 'MARKER = "someone else"' >"$site/agents/__init__.py"
log "installing $(basename "$wheel") into $work/venv (beside another agents package)"
quiet "$work/venv/bin/pip" install -q -c "$repo/constraints.txt" "${wheel}[agents,plots]"
rm -rf "$work/src"

cd "$work"
export NUMBA_NUM_THREADS="${NUMBA_NUM_THREADS:-1}"
"$work/venv/bin/python" - "$repo" "$wheel" <<'PY'
import sys
import zipfile
from importlib import metadata
from pathlib import Path

repo, wheel = Path(sys.argv[1]).resolve(), Path(sys.argv[2])
import agents
import hps_gym
import hps_gym_agents
from hps_gym import controllers
from hps_gym_agents.config import config_names, load_config
from hps_gym_agents.pretrained import available
from hps_gym_agents.tune import load_search

assert getattr(agents, "MARKER", None) == "someone else", f"agents overwritten: {agents.__file__}"
with zipfile.ZipFile(wheel) as zf:
    record = next(n for n in zf.namelist() if n.endswith(".dist-info/RECORD"))
    paths = [line.split(",")[0] for line in zf.read(record).decode().splitlines() if line]
assert not [p for p in paths if p.split("/")[0] == "agents"], "the wheel's RECORD has agents/"
installed = [p.as_posix() for p in metadata.distribution("hps-gym").files or []]
assert installed and not [p for p in installed if p.split("/")[0] == "agents"], installed
tops = sorted({p.split("/")[0] for p in paths} - {record.split("/")[0]})
print(f"wheel_check: another agents package kept ({agents.__file__}); the wheel's top-level "
      f"packages: {tops}", file=sys.stderr)
for module in (hps_gym, hps_gym_agents):
    where = Path(module.__file__).resolve()
    assert repo not in where.parents, f"{module.__name__} imported from the clone: {where}"
gains_file = Path(str(controllers.GAINS_PATH)).resolve()
assert repo not in gains_file.parents and gains_file.is_file(), gains_file
assert controllers.load_gains() == controllers.load_gains(
    repo / "hps_gym" / "data" / "classical_gains.yaml"), "installed gains differ from the repo's"
assert controllers.Hybrid(None).alpha == controllers.load_gains()["hybrid"]["alpha"]
from hps_gym.analysis import ceiling
ceiling_csv = Path(str(ceiling.DATA / ceiling.CSV_NAME)).resolve()
assert repo not in ceiling_csv.parents and ceiling_csv.is_file(), ceiling_csv
assert ceiling_csv.read_text() == (repo / "hps_gym/data/optimal/ceiling.csv").read_text()
assert ceiling.load().meta.get("code_version"), "ceiling_meta.json missing from the wheel"
assert config_names() == sorted(p.stem for p in (repo / "configs").glob("*.yml")), config_names()
for name in config_names():
    assert load_config(name) == load_config(repo / "configs" / f"{name}.yml"), name
spec = load_search("ppo")
assert repo not in spec.path.resolve().parents, spec.path
assert available(), "no shipped agent in the wheel"
print(f"wheel_check: package data ok (gains {gains_file}, configs {config_names()}, "
      f"agents {available()})", file=sys.stderr)
PY
log "hps-gym evaluate --quick"
quiet "$work/venv/bin/hps-gym" evaluate --quick --no-plots --quiet --out "$work/report"
grep -q "Best fixed opening" "$work/report/evaluation.md" || { log "the best fixed opening is missing from the report"; exit 1; }
grep -q "## Against the ceiling" "$work/report/evaluation.md" || { log "the ceiling section is missing from the report"; exit 1; }
grep -q "| agent " "$work/report/evaluation.md" || { log "the shipped agent is missing from the report"; exit 1; }
log "hps-gym train --config td3 (by name)"
quiet "$work/venv/bin/hps-gym" train --config td3 --seed 0 --total-timesteps 300 --no-progress \
  --set n_envs=2 --set benchmark_env=false --set eval.freq=0 --set hyperparameters.learning_starts=100 \
  --set hyperparameters.batch_size=32 --out "$work/run"
test -f "$work/run/config.yml"
log "ok"
