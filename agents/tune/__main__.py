"""``python -m hps_gym_agents.tune`` (``agents.tune`` in a checkout): ``hps-gym tune``."""

import sys

from .cli import main

sys.exit(main())
