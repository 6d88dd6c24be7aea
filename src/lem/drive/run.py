"""The driver of one scene (sec. 4.3): scene -> sample (network, elements, grips) -> load path
(strain steps or events) -> the frozen RunRecord. Each piece lives in its own module; this one
only joins them and adds the notes a run can measure on itself."""

from __future__ import annotations

import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..elements import FAMILIES
from ..geometry.packing import Packing
from ..outcomes import Note
from ..errors import SceneError
from ..scene import MODEL_TYPES, Scene, scene_from_dict
from ..solve.methods import METHODS
from .auto import choose_method, choose_ordering
from .cell import CellRecord, simulate_cell
from .checkpoint import DEFAULT_EVERY, Checkpoint, run_identity
from .driver import Driver
from .events import run_events
from .record import History, RunRecord
from .sample import SampleCache, build_sample
from .stepping import NOTE_THRESHOLD, run_steps

LOAD_PATHS = {"steps": run_steps, "events": run_events}


def simulate(scene: Scene, progress=None, packing: Packing | None = None,
             samples: SampleCache | None = None, checkpoint: str | Path | None = None,
             checkpoint_every: float = DEFAULT_EVERY,
             resume: bool = False) -> RunRecord | CellRecord:
    """Run the load path of a scene (:func:`run_scene_path`); a floating-point warning numpy
    raises on the way becomes a note of the run (where it arose), not a line on the terminal."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        record = run_scene_path(scene, progress, packing, samples, checkpoint,
                                checkpoint_every, resume)
    seen = {(str(w.message), Path(w.filename).name, w.lineno) for w in caught
            if issubclass(w.category, RuntimeWarning)}
    if not seen:
        return record
    extra = tuple(Note("numerical_warning", f"numpy warned '{message}' at {name}:{line} "
                       "during the run; its equilibria are checked by their residuals all the "
                       "same (converged, outcome)")
                  for message, name, line in sorted(seen))
    return replace(record, notes=record.notes + extra)


def run_scene_path(scene: Scene, progress=None, packing: Packing | None = None,
                   samples: SampleCache | None = None, checkpoint: str | Path | None = None,
                   checkpoint_every: float = DEFAULT_EVERY,
                   resume: bool = False) -> RunRecord | CellRecord:
    """Run the load path of a scene: steps or events, equilibria, failure rule (sec. 4.3);
    a periodic cell (lattice.periodic) takes its own path: its moduli, then its fracture
    event by event (lem.drive.cell).
    ``samples``: what the points of one process share (a network, a factor's analysis);
    ``checkpoint``: a file to write the run's state to every ``checkpoint_every`` seconds
    and, with ``resume``, to go on from (lem.drive.checkpoint; the caller removes it)."""
    if resume and checkpoint is None:
        raise ValueError("simulate(resume=True) needs the checkpoint file")
    if scene.mode.simulate == "cell":  # its moduli, then events (no checkpoint)
        return simulate_cell(scene)
    start = time.perf_counter()
    method, reason = choose_method(scene)
    saver = state = None
    if checkpoint is not None:
        saver = Checkpoint(checkpoint, checkpoint_every, run_identity(scene, method, packing))
        state = saver.load() if resume else None  # refused before any work if it is not ours
    model, grips = build_sample(scene, METHODS[method].small_displacement, packing, samples)
    driver = Driver(scene, model, grips, method, progress, samples, choose_ordering(scene))
    for text in model.network.notes:
        driver.note("sample", text)
    for note in sample_notes(scene, model.linear):
        driver.note(note.name, note.text)
    loop = driver.restore(state) if state is not None else None
    driver.checkpoint_to = saver
    if loop is None and driver.no_load_path():  # nothing joins the grips: no equilibrium
        u, gradient, overshoot = model.zeros(), model.zeros(), 0.0
    else:
        u, gradient, overshoot = LOAD_PATHS[METHODS[method].load_path](
            driver, scene.mode.sign, loop)
    for note in (*self_check_notes(driver.history, model.linear, method, overshoot, scene),
                 *resolution_notes(model.network, scene)):
        driver.note(note.name, note.text)
    return driver.finish(u, gradient, method, reason, start, overshoot)


def sample_notes(scene: Scene, linear: bool) -> list[Note]:
    """What the scene asks for that the model will not do as the user may think (the test's
    own notes among them: lem.loading)."""
    notes = []
    model = MODEL_TYPES[scene.model.type]
    grains = scene.packing.particles or scene.packing.image
    if scene.solver.processes > 1 and model.method != "lammps":
        notes.append(Note("processes_unused", f"solver.processes {scene.solver.processes} "
                          "unused: MPI processes are LAMMPS's (model.type dem, cohesive-dem); "
                          "this model runs in one process"))
    if (not grains or not model.phases) and any(scene.phases.given().values()):
        notes.append(Note("phases_unused", "phases.* unused: without particles, or in the "
                          "beam-particle model (every bond is a particle-particle contact), "
                          "every element takes the element section's keys"))
    can_buckle = FAMILIES[scene.element.type].scene_stiffness(scene.element, 1.0) is not None
    return notes + scene.mode.notes(scene, linear, model.exact, can_buckle)


# What the resolution study (docs/granular.md, tests/test_packing_files.py) found a granular
# lattice needs, in spacings per mean particle diameter: E within 5 % of the finest mesh, and
# the contact forces at Pearson 0.95 with it (one packing, particles 10x stiffer).
RESOLUTION_E = 16.0
RESOLUTION_FORCES = 6.0


def resolution_notes(network, scene: Scene) -> list[Note]:
    """A granular lattice coarser than the resolution study says E needs: what it would take
    (nodes x (d/a ratio)^2, cost x its cube: the factor's N^1.5; no wall time: notes are
    part of the result, which is the same bit for bit run to run)."""
    if network.particles is None or MODEL_TYPES[scene.model.type].mesh != "lattice":
        return []
    d_a = 2 * float(np.mean(network.particles["radius"])) / network.spacing
    if d_a >= RESOLUTION_E:
        return []
    grow = RESOLUTION_E / d_a
    forces = ("and its contact forces below Pearson 0.95 (d/a >= 6)" if d_a < RESOLUTION_FORCES
              else "(its contact forces are at Pearson >= 0.95 from d/a = 6)")
    return [Note("coarse_granular_mesh",
                 f"coarse granular mesh: {d_a:.3g} lattice spacings per mean particle "
                 f"diameter; the resolution study (docs/granular.md) puts E more than 5 % "
                 f"from the fine-mesh value below d/a = {RESOLUTION_E:g} {forces}; at d/a = "
                 f"{RESOLUTION_E:g} this scene would have about "
                 f"{network.n_nodes * grow ** 2:.3g} nodes and cost about {grow ** 3:.2g} "
                 "times this run (a larger lattice.nx, ny with the same packing.particles, "
                 "packing.diameter_nodes for a packing.file, a larger packing.pixel_size for "
                 "a packing.image)")]


def allows(scene: Scene, dotted: str, value) -> bool:
    """Would the scene run with ``dotted`` set to ``value``? (A note advises only that.)"""
    data = scene.to_dict()
    section, _, name = dotted.partition(".")
    data[section][name] = value
    try:
        scene_from_dict(data)
    except SceneError:
        return False
    return True


def self_check_notes(hist: History, linear: bool, method: str, overshoot: float,
                     scene: Scene) -> list[Note]:
    """Errors above 1 % a run measures on itself: the strain-step overshoot (index - 1 <= the
    step's strain increment over the break strain, linear elements) and the curvature of the
    exact model's stress-strain line at the first step."""
    notes = []
    strain, elastic = np.asarray(hist.strain), np.asarray(hist.elastic_stress)
    k = int(np.flatnonzero(strain != 0)[0]) if np.any(strain != 0) else 1
    secant = elastic[k:k + 2] - elastic[k - 1]  # the increment from a pressure's row
    if (not linear and len(secant) == 2 and hist.n_broken[k] == 0 and secant[0]
            and method != "event"):
        # E is the secant at the first step; the second step's secant shows how far the
        # exact model has already curved away from the initial slope (measure.py)
        s1 = secant[0] / (strain[k] - strain[k - 1])
        s2 = secant[1] / (strain[k + 1] - strain[k - 1])
        if abs(s2 / s1 - 1) > NOTE_THRESHOLD:
            notes.append(Note("secant_nonlinear", f"E is the secant at strain "
                              f"{hist.strain[k]:.3g}, where the exact model is already "
                              f"nonlinear: the next step's secant differs by "
                              f"{s2 / s1 - 1:+.2%}; a smaller first step (more "
                              "loading.steps) brings E closer to the initial slope"))
    if overshoot > NOTE_THRESHOLD:
        enough = int(np.ceil(scene.loading.steps * overshoot / NOTE_THRESHOLD))
        event = (" or solver.method: event (exact, most-critical rule)"
                 if allows(scene, "solver.method", "event") else "")
        notes.append(Note(
            "strain_steps_too_large", f"strain steps too large: elements were found at up to "
            f"{1 + overshoot:.4g} times their threshold, so failure strains and sigma_Y carry "
            f"errors up to about {overshoot:.2%}; use loading.steps >= {enough}{event}"))
    return notes
