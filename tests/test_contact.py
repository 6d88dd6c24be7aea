"""A unilateral platen (loading.platen, lem.drive.contact): a platen pushes and never pulls.
At the end of a bent beam's fracture every platen node is either pressed (its reaction
pushes, it sits on the face) or free (no reaction, on or beyond the face): the
complementarity of contact, which a bonded platen breaks; the platen changes nothing before
the halves rotate; a resumed run is the same bit for bit; the energy to separation."""

from pathlib import Path

import numpy as np
import pytest

from lem import load_scene, run_scene, simulate, to_dataset
from lem.drive import checkpoint as ck
from lem.errors import SceneError

ROOT = Path(__file__).resolve().parents[1]


def beam(spacing=10.0, *extra):
    """The shipped beam at ``spacing`` with a bonded platen, stopped at 2 % of its peak."""
    return load_scene(ROOT / "scenes" / "concrete_beam.yaml",
                      [f"lattice.spacing={spacing}", f"loading.contact={20 / spacing}",
                       "element.fracture_area=projected", "element.teeth_fit=stretch",
                       "loading.platen=bonded", "failure.stop_stress_ratio=0.02", *extra])


def platen_state(record):
    """Per platen node at the run's end: the reaction along the push (positive: pushes) and
    how far it lags behind the platen's face (negative: inside it), both over the total."""
    g, u, grad = record.grips, record.u_final, record.gradient
    nodes, column = g.loaded_grip, g.load_column
    sign = record.scene.mode.sign
    r = grad[nodes, column]
    push = r.sum()
    strain = abs(record.history.strain[-1])
    face = g.constraints.template.reshape(u.shape)[nodes, column] * sign * strain
    lag = (u[nodes, column] - face) * sign
    return r * np.sign(push) / abs(push), lag / np.abs(face).max()


def test_a_unilateral_platen_pushes_or_lets_go_where_a_bonded_one_pulls():
    bonded = simulate(beam(10.0, "element.teeth=10"))
    pushed, lag = platen_state(bonded)
    assert pushed.min() < -0.1  # the bonded platen pulls the cracked beam's top back
    assert np.abs(lag).max() < 1e-12  # and every node sits on its face
    record = simulate(beam(10.0, "element.teeth=10", "loading.platen=unilateral"))
    pushed, lag = platen_state(record)
    free = np.abs(pushed) < 1e-6
    assert free.any() and not free.all()  # some nodes let go, some still carry the load
    assert pushed.min() > -1e-6  # nothing pulls
    assert lag.min() > -1e-9  # nothing passes through the face
    assert np.abs(lag[~free]).max() < 1e-12  # the pressed ones sit on it
    assert lag[free].max() > 1e-6  # the free ones lift off it


@pytest.mark.slow  # two 5 mm beams to 2 % of the peak (13 s); in CI
def test_the_platen_changes_nothing_while_every_node_pushes():
    """At 5 mm every platen node pushes up to the peak: the peak is the bonded run's bit for
    bit (3719.05 N, 1.0688 of the cohesive crack); the unilateral run then separates at 0.930
    of G_F per ligament area (stopped at 2 % of the peak, as the bonded one at 1.044)."""
    a, b = run_scene(beam(5.0)), run_scene(beam(5.0, "loading.platen=unilateral"))
    assert float(a.peak_bending_load) == float(b.peak_bending_load)
    assert abs(float(b.peak_bending_load)) == pytest.approx(3719.05, abs=0.01)
    energies = [float(ds.dissipated_energy[-1]) / (0.1 * 80 * 50) for ds in (a, b)]
    assert energies == pytest.approx([1.044, 0.930], abs=5e-4)


def test_a_grip_is_not_a_platen():
    """loading.platen is the bending platen's: a strip's grips pull whatever it says."""
    strip = ["lattice.width=100", "lattice.height=100", "loading.mode=tension",
             "lattice.notch=null", "element.teeth=4"]
    a = run_scene(beam(10.0, *strip))
    b = run_scene(beam(10.0, *strip, "loading.platen=unilateral"))
    for name in ("stress", "break_element", "dissipated_energy"):
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name


@pytest.mark.slow  # the shipped beam to 0.1 % of its peak (5 s); in CI
def test_the_shipped_beam_dissipates_g_f_per_ligament_to_separation():
    """scenes/concrete_beam.yaml as shipped (5 mm, projected areas, stretched teeth, the
    unilateral platen, run to 0.1 % of its peak): 3719.05 N, 0.992 G_F per ligament area."""
    ds = run_scene(load_scene(ROOT / "scenes" / "concrete_beam.yaml"))
    assert ds.attrs["reason"] == "sample_failed"
    assert abs(float(ds.peak_bending_load)) == pytest.approx(3719.05, abs=0.01)
    assert float(ds.dissipated_energy[-1]) / (0.1 * 80 * 50) == pytest.approx(0.992, abs=5e-4)


def test_unilateral_needs_the_event_method():
    with pytest.raises(SceneError, match="loading.platen"):
        beam(10.0, "loading.platen=unilateral", "solver.method=linear")


def test_a_resume_after_the_platen_let_go_is_bit_for_bit(tmp_path, monkeypatch):
    scene = beam(10.0, "element.teeth=6", "loading.platen=unilateral")
    reference = to_dataset(simulate(scene))
    write, saved = ck.Checkpoint.save, {}

    def keep_last(checkpoint, state):  # the last checkpoint: after the platen let go
        saved.clear()
        saved.update(state)
        write(checkpoint, state)

    monkeypatch.setattr(ck.Checkpoint, "save", keep_last)
    path = tmp_path / "run.checkpoint.npz"
    simulate(scene, checkpoint=path, checkpoint_every=1e-12)
    assert np.asarray(saved["contact.released"]).any()
    resumed = to_dataset(simulate(scene, checkpoint=path, resume=True, checkpoint_every=0))
    for name in resumed.variables:
        if name not in ("step_wall_time", "wall_time_s"):
            assert np.array_equal(reference[name].values, resumed[name].values,
                                  equal_nan=reference[name].dtype.kind == "f"), name
