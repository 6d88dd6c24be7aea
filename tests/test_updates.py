"""One factor for a whole fracture run (lem.solve.updates): low-rank updates against fresh
factorisations, the residual stiffness against exact deletion, the ski-rental policy and the
residual check that catches a drifting factor."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from lem import load_scene
from lem.drive.grips import reaction, stabilise
from lem.drive.sample import build_sample
from lem.solve.constraints import Constraints
from lem.solve.equilibrium import solve_linear
from lem.solve.updates import FACTOR_SOLVES, LinearSystem

FAMILIES = {"spring": [], "beam": ["element.type=beam"], "fuse": ["element.type=fuse"]}


def sample(family, n=16, extra=()):
    scene = load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "lattice.alpha=0.3",
                              *FAMILIES[family], *extra])
    model, grips = build_sample(scene, True)
    return model, grips, stabilise(model, grips, model.zeros(), 0.0)


def direct(model, constraints):
    """The unit-load solution with a fresh sparse LU of the assembled current stiffness."""
    K, rhs = model.stiffness_matrix(constraints.free_index, constraints.template)
    return spla.spsolve(K.tocsc(), rhs)


@pytest.mark.parametrize("family", FAMILIES)
def test_updates_match_a_fresh_factor(family):
    """Breaks in batches (grip elements among them: the right-hand side changes too) as
    Woodbury terms give the solution of the assembled stiffness to 1e-10, rank 1 per spring or
    fuse and 3 per beam."""
    model, grips, c = sample(family)
    model.residual = 1e-3  # moderate: the comparison measures the updates, not conditioning
    system = LinearSystem(model, c)
    system.solution()
    rng = np.random.default_rng(3)
    at_grip = np.flatnonzero(np.isin(model.node_j, grips.loaded_grip)
                             | np.isin(model.node_i, grips.loaded_grip))
    batches = [at_grip[:2], rng.choice(model.network.n_elements, 2, replace=False), at_grip[5:6]]
    rank = {"spring": 1, "fuse": 1, "beam": 3}[family]
    for batch in batches:
        model.break_elements(batch)
        x = system.solution()
        ref = direct(model, c)
        assert np.max(np.abs(x - ref)) <= 1e-10 * np.max(np.abs(ref))
    assert system.factorisations == 1
    assert system.updates == rank * sum(b.size for b in batches)


def test_residual_stiffness_error_scales_with_it():
    """A sample with 20 % of its elements broken (dangling nodes, loose pieces): against exact
    deletion (pieces re-pinned by stabilise, fresh factor) the stress and the intact elements'
    forces differ by O(residual): the error over the residual stays within a factor 1.5 from
    1e-4 to 1e-8 and between 45 and 60 (measured 52-53), and is below 1e-8 at the default
    1e-10 (measured 9.5e-10)."""
    model, grips, c0 = sample("spring", n=20)
    broken = np.random.default_rng(5).random(model.network.n_elements) < 0.2
    model.break_elements(np.flatnonzero(broken))
    exact = stabilise(model, grips, model.zeros(), 1.0)
    u = model.zeros().reshape(-1)
    u[exact.fixed] = exact.values[exact.fixed]
    u[~exact.fixed] = direct(model, exact)
    u = u.reshape(model.zeros().shape)
    grad = np.empty_like(u)
    model.energy_gradient(u, grad)
    stress0 = reaction(grad, grips)
    force0 = model.forces(u)[:, 0]
    keep = model.active
    model.set_dormant(np.zeros_like(model.dormant))
    c = Constraints(c0.fixed, c0.template, 1.0)
    errors = {}
    for eta in (1e-4, 1e-6, 1e-8, 1e-10):
        model.residual = eta
        model.set_dormant(np.zeros_like(model.dormant))  # refresh the weights
        eq = solve_linear(model, c, model.zeros(), LinearSystem(model, c), 1e-12,
                          model.unit_force(), 10)
        assert eq.converged
        f = model.forces(eq.u)[:, 0]
        errors[eta] = max(abs(reaction(eq.grad, grips) - stress0) / abs(stress0),
                          np.max(np.abs(f - force0)[keep]) / np.max(np.abs(force0)))
    ratios = [errors[e] / e for e in (1e-4, 1e-6, 1e-8)]
    print("error / residual:", ratios, "at 1e-10:", errors[1e-10])
    assert max(ratios) / min(ratios) < 1.5
    assert 45 < min(ratios) and max(ratios) < 60
    assert errors[1e-10] < 1e-8


def test_ski_rental_refactors_and_stays_exact():
    """Single breaks accumulate rent (k - 1 + the growing product) until it passes the price
    of a factorisation; then the factor is bought again. The solution stays that of a fresh
    factor throughout."""
    model, grips, c = sample("beam", n=12)
    model.residual = 1e-3
    system = LinearSystem(model, c)
    system.solution()
    order = np.random.default_rng(1).permutation(model.network.n_elements)
    for e in order[:20]:  # rank 3: rent >= 2 per break
        model.break_elements(np.array([e]))
        x = system.solution()
        assert system.rent <= FACTOR_SOLVES
    ref = direct(model, c)
    assert np.max(np.abs(x - ref)) <= 1e-10 * np.max(np.abs(ref))
    assert system.factorisations >= 2 and system.updates > 0


def test_residual_check_repairs_a_drifting_factor():
    """A factor whose solution has drifted (corrupted on purpose) is caught by the residual
    check: PCG on it, then a fresh factor, bring the residual under tol."""
    model, grips, c0 = sample("spring")
    model.residual = 1e-10
    c = Constraints(c0.fixed, c0.template, 1.0)
    system = LinearSystem(model, c)
    scale = model.unit_force()
    eq = solve_linear(model, c, model.zeros(), system, 1e-10, scale, 100)
    assert eq.converged and eq.iterations == 1
    system.factor.x0 *= 1.0 + 1e-3 * np.random.default_rng(0).standard_normal(system.factor.n)
    eq = solve_linear(model, c, model.zeros(), system, 1e-10, scale, 100)
    assert eq.converged and eq.iterations > 1
    assert eq.residual <= 1e-10


def test_event_run_solves_once_per_event_on_updated_factors():
    """A fracture run by events: every equilibrium is one direct solution (no PCG repair),
    the breaks go in as low-rank terms, and far fewer factorisations than events are made;
    the same run with the residual stiffness at 1e-6 breaks the same elements in the same
    order (the residual is far below the thresholds' spacing)."""
    from lem import simulate

    keys = ["lattice.nx=24", "lattice.ny=24", "lattice.alpha=0.3", "solver.method=event"]
    run = simulate(load_scene(None, keys))
    events = int((run.broken_step >= 0).sum())
    assert events > 20
    assert max(run.history.iterations) == 1
    assert run.updates >= events - run.factorisations
    assert run.factorisations <= events / 10
    other = simulate(load_scene(None, keys + ["solver.residual_stiffness=1e-6"]))
    assert np.array_equal(other.breaks.element, run.breaks.element)
