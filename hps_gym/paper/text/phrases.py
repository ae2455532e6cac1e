"""Phrases the report's sections share: image links and the paper's front / rear values."""

from __future__ import annotations

from hps_gym.paper import findings
from hps_gym.paper.cases import AXLES


def img(name: str, alt: str) -> str:
    """Markdown image link to the file ``name`` with alternative text ``alt``."""
    return f"![{alt}]({name})"


def paper_pair(key: str, form: str = "{:.0f}") -> str:
    """The paper's front / rear values of a target key template (``"elastic_ratio/{}/4"``)."""
    return " / ".join(form.format(findings.paper_value(key.format(a))) for a in AXLES)
