"""Where methods fail: each case either converges to the right answer or stops with a clear
status, never a silent wrong number (issue 4; more cases to come)."""

import numpy as np
import pytest

from lem import run_scene

BASE = ["lattice.nx=30", "lattice.ny=30", "loading.steps=2", "loading.max_strain=0.002",
        "element.threshold=.inf", "solver.max_iter=3000"]


def test_rigidity_percolation_linear_is_robust_and_cg_never_silently_wrong(scene):
    """Removing beta of the elements of the central-force triangular lattice destroys its
    rigidity near beta = 1/3 (effective medium; ~0.34 numerically): E -> 0 and floppy modes
    everywhere. The linear solve converges through it; NCG, slow on floppy modes, either agrees
    or says it did not converge."""
    E = {}
    for beta in (0.3, 0.34, 0.4):
        lin = run_scene(scene(*BASE, f"lattice.beta={beta}", "solver.method=linear"))
        assert lin.attrs["converged"] == 1
        E[beta] = float(lin.young_modulus)
        cg = run_scene(scene(*BASE, f"lattice.beta={beta}", "solver.method=cg"))
        if cg.attrs["converged"]:
            assert float(cg.young_modulus) == pytest.approx(E[beta], rel=1e-2, abs=1e-6)
        else:
            assert "not converged" in cg.attrs["status"]
            assert np.isnan(float(cg.young_modulus))
    assert E[0.3] > 10 * E[0.34] > 0
    assert abs(E[0.4]) < 1e-8  # no rigid path from grip to grip


def test_unbreakable_event_run_is_the_elastic_answer(scene):
    ev = run_scene(scene(*BASE, "lattice.alpha=0.3", "solver.method=event"))
    lin = run_scene(scene(*BASE, "lattice.alpha=0.3", "solver.method=linear"))
    assert ev.attrs["converged"] == 1
    assert float(ev.young_modulus) == pytest.approx(float(lin.young_modulus), rel=1e-9)
    assert float(ev.failure_strain) == pytest.approx(0.002)
