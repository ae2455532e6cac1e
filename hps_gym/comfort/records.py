"""Validation of the signal records the comfort and road-holding metrics take."""

from __future__ import annotations

import numpy as np


def as_array(x: object, name: str, ndim: int | None = 1, min_size: int = 1) -> np.ndarray:
    """``x`` as a float64 array of finite values, checked for shape and size.

    Args:
        x: The record (anything ``numpy.asarray`` takes).
        name: Its name in the error messages (``"acc"``).
        ndim: Required number of dimensions; None accepts any number >= 1.
        min_size: Least number of samples.

    Returns:
        The record as a float64 array.

    Raises:
        ValueError: Not real numbers, wrong number of dimensions, too few samples
            or a non-finite value (the message names ``name``).
    """
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of real numbers") from exc
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-D; got shape {arr.shape}")
    if ndim is None and arr.ndim == 0:
        raise ValueError(f"{name} must be an array with at least one dimension")
    if arr.size < min_size:
        raise ValueError(f"{name} must have at least {min_size} sample(s); got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values (nan or inf)")
    return arr
