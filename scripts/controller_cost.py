"""What each kind of controller needs at run time and its compute per control step
(``hps_gym.optimal.study.cost``; needs the optimal and agents extras).

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/controller_cost.py
"""

import sys

from hps_gym.optimal.study.cost import measure, table

if __name__ == "__main__":
    print("\n".join(table(measure())))
    sys.exit(0)
