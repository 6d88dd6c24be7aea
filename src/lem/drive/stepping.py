"""Strain stepping (sec. 4.3): equal strain steps, an equilibrium per step, the failure rule
with relaxation cycles at the same strain until no intact element is over its threshold."""

from __future__ import annotations

import time

import numpy as np

from ..outcomes import Outcome
from ..solve.constraints import Constraints
from .driver import Driver

# Relative errors above 1 % that a run can measure on itself become notes (run.py).
NOTE_THRESHOLD = 0.01


def strain_schedule(loading) -> np.ndarray:
    """Strain magnitudes of the steps: ``steps`` equal steps to ``max_strain``, or along
    ``loading.path``, each leg in as many steps of at most ``max_strain / steps`` as it needs,
    the last on its target (unloading legs included: unload-reload cycles)."""
    first = [0.0] if loading.confinement else []  # the pressure alone, at zero strain
    if not loading.path:
        return np.array(first + [loading.max_strain * step / loading.steps
                                 for step in range(1, loading.steps + 1)])
    size = loading.max_strain / loading.steps
    strains, start = first, 0.0
    for target in loading.path:
        n = max(1, int(np.ceil(abs(target - start) / size - 1e-9)))
        strains += [start + (target - start) * i / n for i in range(1, n)] + [target]
        start = target
    return np.array(strains)


def run_steps(driver: Driver, sign: float,
              resume: dict | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """Fill the driver's history step by step; returns the final u, the energy gradient there
    and the largest overshoot of the failure index at a step's first check. ``resume``: the
    loop's state from a checkpoint (lem.drive.checkpoint), else from the unloaded sample."""
    scene, model = driver.scene, driver.model
    schedule = strain_schedule(scene.loading)
    steps = schedule.size
    size = scene.loading.max_strain / scene.loading.steps  # the force scale's floor at 0
    first, u, overshoot, buckled, settled = 1, model.zeros(), 0.0, False, None
    if resume:
        first, u = int(resume["step"]), np.array(resume["u"], dtype=float)
        overshoot, buckled = float(resume["overshoot"]), bool(resume["buckled"])
    # buckling exists only in the exact model, and under compression (docs/solvers.md)
    # (and in shear, where a diagonal of the lattice is compressed)
    check_stability = not model.linear and scene.mode.buckles
    if check_stability:  # imported here: its eigensolver is 0.1 s of every start-up
        from .instability import escape_instability
    reached = float(np.max(np.abs(driver.history.strain)))  # the largest strain so far
    for step in range(first, steps + 1):
        t_step = time.perf_counter()
        strain = sign * schedule[step - 1]
        prev = driver.history.strain[-1]
        virgin = abs(strain) >= reached  # not below a past strain
        reached = max(reached, abs(strain))
        if prev != 0.0:
            u = u * (strain / prev)  # the linear response to the same stiffness scales with load
        c = driver.constraints
        constraints = Constraints(c.fixed, c.template, strain)
        # the typical element force: the strain's, and a confining pressure's over a spacing
        force_scale = (driver.unit_force * max(abs(strain), size)
                       + scene.loading.confinement * model.network.spacing)
        its, cycles, outcome, elastic = 0, 0, Outcome.CONVERGED, None
        while True:
            eq = driver.equilibrium(constraints, u, force_scale)
            if eq.converged and check_stability:
                eq, escapes = escape_instability(driver.loaded, constraints, eq, driver.system,
                                                 force_scale, driver.equilibrium,
                                                 model.network.spacing)
                if escapes and not buckled:
                    buckled = True
                    driver.note(
                        "buckled", f"buckling: the equilibrium at strain {strain:.6g} (step {step}) was "
                        "unstable (negative tangent stiffness); it left along its lowest mode "
                        "to the buckled branch")
            its += eq.iterations
            if not eq.converged:
                outcome = eq.reason
                if driver.collapses(eq.u, u if settled is None else settled.u):
                    driver.end(Outcome.SAMPLE_COLLAPSED, "sample collapsed under the confining "
                               f"pressure at step {step}: no equilibrium after {cycles} cycles "
                               f"of breaks at strain {strain:.4g} ({eq.message})")
                else:
                    driver.end(outcome, f"not converged at step {step}, cycle {cycles}: "
                               f"{eq.message}")
                break
            u, settled = eq.u, eq
            driver.settled(eq.energy)
            stress = driver.stress(eq)
            if elastic is None:
                elastic = stress
                driver.elastic_state(u)
                if strain != 0 and not driver.path_checked:  # the first strain's response
                    driver.path_checked = True
                    h = driver.history
                    if driver.mechanism(stress, strain, (h.strain[-1], h.stress[-1])):
                        outcome = Outcome.NO_LOAD_PATH
                        break
            chosen, largest = driver.critical(u)
            if chosen.size == 0:
                break
            if cycles == 0:  # how far past the threshold the step went before it looked
                overshoot = max(overshoot, largest - 1.0)
            if cycles >= scene.failure.max_cycles:
                outcome = Outcome.MAX_CYCLES
                driver.end(outcome, f"not converged at step {step}: still elements over "
                           f"threshold after {cycles} relaxation cycles (failure.max_cycles)")
                break
            driver.break_elements(chosen, step, u, strain, stress, eq.energy)
            constraints = driver.constraints
            cycles += 1
        if eq.converged:
            stress, energy, lateral = driver.stress(eq), eq.energy, driver.lateral(u)
            gauge = driver.gauge(u)
        else:  # no state after the row's failures: the history keeps its elastic stress
            stress = energy = lateral = gauge = np.nan
        driver.record(strain, stress, np.nan if elastic is None else elastic, energy, its,
                      cycles, eq.residual, outcome, t_step, lateral, gauge)
        driver.report("step", step, steps, strain, stress)
        if outcome is not Outcome.CONVERGED:
            break
        driver.peak = max(driver.peak, abs(stress))
        if virgin and driver.stop(stress, f"step {step}"):  # unloading is no failure
            break
        if step < steps:
            driver.checkpoint({"step": step + 1, "u": u, "overshoot": overshoot,
                               "buckled": buckled})
    if settled is None or eq.converged:
        return u, eq.grad, overshoot
    # a run that stopped ends on its last converged state, not on a solver's last iterate
    return settled.u, settled.grad, overshoot
