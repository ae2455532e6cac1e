"""Compiled NLPs (hps_gym.optimal.codegen): same solution as the virtual machine, cached."""

from __future__ import annotations

import importlib.util
import warnings

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(importlib.util.find_spec("casadi") is None,
                                reason="CasADi is not installed (the optional extra)")


def _nlp():
    import casadi as ca

    x = ca.MX.sym("x", 2)
    p = ca.MX.sym("p")
    f = (1 - x[0]) ** 2 + p * (x[1] - x[0] ** 2) ** 2
    return ca, {"x": x, "p": p, "f": f, "g": x[0] + x[1]}


def _solve(solver):
    sol = solver(x0=[-1.0, 1.0], p=100.0, lbg=-10.0, ubg=10.0)
    return np.asarray(sol["x"]).ravel()


OPTS = {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes"}


def test_a_compiled_solver_solves_as_the_virtual_machine_and_is_cached(tmp_path, monkeypatch):
    from hps_gym.optimal import codegen

    if codegen.compiler() is None:
        pytest.skip("no C compiler on this machine")
    monkeypatch.setenv("HPS_GYM_CACHE_DIR", str(tmp_path))
    ca, nlp = _nlp()
    vm = ca.nlpsol("vm", "ipopt", nlp, OPTS)
    first = codegen.compiled_nlpsol(ca, "rosen", nlp, OPTS)
    libs = sorted((tmp_path / "casadi").glob("rosen-*.so"))
    assert len(libs) == 1 and codegen.cache_dir() == tmp_path / "casadi"
    stamp = libs[0].stat().st_mtime_ns
    again = codegen.compiled_nlpsol(ca, "rosen", nlp, OPTS)  # from the cache: not rebuilt
    assert libs[0].stat().st_mtime_ns == stamp
    np.testing.assert_allclose(_solve(first), _solve(vm), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(_solve(again), _solve(first))
    assert not list((tmp_path / "casadi").glob(".*"))  # no temporary file left behind


def test_without_a_compiler_it_warns_and_uses_the_virtual_machine(tmp_path, monkeypatch):
    from hps_gym.optimal import codegen

    monkeypatch.setenv("HPS_GYM_NO_CODEGEN", "1")
    monkeypatch.setenv("HPS_GYM_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(codegen, "_WARNED", set())
    ca, nlp = _nlp()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        solver = codegen.compiled_nlpsol(ca, "rosen", nlp, OPTS)
    assert any("virtual machine" in str(w.message) for w in caught)
    np.testing.assert_allclose(_solve(solver), [1.0, 1.0], atol=1e-6)
    assert not (tmp_path / "casadi").exists()
