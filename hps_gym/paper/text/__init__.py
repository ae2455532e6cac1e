"""The report's prose: sections filled from the computed numbers, claims chosen by the data.

:func:`render` joins the sections of the Markdown report, one module each:

* :mod:`~hps_gym.paper.text.summary` - title, provenance and summary;
* :mod:`~hps_gym.paper.text.protocol` - 1. what is simulated, 2. definitions;
* :mod:`~hps_gym.paper.text.results` - 3. the reported numbers, 4. the qualitative
  claims, 5. the figures;
* :mod:`~hps_gym.paper.text.bump` - 6. the half-sine bump and Table I;
* :mod:`~hps_gym.paper.text.gaps` - 7. where the numbers cannot be matched, and why;
* :mod:`~hps_gym.paper.text.calibration` - 8. the calibration and the recommendation;
* :mod:`~hps_gym.paper.text.phrases` - phrases several sections use.
"""

from __future__ import annotations

from hps_gym.paper.reproduction import Reproduction
from hps_gym.paper.text.bump import bump_section
from hps_gym.paper.text.calibration import ORIFICE_RANGE_MM, calibration_section
from hps_gym.paper.text.gaps import gaps_section
from hps_gym.paper.text.protocol import definitions, setup
from hps_gym.paper.text.results import claims_section, figures_section, table_section
from hps_gym.paper.text.summary import header, summary

__all__ = ["ORIFICE_RANGE_MM", "render"]


def render(rep: Reproduction) -> str:
    """The Markdown report of a :class:`Reproduction`."""
    parts = [header(rep), summary(rep), setup(rep), definitions(), table_section(rep),
             claims_section(rep), figures_section(rep), bump_section(rep),
             gaps_section(rep), calibration_section(rep)]
    return "\n\n".join(p for p in parts if p) + "\n"
