"""A training run's small records: what a clone needs to rerun the pick, no checkpoint.

A run folder holds large files (models, replay buffers, checkpoints) and small ones.
:data:`RECORD_FILES` are the small ones: the resolved config, the command, the seed,
the versions, the validation history (``curves.csv``: every validation's objective
against steps, wall time and gradient updates) and the summary (``summary.yml``: the
best validation score, the one a selection rule picks by). :func:`copy_records` copies
them into a folder that is committed (``hps-gym train --records DIR``), so that the
pick of any shipped agent can be recomputed from the repository.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

__all__ = ["RECORD_FILES", "copy_records", "git_commit"]

RECORD_FILES: tuple[str, ...] = ("config.yml", "command.txt", "seed.txt", "versions.yml",
                                 "curves.csv", "summary.yml")
"""The files of a run folder that :func:`copy_records` copies (each a few kB)."""


def copy_records(run_dir: str | Path, dest: str | Path,
                 names: Iterable[str] = RECORD_FILES) -> list[Path]:
    """Copy a run's record files that exist into ``dest`` (created), atomically each.

    Returns:
        The files written.

    Raises:
        FileNotFoundError: ``run_dir`` has none of the record files.
    """
    from hps_gym.files import write_atomic

    src, out = Path(run_dir), Path(dest)
    found = [n for n in names if (src / n).is_file()]
    if not found:
        raise FileNotFoundError(f"{src}: no run records ({', '.join(names)})")
    written = []
    for n in found:
        write_atomic(out / n, (src / n).read_bytes())
        written.append(out / n)
    return written


def git_commit(path: str | Path) -> str | None:
    """The commit checked out in the git work tree that holds ``path``, read from its
    ``.git`` files (HEAD, the branch's ref or ``packed-refs``; a worktree's ``.git`` file
    leads to its folder), or None outside a work tree.

    It starts no ``git`` process: a training process runs torch's threads, and a child
    forked from it can hang before it runs ``git``, with its parent waiting on it.
    """
    here = Path(path).resolve()
    top = next((d for d in (here, *here.parents) if (d / ".git").exists()), None)
    if top is None:
        return None
    git = top / ".git"
    try:
        if git.is_file():  # a worktree: "gitdir: <its folder>"
            git = (top / git.read_text().split(":", 1)[1].strip()).resolve()
        common = git
        if (git / "commondir").is_file():
            common = (git / (git / "commondir").read_text().strip()).resolve()
        head = (git / "HEAD").read_text().strip()
        if not head.startswith("ref:"):
            return head or None
        ref = head.split(":", 1)[1].strip()
        for base in (git, common):
            if (base / ref).is_file():
                return (base / ref).read_text().strip() or None
        packed = common / "packed-refs"
        if packed.is_file():
            for line in packed.read_text().splitlines():
                parts = line.split()
                if len(parts) == 2 and parts[1] == ref:
                    return parts[0]
    except (OSError, IndexError):
        return None
    return None
