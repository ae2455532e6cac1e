"""Step time of the shipped agents, exported and compiled, beside CartPole-v1
(``agents.step_cost``).

    python scripts/policy_step_cost.py --out docs/agents/distill/policy_step.json
"""

import sys

from agents.step_cost import main

if __name__ == "__main__":
    sys.exit(main())
