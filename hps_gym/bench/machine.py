"""Facts about the machine and the packages a benchmark figure was measured with."""

from __future__ import annotations

import datetime as _dt
import os
import platform
from pathlib import Path

import numpy as np

__all__ = ["cpu_name", "load_1min", "loadavg", "machine_meta", "versions"]


def loadavg() -> str:
    """The 1, 5 and 15 minute load averages, e.g. ``"0.72 1.06 1.01"`` (``"n/a"`` if unknown)."""
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover - not on Linux
        return "n/a"


def load_1min() -> float | None:
    """The 1-minute load average, rounded to 0.01 (None if unknown)."""
    try:
        return round(os.getloadavg()[0], 2)
    except OSError:  # pragma: no cover - not on Linux
        return None


def cpu_name() -> str:
    """The CPU's model name from ``/proc/cpuinfo``, else what :mod:`platform` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:  # pragma: no cover
        pass
    return platform.processor() or "unknown"


def versions() -> str:
    """Python, numpy, numba (threading layer and threads), scipy and gymnasium versions.

    numba's threading layer is named only once a parallel kernel has run in this
    process (``"not initialised"`` before).
    """
    import gymnasium
    import numba
    import scipy

    try:
        layer = numba.threading_layer()
    except ValueError:
        layer = "not initialised"
    return (f"Python {platform.python_version()}, numpy {np.__version__}, numba "
            f"{numba.__version__} (threading layer {layer}, {numba.get_num_threads()} threads), "
            f"scipy {scipy.__version__}, gymnasium {gymnasium.__version__}")


def machine_meta() -> dict[str, object]:
    """Today's date, the CPU, the core count and the load average before a measurement.

    Returns:
        ``{"date", "cpu", "cores", "load_before"}``, the header facts of a benchmark doc.
    """
    return {"date": _dt.date.today().isoformat(), "cpu": cpu_name(), "cores": os.cpu_count(),
            "load_before": loadavg()}
