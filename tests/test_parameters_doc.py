"""Numbers that docs/parameters.md states, computed from the presets."""

from __future__ import annotations

import math
import re
from pathlib import Path

from hps_gym import params

DOC = Path(__file__).resolve().parents[1] / "docs" / "parameters.md"


def _damping_ratios(v: float = 0.3) -> tuple[float, float]:
    """(tangent, secant) rebound damping ratio of the front-full strut's passive orifice at
    deflection rate v [m/s], against 2 sqrt(k_gas m_b)."""
    car = params.preset("front", "full")
    s = car.strut
    critical = 2.0 * math.sqrt(s.gas_stiffness * car.sprung_mass)
    secant = s.damping_constant * v / s.orifice_area**2
    return 2.0 * secant / critical, secant / critical


def test_passive_orifice_damping_ratio_is_the_one_the_doc_states():
    tangent, secant = _damping_ratios()
    text = DOC.read_text()
    m = re.search(r"rebound damping ratio of ([0-9.]+) at 0\.3 m/s from the tangent", text)
    assert m and float(m[1]) == round(tangent, 2)
    m = re.search(r"the secant F / v gives half of it, ([0-9.]+)", text)
    assert m and float(m[1]) == round(secant, 2)
    assert "about 0.4" not in text
