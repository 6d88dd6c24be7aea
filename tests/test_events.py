"""Event-driven exact failure (solver.method: event): no strain-step error.

Checked on the hand case of test_failure.py (the exact critical strain and stress), and as the
limit of strain stepping with the most-critical rule: the stepping error in sigma_Y falls as
the step shrinks, towards the event value, and both break the same elements.
"""

import numpy as np
import pytest

from lem import run_scene, simulate
from lem.post.measure import crack_overlap
from test_failure import FC, LY, NX, critical_displacement, hand_run

SCENE = ["lattice.nx=30", "lattice.ny=30", "lattice.alpha=0.3", "lattice.seed=5",
         "loading.max_strain=0.03"]


def test_events_hit_the_hand_computed_critical_strain_exactly(scene):
    run, _ = hand_run(scene, "most-critical", "event")
    d_star = critical_displacement(linear=True)  # events use the linear springs
    strain = np.array(run.history.strain)
    stress = np.array(run.history.stress)
    assert strain[1] == pytest.approx(d_star / LY, rel=1e-12)
    f = FC  # the critical elements sit exactly at their threshold
    sigma = 2 * (NX - 1) * f * np.sqrt(3) / 2 / NX
    assert stress.max() == pytest.approx(sigma, rel=1e-10)
    # one break at a time localises: one layer of inclined elements goes (the minimal cut),
    # where all-above breaks both layers at once (test_failure.py)
    assert run.history.n_broken[-1] == 2 * (NX - 1)
    # every event is a single break, all at the critical strain (an avalanche)
    assert np.all(np.diff(run.history.n_broken) <= 1)
    breaks = np.flatnonzero(np.diff(run.history.n_broken) == 1) + 1
    assert np.allclose(strain[breaks], d_star / LY, rtol=1e-12)
    assert abs(stress[-1]) < 1e-9


def test_strain_stepping_converges_to_the_event_solution(scene):
    event = run_scene(scene(*SCENE, "solver.method=event"))
    errors = []
    for steps in (300, 3000):
        stepped = run_scene(scene(*SCENE, "solver.method=linear", "failure.rule=most-critical",
                                  f"loading.steps={steps}"))
        errors.append(abs(float(stepped.failure_stress) / float(event.failure_stress) - 1))
        assert crack_overlap(stepped.broken_step.values >= 0,
                             event.broken_step.values >= 0) == 1.0
    assert errors[1] < 1e-3
    assert errors[0] / errors[1] > 5  # first order in the strain step
    assert float(event.young_modulus) == pytest.approx(float(stepped.young_modulus), rel=1e-9)


def test_event_stress_strain_is_an_admissible_sawtooth(scene):
    run = simulate(scene(*SCENE, "solver.method=event"))
    h = run.history
    strain = np.abs(np.array(h.strain))
    assert np.all(np.diff(strain) >= 0)  # strain control: the load never goes back
    assert all(h.converged)
    # at the end no intact element exceeds its threshold at the final strain
    f = run.forces[:, 0]
    intact = run.broken_step < 0
    assert np.all(f[intact] <= run.threshold[intact] * (1 + 1e-9))
    # one factor updated break by break (solve/updates.py): far fewer factorisations than events
    assert run.factorisations <= int((run.broken_step >= 0).sum()) / 4


@pytest.mark.parametrize("mode", ["tension", "compression"])
@pytest.mark.parametrize("axis", ["x", "y"])
def test_event_is_the_limit_of_fine_steps_in_both_directions_and_axes(scene, mode, axis):
    """The event method solves the same small-displacement model as linear stepping, so with
    fine steps (2000 to strain 0.04: 2e-5 each, 0.13 % of the peak strain) the two must agree
    on sigma_Y and eps_Y to about one step, and break the same elements. In compression the
    elements that break are the ones in *tension* (Poisson expansion across the load)."""
    args = ["lattice.nx=12", "lattice.ny=12", "lattice.alpha=0.3", "lattice.seed=1",
            f"loading.mode={mode}", f"loading.axis={axis}", "loading.max_strain=0.04",
            "failure.rule=most-critical", "element.threshold=0.01"]
    event = simulate(scene(*args, "solver.method=event"))
    stepped = run_scene(scene(*args, "solver.method=linear", "loading.steps=2000"))
    ev = run_scene(event.scene)
    step = 0.04 / 2000
    sign = 1.0 if mode == "tension" else -1.0
    assert np.sign(float(ev.failure_stress)) == sign == np.sign(float(ev.failure_strain))
    assert float(stepped.failure_strain) == pytest.approx(float(ev.failure_strain), abs=step)
    eps = abs(float(ev.failure_strain))
    assert float(stepped.failure_stress) == pytest.approx(float(ev.failure_stress),
                                                          rel=step / eps)
    broken_ev, broken_st = ev.broken_step.values >= 0, stepped.broken_step.values >= 0
    assert broken_ev.sum() > 0 and crack_overlap(broken_ev, broken_st) == 1.0
    # the loaded grip moved along the load, and the final states are the same
    assert np.sign(float(ev.uy.values[event.grips.loaded_grip].mean() if axis == "y" else
                         ev.ux.values[event.grips.loaded_grip].mean())) == sign
    assert np.allclose(ev.ux, stepped.ux, atol=1e-6) and np.allclose(ev.uy, stepped.uy,
                                                                      atol=1e-6)
