"""Time to quality of training runs against the tuned laws' bar (all logic:
``agents.quality``, importable as ``hps_gym_agents.quality``).

    python scripts/time_to_quality.py --runs docs/agents/v3/runs/* --out docs/agents/v3
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.quality import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
