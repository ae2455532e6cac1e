"""A run's small records: the copy of its record files, and the commit it ran from, read
from the checkout's ``.git`` files without a ``git`` process."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from agents.records import copy_records, git_commit

needs_git = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")


def _git(cwd, *args):
    return subprocess.run(["git", "-C", str(cwd), *args], check=True, capture_output=True,
                          text=True).stdout.strip()


@pytest.fixture
def repo(tmp_path):
    root = tmp_path / "repo"
    root.mkdir()
    _git(root, "init", "-q", "-b", "main")
    for i in range(2):
        (root / "f.txt").write_text(str(i))
        _git(root, "add", "f.txt")
        _git(root, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", f"c{i}")
    (root / "sub" / "deeper").mkdir(parents=True)
    return root


@needs_git
def test_git_commit_reads_the_branch_loose_packed_and_detached(repo):
    head = _git(repo, "rev-parse", "HEAD")
    assert git_commit(repo / "sub" / "deeper") == head
    _git(repo, "pack-refs", "--all")
    assert not (repo / ".git" / "refs" / "heads" / "main").exists()
    assert git_commit(repo) == head
    first = _git(repo, "rev-parse", "HEAD~1")
    _git(repo, "checkout", "-q", "--detach", first)
    assert git_commit(repo) == first


@needs_git
def test_git_commit_follows_a_worktree(repo, tmp_path):
    first = _git(repo, "rev-parse", "HEAD~1")
    _git(repo, "worktree", "add", "-q", "-b", "side", str(tmp_path / "wt"), first)
    assert git_commit(tmp_path / "wt") == first
    assert git_commit(repo) == _git(repo, "rev-parse", "HEAD")


def test_git_commit_outside_a_checkout_is_none(tmp_path):
    if any((d / ".git").exists() for d in (tmp_path, *tmp_path.parents)):
        pytest.skip("the temporary folder is inside a git checkout")
    assert git_commit(tmp_path) is None


def test_copy_records_copies_what_exists_and_refuses_an_empty_run(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yml").write_text("a: 1\n")
    (run / "model.zip").write_bytes(b"big")
    written = copy_records(run, tmp_path / "rec")
    assert [p.name for p in written] == ["config.yml"]
    assert (tmp_path / "rec" / "config.yml").read_text() == "a: 1\n"
    assert not (tmp_path / "rec" / "model.zip").exists()
    with pytest.raises(FileNotFoundError, match="no run records"):
        copy_records(tmp_path / "rec" / "none", tmp_path / "x")
