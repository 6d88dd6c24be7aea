"""Unload-reload cycles (``loading.path``): the schedule, the refusals, and elastic-brittle
unloading: after a partial fracture the network unloads along a straight line through the
origin (no residual strain) whose slope is the Young modulus of the damaged network solved
afresh."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene, simulate
from lem.drive.grips import stabilise
from lem.drive.sample import build_sample
from lem.drive.stepping import strain_schedule
from lem.solve.constraints import Constraints
from lem.solve.equilibrium import solve_linear
from lem.solve.updates import LinearSystem

BASE = ["lattice.nx=24", "lattice.ny=24", "lattice.alpha=0.3", "element.threshold_spread=0.4",
        "loading.max_strain=0.03", "loading.steps=300"]
PARTIAL = 0.0064  # strain of the first unloading: past the first breaks, before the peak falls


def test_schedule_keeps_the_step_size_and_ends_each_leg_on_its_target():
    scene = load_scene(None, ["loading.max_strain=0.02", "loading.steps=100",
                              "loading.path=[0.01, 0.0, 0.015, 0.02]"])
    strains = strain_schedule(scene.loading)
    assert strains.size == 50 + 50 + 75 + 25
    assert np.all(np.abs(np.diff(np.concatenate([[0.0], strains]))) <= 0.02 / 100 * (1 + 1e-12))
    for index, target in ((49, 0.01), (99, 0.0), (174, 0.015), (199, 0.02)):
        assert strains[index] == target
    plain = load_scene(None, ["loading.max_strain=0.02", "loading.steps=100"])
    assert np.array_equal(strain_schedule(plain.loading), 0.02 * np.arange(1, 101) / 100)


@pytest.mark.parametrize("path, message", [
    ("[0.01, 0.01]", "where the path already is"),
    ("[0.0]", "where the path already is"),
    ("[0.05]", "in [0, loading.max_strain = 0.02]"),
    ("[0.01, -0.001]", "in [0, loading.max_strain"),
    ("oops", "allowed: null or a list of strains"),
])
def test_bad_paths_are_refused_by_name(path, message):
    with pytest.raises(SceneError, match="loading.path") as err:
        load_scene(None, [f"loading.path={path}"])
    assert message in str(err.value)


def damaged_modulus(scene, broken: np.ndarray) -> float:
    """E of the sample with these elements broken, from a fresh factor at a small strain."""
    model, grips = build_sample(scene, True)
    model.break_elements(broken)
    base = stabilise(model, grips, model.zeros(), 0.0)
    strain = 1e-3
    constraints = Constraints(base.fixed, base.template, strain)
    eq = solve_linear(model, constraints, model.zeros(), LinearSystem(model, base), 1e-12,
                      model.unit_force() * strain, 100)
    assert eq.converged
    reaction = eq.grad[grips.loaded_grip, grips.load_column].sum()
    return float(reaction / grips.width / strain)


@pytest.mark.parametrize("method, rule", [("linear", "all-above"), ("event", "most-critical")])
def test_unloading_is_elastic_with_the_damaged_modulus(method, rule):
    scene = load_scene(None, [*BASE, f"solver.method={method}", f"failure.rule={rule}",
                              f"loading.path=[{PARTIAL}, 0.0, 0.03]"])
    ds = run_scene(scene)
    strain, stress, broken = ds.strain.values, ds.stress.values, ds.n_broken.values
    top = int(np.flatnonzero(strain == PARTIAL)[-1])  # the state the unloading starts from
    bottom = int(np.flatnonzero(strain == 0.0)[1])  # back at zero strain
    assert 0 < broken[top] < broken[-1]  # a partial fracture, and more breaks on reloading
    assert broken[bottom] == broken[top]  # nothing breaks as the load falls
    assert abs(stress[bottom]) < 1e-12 * stress[top]  # no residual strain
    slope = stress[top] / strain[top]
    elements = np.flatnonzero((ds.broken_step.values >= 0)
                              & (ds.broken_step.values <= ds.broken_step.values[
                                  ds.break_element.values[broken[top] - 1]]))
    assert elements.size == broken[top]
    assert slope == pytest.approx(damaged_modulus(scene, elements), rel=1e-9)
    # every row of the unloading, and of the reloading up to the old strain, on that line
    again = top + int(np.argmax(strain[top:] > PARTIAL))
    on_line = slice(top, again)
    assert np.allclose(stress[on_line], slope * strain[on_line], rtol=1e-9, atol=1e-15)
    assert slope < float(ds.young_modulus)  # damaged: softer
    # reloading breaks nothing below the largest strain before
    assert np.all(broken[top:again] == broken[top])


def test_stepping_unloads_and_the_stop_test_waits_for_new_load():
    """The stress falls to zero on unloading: that is no failure (stop_stress_ratio applies
    only at strains beyond every strain before); the exact model unloads too."""
    scene = load_scene(None, [*BASE, "solver.method=cg", "loading.steps=60",
                              f"loading.path=[{PARTIAL}, 0.0, 0.012]"])
    record = simulate(scene)
    h = record.history
    assert record.converged and h.strain[-1] == 0.012
    zero = int(np.flatnonzero(h.strain == 0.0)[1])
    assert abs(h.stress[zero]) < 1e-9 * np.max(h.stress)
    assert h.n_broken[zero] > 0


def test_event_path_reloads_to_new_events_and_reports_the_end():
    scene = load_scene(None, [*BASE, "solver.method=event", "failure.rule=most-critical",
                              "failure.stop_stress_ratio=0",
                              f"loading.path=[{PARTIAL}, 0.002, 0.008, 0.0, 0.03]"])
    record = simulate(scene)
    h = record.history
    assert record.status.startswith("reached the end of loading.path after")
    for target in (PARTIAL, 0.002, 0.008, 0.0, 0.03):
        assert target in h.strain
    # events happen only at strains above every strain reached before them, on the reloading
    # legs too (breaks after the unloading to 0)
    seen, after_unloading, unloaded = 0.0, 0, False
    assert np.count_nonzero(h.cycles) > 0
    for strain, cycles in zip(h.strain, h.cycles):
        unloaded |= strain == 0.0 and seen > 0
        if cycles:  # the row just after a break
            assert strain >= seen
            after_unloading += unloaded
        seen = max(seen, strain)
    assert after_unloading > 0
