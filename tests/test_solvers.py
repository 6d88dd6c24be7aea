"""CG (geometrically exact) against the linear solve; convergence reporting; warm starts."""

import numpy as np
import pytest

from lem import measure, run_scene, simulate
from lem.drive.sample import build_sample


def one_step(scene, method, strain, *more):
    return simulate(scene("lattice.nx=24", "lattice.ny=20", "lattice.alpha=0.3",
                          "element.threshold=.inf", "loading.steps=1",
                          f"loading.max_strain={strain}", f"solver.method={method}",
                          "solver.tol=1.0e-10", *more))


def test_cg_and_linear_agree_at_small_strain_and_depart_linearly(scene):
    """The geometric nonlinearity of eq. 15 changes the stress by O(strain): relative gap
    shrinks tenfold for a tenfold smaller strain, and vanishes in the limit."""
    gaps = []
    for strain in (1e-2, 1e-3, 1e-4):
        cg = one_step(scene, "cg", strain)
        lin = one_step(scene, "linear", strain)
        s_cg, s_lin = cg.history.stress[-1], lin.history.stress[-1]
        gaps.append(abs(s_cg - s_lin) / abs(s_lin))
        du = np.abs(cg.u_final - lin.u_final).max() / np.abs(lin.u_final).max()
        assert du < 5 * strain
    gaps = np.array(gaps)
    assert gaps[-1] < 1e-4
    ratios = gaps[:-1] / gaps[1:]
    assert np.all((ratios > 7) & (ratios < 13))


def test_both_solutions_are_equilibria_of_their_energy(scene):
    for method in ("cg", "linear"):
        run = one_step(scene, method, 5e-3)
        assert all(run.history.converged)
        assert run.history.residual[-1] <= 1e-10
        fixed = run.grips.constraints.fixed.reshape(-1, 2)
        g = np.empty_like(run.u_final)  # the gradient of a model built afresh (nothing broke)
        build_sample(run.scene, run.linear)[0].energy_gradient(run.u_final, g)
        assert np.array_equal(g, run.gradient)
        scale = run.scene.element.stiffness * run.scene.lattice.spacing * 5e-3
        assert np.abs(g[~fixed]).max() <= 1e-10 * scale
        # equilibrium: the two grips carry equal and opposite loads
        a = run.grips.load_axis
        top = g[run.grips.loaded_grip, a].sum()
        bottom = g[run.grips.fixed_grip, a].sum()
        assert top == pytest.approx(-bottom, rel=1e-8)


@pytest.mark.parametrize("pre", ["stiffness", "none"])
def test_cg_preconditioned_or_plain_reach_the_same_minimum(scene, pre):
    ref = one_step(scene, "cg", 5e-3)
    run = one_step(scene, "cg", 5e-3, f"solver.preconditioner={pre}")
    assert np.allclose(run.u_final, ref.u_final, atol=1e-8)


def test_unconverged_solver_says_so_and_keeps_only_what_converged(scene):
    """Plain NCG on 3 iterations: the run stops, says so by name and in words, and keeps the
    numbers of the rows that converged before (partial_history names them), the last row's
    stress after its breaks NaN, not the solver's last iterate."""
    sc = scene("lattice.nx=30", "lattice.ny=30", "solver.method=cg",
               "solver.preconditioner=none", "solver.max_iter=3", "loading.steps=5")
    run = simulate(sc)
    assert not run.history.converged[-1] and not run.converged
    assert "not converged" in run.status and run.reason.name == "ITERATION_LIMIT"
    stop = int(np.argmin(run.history.converged))
    assert run.history.converged[:stop].all() and np.isnan(run.history.stress[stop])
    # steps 1 and 2 converged at once (the scaled elastic state), step 3 broke elements and
    # then stopped: its first equilibrium, the peak, stays
    m = measure(run)
    assert stop == 3 and np.isfinite(run.history.elastic_stress[stop])
    assert m.failure_stress == run.history.elastic_stress[stop] == np.max(
        run.history.elastic_stress)
    assert m.young_modulus == pytest.approx(run.history.elastic_stress[1] / 0.004, rel=1e-12)
    ds = run_scene(sc)
    assert ds.attrs["converged"] == 0 and int(ds.converged[-1]) == 0
    assert ds.attrs["partial_history"].startswith(f"stopped at row {stop} (iteration_limit)")


def test_warm_start_makes_later_steps_cheap(scene):
    run = simulate(scene("lattice.nx=30", "lattice.ny=30", "element.threshold=.inf",
                         "loading.steps=6", "solver.method=cg"))
    its = run.history.iterations[1:]
    assert its[0] >= 1 and max(its[1:]) <= its[0]
    lin = simulate(scene("lattice.nx=30", "lattice.ny=30", "element.threshold=.inf",
                         "loading.steps=6", "solver.method=linear"))
    assert lin.factorisations == 1  # one factor serves every step


def test_floating_fragment_is_held_and_solvers_converge(scene):
    """A notch across the whole sample leaves the upper half held only by the top grip along y:
    its rigid x translation is pinned, the solvers converge and the stress is zero."""
    for method in ("cg", "linear"):
        run = simulate(scene("lattice.nx=12", "lattice.ny=10", "element.threshold=.inf",
                             "lattice.notch=[0.0, 0.5, 1.0, 0.5]", "loading.steps=2",
                             f"solver.method={method}"))
        assert all(run.history.converged), run.status
        assert abs(run.history.stress[-1]) < 1e-9
