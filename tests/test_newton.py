"""Newton's method on the geometrically exact energy (lem.solve.equilibrium.solve_newton): the
same equilibria as NCG where both converge, quadratic convergence near a minimum, the fallback
when NCG stalls, and the compressed, cracking granular sample that stalls NCG."""

from pathlib import Path

import numpy as np
import pytest

from lem import load_scene, run_scene
from lem.drive.auto import choose_method

ROOT = Path(__file__).resolve().parents[1]
ELASTIC = ["lattice.nx=12", "lattice.ny=12", "lattice.alpha=0.3", "element.threshold=.inf",
           "loading.steps=2", "loading.max_strain=0.05", "solver.tol=1e-10"]


def test_newton_finds_ncgs_equilibrium_quadratically(scene):
    """At 5 % strain the exact energy is far from quadratic; Newton and NCG reach the same
    state, and Newton needs a handful of iterations per step (quadratic convergence), where
    NCG needs more."""
    newton = run_scene(scene(*ELASTIC, "solver.method=newton"))
    cg = run_scene(scene(*ELASTIC, "solver.method=cg"))
    assert newton.attrs["converged"] == 1 and cg.attrs["converged"] == 1
    assert float(newton.stress[-1]) == pytest.approx(float(cg.stress[-1]), rel=1e-8)
    assert np.allclose(newton.uy.values, cg.uy.values, atol=1e-8)
    assert newton.iterations.values[1:].max() <= 6
    assert newton.iterations.values[1:].sum() < cg.iterations.values[1:].sum()


def test_ncg_that_stalls_hands_over_to_newton_and_says_so(scene):
    column = ["lattice.nx=6", "lattice.ny=30", "loading.mode=compression",
              "loading.grips=clamped", "element.threshold=.inf", "loading.steps=3",
              "loading.max_strain=0.01", "solver.tol=1e-10"]
    stalled = run_scene(scene(*column, "solver.method=cg", "solver.max_iter=3"))
    assert stalled.attrs["converged"] == 1
    assert "Newton took over after NCG stalled (no convergence in 3 iterations" in \
        stalled.attrs["notes"]
    newton = run_scene(scene(*column, "solver.method=newton"))
    assert float(stalled.stress[-1]) == pytest.approx(float(newton.stress[-1]), rel=1e-8)


def test_auto_takes_newton_in_compression(scene):
    method, reason = choose_method(scene("loading.mode=compression"))
    assert method == "newton" and "NCG stalls" in reason


@pytest.mark.slow
def test_the_compressed_granular_sample_converges_every_step():
    """benchmarks/granular_compression.yaml: with NCG (auto's choice before) it stopped "not
    converged at step 19, cycle 7" after 20000 iterations; Newton converges every step and
    follows it to failure (docs/solvers.md)."""
    ds = run_scene(load_scene(ROOT / "benchmarks" / "granular_compression.yaml"))
    assert ds.attrs["solver_method"] == "newton"
    assert ds.attrs["converged"] == 1 and bool(ds.converged.all())
    assert ds.attrs["status"].startswith("sample failed")
    # the numbers of docs/solvers.md: sigma_Y -0.00304, 574 breaks, 1086 Newton iterations
    assert float(ds.failure_stress) == pytest.approx(-0.00304, rel=2e-3)
    assert int(ds.n_broken[-1]) == pytest.approx(574, rel=0.1)
    assert int(ds.iterations.sum()) == pytest.approx(1086, rel=0.1)
