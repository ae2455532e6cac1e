"""The README's commands and CI stay in step."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _ci_command() -> str:
    lines = (ROOT / ".ci" / "run").read_text().splitlines()
    marker = next(i for i, line in enumerate(lines) if "test command, verbatim" in line)
    return lines[marker + 1].strip()


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    assert _ci_command() in readme


def test_readme_install_uses_the_constraints_file():
    readme = (ROOT / "README.md").read_text()
    assert "-c constraints.txt" in readme
    pins = dict(line.split("==", 1) for line in (ROOT / "constraints.txt").read_text()
                .splitlines() if "==" in line)
    assert "torch" in pins  # an unpinned torch resolves to a multi-GB CUDA build
    assert f"torch {pins['torch']}" in readme  # the README names the pinned version


def test_ci_installs_the_optimal_extra():
    assert "optimal" in _ci_command().split('-e "')[1].split('"')[0]


TIMING = ROOT / "docs" / "newcomer-timing.json"


def timing_sentences(t: dict) -> tuple[str, str]:
    """The README's two timing sentences, from ``scripts/newcomer_timing.sh``'s record."""
    where = (f"fresh clone on a {t['cores']:.0f}-core machine, pip without a cache, "
             f"{t['date']}, `bash scripts/newcomer_timing.sh`")
    main = (f"Measured ({where}; load average {t['main_load_before']} at the start): "
            f"install {t['main_install_s']:.0f} s, then `hps-gym evaluate` "
            f"{t['main_evaluate_s']:.0f} s wall ({t['main_evaluate_cpu_s']:.0f} s CPU; the first "
            "run also compiles the numba kernels), "
            f"{(t['main_install_s'] + t['main_evaluate_s']) / 60:.0f} minutes in all.")
    tests = (f"Measured ({where}; load average {t['tests_load_before']} at the start): "
             f"install {t['tests_install_s']:.0f} s, then {t['tests_passed']:.0f} tests "
             f"in {t['tests_pytest_s']:.0f} s, "
             f"{(t['tests_install_s'] + t['tests_pytest_s']) / 60:.0f} minutes in all "
             "(without the PostgreSQL tests, which `.ci/run` adds).")
    return main, tests


def test_readme_times_are_the_measured_ones():
    import json

    readme = (ROOT / "README.md").read_text()
    for sentence in timing_sentences(json.loads(TIMING.read_text())):
        assert sentence in readme, sentence


def test_the_readme_states_no_stale_returns():
    readme = (ROOT / "README.md").read_text()
    for stale in ("-1265", "-1214", "-15391", "-791"):
        assert stale not in readme, stale
