"""The half-truck's bounce and pitch over a bump met by both axles (docs/environment.md).

Usage:
    python scripts/half_truck_bump_figure.py [--out docs/half-truck/bump_response.png]

The data and the figure are ``hps_gym.half_truck.figures``.
"""

from __future__ import annotations

import sys

from hps_gym.half_truck.figures import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
