"""The driver of one scene (sec. 4.3): YAML scene -> network -> elements -> grips -> load path
(strain steps or events) -> Run. Each piece lives in its own module; this one only joins them
and adds the notes a run can measure on itself."""

from __future__ import annotations

import time

import numpy as np

from ..elements import build_model
from ..geometry.bonds import bond_network
from ..geometry.lattice import build_lattice
from ..geometry.packing import Packing, PackingError, pack, packing_spec
from ..geometry.phases import mesh_phases
from ..scene import Scene
from .auto import choose_method
from .driver import METHODS, Driver, Run
from .events import run_events
from .grips import make_grips
from .stepping import NOTE_THRESHOLD, run_steps

PATHS = {"steps": run_steps, "events": run_events}


def load_sign(scene: Scene) -> float:
    """+1 in tension, -1 in compression: the sign of the imposed strain."""
    return 1.0 if scene.loading.mode == "tension" else -1.0


def build_network(scene: Scene, packing: Packing | None = None):
    """The scene's network: the lattice (sec. 2, 5.2) and, with particles, its phases (sec.
    5.3) on the scene's packing (``packing``, e.g. read from the workflow's packing file, or
    packed here)."""
    s = scene.lattice
    if scene.packing.particles:
        spec = packing_spec(scene)
        if packing is None:
            packing = pack(spec)
        elif packing.spec != spec:
            raise PackingError("the packing given was made for other keys: "
                               f"{packing.spec} against the scene's {spec}")
        if scene.model.type != "lattice":  # sec. 7: the lattice only sizes the box
            return bond_network(packing, scene.model.bond_gap, s.notch)
    network = build_lattice(s.nx, s.ny, s.spacing, s.alpha, s.beta, s.notch, s.seed)
    if scene.packing.particles == 0:
        return network
    return mesh_phases(network, packing, scene.matrix.fraction)


def build_sample(scene: Scene, linear: bool, packing: Packing | None = None):
    """The scene's model (on its generated network) and grips."""
    network = build_network(scene, packing)
    phases = {} if scene.model.type != "lattice" else scene.phases.given()
    model = build_model(scene.element, network, scene.lattice.seed, linear, phases)
    if linear:  # the exact energy deletes broken elements (drive/driver.py)
        model.residual = scene.solver.residual_stiffness
    return model, make_grips(model, scene.loading.axis, scene.loading.grips)


def simulate(scene: Scene, progress=None, packing: Packing | None = None) -> Run:
    """Run the load path of a scene: steps or events, equilibria, failure rule (sec. 4.3)."""
    start = time.perf_counter()
    method, reason = choose_method(scene)
    model, grips = build_sample(scene, METHODS[method].linear, packing)
    driver = Driver(scene, model, grips, method, progress)
    driver.notes.extend(model.network.notes)
    if ((scene.packing.particles == 0 or scene.model.type != "lattice")
            and any(scene.phases.given().values())):
        driver.notes.append("phases.* unused: without particles, or in the beam-particle model "
                            "(every bond is a particle-particle contact), every element takes "
                            "the element section's keys")
    if (model.linear and scene.loading.mode == "compression" and model.family != "fuse"
            and scene.model.type != "dem"):  # LAMMPS's bonds are geometrically exact
        driver.notes.append("the small-displacement model cannot buckle: under compression its "
                            "stresses hold only below the buckling strain of the sample; "
                            "solver.method: cg follows the buckled branch (docs/solvers.md)")
    u, overshoot = PATHS[METHODS[method].path](driver, load_sign(scene))
    run = driver.finish(u, method, reason, start, overshoot)
    run.notes.extend(self_check_notes(run))
    return run


def self_check_notes(run: Run) -> list[str]:
    """Errors above 1 % a run measures on itself: the strain-step overshoot (index - 1 <= the
    step's strain increment over the break strain, linear elements) and the curvature of the
    exact model's stress-strain line at the first step."""
    notes = []
    hist = run.history
    secant = hist.elastic_stress[1:3]
    if (not run.model.linear and len(secant) == 2 and hist.n_broken[1] == 0 and secant[0]
            and run.method != "event"):
        # E is the secant at the first step; the second step's secant shows how far the
        # exact model has already curved away from the initial slope (measure.py)
        s1, s2 = secant[0] / hist.strain[1], secant[1] / hist.strain[2]
        if abs(s2 / s1 - 1) > NOTE_THRESHOLD:
            notes.append(f"E is the secant at strain {hist.strain[1]:.3g}, where the exact model "
                         f"is already nonlinear: the next step's secant differs by "
                         f"{s2 / s1 - 1:+.2%}; a smaller first step (more loading.steps) "
                         "brings E closer to the initial slope")
    over = run.step_overshoot
    if over > NOTE_THRESHOLD:
        steps = run.scene.loading.steps
        enough = int(np.ceil(steps * over / NOTE_THRESHOLD))
        notes.append(
            f"strain steps too large: elements were found at up to {1 + over:.4g} times "
            f"their threshold, so failure strains and sigma_Y carry errors up to about "
            f"{over:.2%}; use loading.steps >= {enough} or solver.method: event (exact, "
            "most-critical rule)")
    return notes
