"""The semi-active ceiling and the MPC rows on the study's scenarios (same as ``hps-gym
ceiling``; needs the optimal extra). All logic and its documentation: ``hps_gym.optimal.study``.

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/optimal_ceiling.py --all --jobs 2
"""

import sys

from hps_gym.optimal.study import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:], prog="python scripts/optimal_ceiling.py"))
