"""docs/bring-your-own-agent.md: its Python example runs as written and prints the rows."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "bring-your-own-agent.md"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_the_python_api_example_runs_and_prints_the_agent_beside_the_yardsticks(capsys):
    example = next(b for b in _python_blocks() if "evaluate(" in b)
    scope: dict = {}
    exec(compile(example, str(DOC), "exec"), scope)
    printed = capsys.readouterr().out.split("\n")
    names = [line.split()[0] for line in printed if line.strip()]
    assert names[0] == "passive" and "agent:on_off" in names and "best_passive" in names
    passive = next(line for line in printed if line.split()[:1] == ["passive"])
    assert float(passive.split()[1]) == 0.0
    mine = next(r for r in scope["rows"]
                if r["controller"] == "agent:on_off" and r["family"] == "all")
    assert mine["plant"] == "paper" and mine["objective"] != 0.0


def test_the_training_env_example_makes_the_benchmark_env():
    example = next(b for b in _python_blocks() if "gym.make" in b)
    scope: dict = {}
    exec(compile(example, str(DOC), "exec"), scope)
    from hps_gym.analysis import benchmark_env_kwargs

    assert scope["env"].spec.kwargs["variants"] == benchmark_env_kwargs()["variants"]
