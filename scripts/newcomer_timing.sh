#!/usr/bin/env bash
# What a newcomer waits for (README "Two commands"), on fresh clones of REPO in WORK with pip
# without a cache: the main command (install, then `hps-gym evaluate` on a cold numba cache)
# and the test command (install, then `pytest -n 2`). Writes OUT (a JSON record that
# tests/test_readme.py compares the README's table with) and prints it.
#   bash scripts/newcomer_timing.sh [REPO] [WORK] [OUT]
#   defaults: this checkout, /tmp/newcomer, docs/newcomer-timing.json of this checkout
#   STEPS="main tests" (default) or one of them: run only that part (the other keeps its
#   figures from OUT).
set -euo pipefail
REPO=$(realpath "${1:-$(dirname "$0")/..}")
WORK=${2:-/tmp/newcomer}
OUT=$(realpath -m "${3:-$REPO/docs/newcomer-timing.json}")
STEPS=${STEPS:-main tests}
mkdir -p "$WORK"
unset NUMBA_NUM_THREADS
stamp() { date +%s.%N; }
load() { cut -d' ' -f1 /proc/loadavg; }
quiet_pip() { grep -v "^WARNING: Location" || true; }
record() {  # record KEY VALUE: set one figure of OUT
    python3 - "$OUT" "$1" "$2" <<'EOF'
import json, sys
from pathlib import Path
path, key, value = Path(sys.argv[1]), sys.argv[2], sys.argv[3]
data = json.loads(path.read_text()) if path.is_file() else {}
try:
    data[key] = round(float(value), 1)
except ValueError:
    data[key] = value
path.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
EOF
}
record date "$(date -u +%Y-%m-%d)"
record cores "$(nproc)"
if [[ " $STEPS " == *" main "* ]]; then
    rm -rf "$WORK/main" && git clone -q "$REPO" "$WORK/main" && cd "$WORK/main"
    record main_load_before "$(load)"
    t0=$(stamp)
    python3 -m venv .venv && .venv/bin/pip install -q --no-cache-dir -c constraints.txt -e ".[plots,agents]" 2>&1 | quiet_pip
    t1=$(stamp)
    /usr/bin/time -f "%U %S" -o eval.cpu .venv/bin/hps-gym evaluate > eval.log 2> eval.err || { tail eval.err; exit 1; }
    t2=$(stamp)
    record main_install_s "$(echo "$t1 - $t0" | bc)"
    record main_evaluate_s "$(echo "$t2 - $t1" | bc)"
    record main_evaluate_cpu_s "$(awk '{print $1 + $2}' eval.cpu)"
    record main_load_after "$(load)"
fi
if [[ " $STEPS " == *" tests "* ]]; then
    rm -rf "$WORK/tests" && git clone -q "$REPO" "$WORK/tests" && cd "$WORK/tests"
    record tests_load_before "$(load)"
    t3=$(stamp)
    python3 -m venv .venv && .venv/bin/pip install -q --no-cache-dir -c constraints.txt -e ".[dev,plots,agents,zoo,video,optimal,sbx]" 2>&1 | quiet_pip
    t4=$(stamp)
    # the test that compares the README with this record cannot check the run that writes it
    .venv/bin/python -m pytest -n 2 -q -p no:cacheprovider \
        --deselect tests/test_readme.py::test_readme_times_are_the_measured_ones \
        > pytest.log 2>&1 || { tail pytest.log; exit 1; }
    t5=$(stamp)
    record tests_install_s "$(echo "$t4 - $t3" | bc)"
    record tests_pytest_s "$(echo "$t5 - $t4" | bc)"
    record tests_passed "$(grep -oE '[0-9]+ passed' pytest.log | tail -1 | cut -d' ' -f1)"
    record tests_load_after "$(load)"
fi
cat "$OUT"
