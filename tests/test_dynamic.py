"""Damped explicit dynamics (solver.method: dynamic, FIRE) against CG, and its stability limit."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from lem import run_scene, simulate
from lem.drive.sample import build_sample
from lem.solve.dynamic import critical_time_step

BASE = ["lattice.nx=24", "lattice.ny=20", "lattice.alpha=0.3", "element.threshold=.inf",
        "loading.steps=2", "loading.max_strain=0.002", "solver.tol=1.0e-7"]


def test_dynamics_comes_to_rest_at_the_cg_minimum(scene):
    cg = simulate(scene(*BASE, "solver.method=cg", "solver.tol=1.0e-10"))
    dyn = simulate(scene(*BASE, "solver.method=dynamic"))
    assert all(dyn.history.converged)
    scale = np.abs(cg.u_final).max()
    assert np.abs(dyn.u_final - cg.u_final).max() < 1e-4 * scale
    assert dyn.history.stress[-1] == pytest.approx(cg.history.stress[-1], rel=1e-5)


def test_critical_step_bound_is_safe_and_not_far_off(scene):
    model, grips = build_sample(scene(*BASE), linear=True)
    free_index = grips.constraints.free_index
    K, _ = model.stiffness_matrix(free_index, grips.constraints.template)
    lam_max = spla.eigsh(K, k=1, which="LA", return_eigenvectors=False)[0]
    exact = 2 / np.sqrt(lam_max)
    bound = critical_time_step(K)
    assert 0.5 * exact < bound <= exact


def test_time_step_beyond_the_limit_stops_with_a_clear_status(scene):
    """Far beyond the critical step the integration blows up; it must say so, never settle
    silently in a folded lattice (a stationary point of eq. 15 with a wrong stress)."""
    ds = run_scene(scene(*BASE, "solver.method=dynamic", "solver.time_step=20"))
    assert ds.attrs["converged"] == 0 and "diverged" in ds.attrs["status"]
    assert np.isnan(float(ds.young_modulus))
    # a few times the (conservative) bound: FIRE's step halving recovers, and the answer is right
    ok = run_scene(scene(*BASE, "solver.method=dynamic", "solver.time_step=3"))
    ref = run_scene(scene(*BASE, "solver.method=cg"))
    assert ok.attrs["converged"] == 1
    assert float(ok.young_modulus) == pytest.approx(float(ref.young_modulus), rel=1e-5)
