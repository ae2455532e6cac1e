"""Markdown pieces of the benchmark documents: tables and the marked training section.

``docs/benchmarks.md`` holds the env figures and, between :data:`TRAIN_BEGIN` and
:data:`TRAIN_END`, the training throughput; each measurement rewrites its own part
and keeps the other (:func:`splice_training`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = ["TRAIN_BEGIN", "TRAIN_END", "keep_training", "row", "splice_training", "table",
           "training_block"]

TRAIN_BEGIN = "<!-- begin: training throughput (python scripts/benchmark.py --training) -->"
"""First line of the training section of docs/benchmarks.md."""
TRAIN_END = "<!-- end: training throughput -->"
"""Last line of the training section of docs/benchmarks.md."""


def row(cells: Iterable[object]) -> str:
    """One Markdown table row: ``| a | b |`` (an empty cell is ``| |``)."""
    return "|" + "".join(f" {c} |" if str(c) else " |" for c in cells)


def table(header: Sequence[object], body: Iterable[Sequence[object]]) -> list[str]:
    """The lines of a Markdown table: the header, the ``|---|`` rule, one line per row.

    Args:
        header: Column titles.
        body: Rows of cells, already formatted (``str()`` is applied).

    Returns:
        The table's lines, without a blank line around them.
    """
    return [row(header), "|" + "---|" * len(header), *(row(r) for r in body)]


def training_block(text: str) -> str | None:
    """The marked training section of a document (markers included), or None."""
    i, j = text.find(TRAIN_BEGIN), text.find(TRAIN_END)
    if i < 0 or j < i:
        return None
    return text[i:j + len(TRAIN_END)]


def splice_training(text: str, section: str) -> str:
    """``text`` with its training section replaced by ``section`` (appended if absent)."""
    old = training_block(text)
    if old is not None:
        return text.replace(old, section, 1)
    return (text.rstrip("\n") + "\n\n" if text.strip() else "") + section + "\n"


def keep_training(text: str, old: str | None) -> str:
    """``text`` with the training section of the document ``old`` carried over.

    Args:
        text: A new document without a training section.
        old: The document it replaces (None: there is none).

    Returns:
        ``text`` itself when ``old`` has no training section.
    """
    kept = None if old is None else training_block(old)
    return text if kept is None else splice_training(text, kept)
