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
