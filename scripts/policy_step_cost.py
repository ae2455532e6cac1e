"""Step time of the shipped agents, exported and compiled, beside CartPole-v1
(``agents.step_cost``).

    python scripts/policy_step_cost.py --out docs/agents/distill/policy_step.json
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.step_cost import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
