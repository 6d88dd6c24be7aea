"""Event-driven exact failure of linear elastic-brittle elements (``solver.method: event``).

For a linear model every element's failure index is proportional to the imposed strain for a
fixed set of intact elements (degree-1 criteria: springs, fuses, both beam criteria), so the
strain at which the next element fails is known exactly, ``eps* = min_e lambda_e`` with
``lambda_e`` the element's load factor on the unit-strain solution
(``ElementModel.load_factors``); there is no strain-step error at all (the approach of Nukala &
Simunovic for fuse and spring networks). Under strain control the load never goes back: the
next event happens at ``max(eps, eps*)``, so an element that becomes critical below the current
strain (an avalanche) breaks at the current strain.

One event = one solution of the unit-strain problem on the run's factor, kept current by a
low-rank update per break (``lem.solve.updates``: one triangular solve). Each event is two rows
at its strain: the stress just before the break (the critical element exactly at its threshold,
where peaks lie), then the stress just after it.
"""

from __future__ import annotations

import time

import numpy as np

from ..outcomes import Outcome
from ..solve.constraints import Constraints
from .contact import contact_change
from .driver import Driver

# a unilateral platen's changes between two events, per contact node, before the set is kept
CONTACT_CHANGES = 4


def run_events(driver: Driver, sign: float,
               resume: dict | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """Fill the driver's history event by event; returns the final u, the energy gradient
    there and 0 (no overshoot). ``resume``: the loop's state from a checkpoint
    (lem.drive.checkpoint), else from the unloaded sample.

    With ``loading.path`` the load goes to each target in turn: on a loading leg event by
    event, on an unloading leg straight (nothing breaks as the load falls: the damaged network
    is linear), one row at each target; a reloading leg meets its first event above the
    largest strain before, where the last avalanche left every load factor."""
    scene, model = driver.scene, driver.model
    targets = scene.loading.path or (scene.loading.max_strain,)
    h = driver.history
    u1 = model.zeros()  # solution at unit strain along the load, warm start
    eps = 0.0  # strain magnitude reached so far
    events, leg, after_break = 0, 0, False
    unilateral = scene.mode.unilateral(scene.loading)
    changes = 0  # the platen's contact changes since the last event
    if resume:
        u1 = np.array(resume["u1"], dtype=float)
        eps, events = float(resume["eps"]), int(resume["events"])
        leg, after_break = int(resume["leg"]), bool(resume["after_break"])
    while True:
        t0 = time.perf_counter()
        c = driver.constraints
        unit = Constraints(c.fixed, c.template, sign)
        eq = driver.equilibrium(unit, u1, driver.unit_force)
        u1 = eq.u
        if not eq.converged:
            driver.end(eq.reason, f"not converged after event {events}: {eq.message}")
            h.converged[-1] = False
            h.outcome[-1] = int(eq.reason)
            break
        if unilateral:  # settle the platen's contact on this stiffness before the next event
            change = contact_change(driver.grips, driver.released, u1, eq.grad, sign)
            if change is not None and changes < CONTACT_CHANGES * driver.grips.loaded_grip.size:
                driver.change_contact(*change)
                changes += 1
                continue
            if change is not None:
                driver.note("contact_unsettled", "the unilateral platen's contact did not "
                            f"settle after event {events} ({changes} changes): the last set "
                            "was kept")
            changes = 0
        sigma1 = driver.stress(eq)  # stress at unit strain (signed)
        lateral1 = driver.lateral(u1)  # lateral strain at unit strain
        gauge1 = driver.gauge(u1)  # the test's gauge at unit strain
        driver.elastic_state(u1)
        if not driver.path_checked:
            driver.path_checked = True
            if driver.mechanism(sigma1, sign):
                break
        if after_break:  # complete the row after the last break
            driver.settled(eq.energy * eps * eps)
            h.stress[-1] = h.elastic_stress[-1] = sigma1 * eps
            h.lateral_strain[-1] = lateral1 * eps
            h.gauge[-1] = gauge1 * eps
            h.energy[-1] = eq.energy * eps * eps
            h.iterations[-1] = eq.iterations
            h.residual[-1] = eq.residual
            h.wall_time[-1] += time.perf_counter() - t0
            after_break = False
            if driver.stop(sigma1 * eps, f"event {events}"):
                break
        # u1 is the state at unit strain in the loading direction: load factors are strains
        factors = model.load_factors(u1)
        factors[~model.intact] = np.inf
        best = int(np.argmin(factors)) if factors.size else 0
        next_event = float(factors[best]) if factors.size else np.inf
        if not max(eps, next_event) <= targets[leg]:
            # no break before the target: the load goes there elastically, then down the
            # unloading legs that follow, which break nothing
            while True:
                eps = targets[leg]
                driver.record(sign * eps, sigma1 * eps, sigma1 * eps, eq.energy * eps ** 2,
                              eq.iterations, 0, eq.residual, Outcome.CONVERGED, t0,
                              lateral1 * eps, gauge1 * eps)
                leg += 1
                if leg == len(targets) or targets[leg] > eps:
                    break
            if leg == len(targets):
                if not np.isfinite(next_event):
                    driver.end(Outcome.NOTHING_LOADED, "no element is loaded towards its "
                               f"threshold after {events} events")
                else:
                    end = "the end of loading.path" if scene.loading.path else "max_strain"
                    driver.end(Outcome.REACHED_END, f"reached {end} after {events} events")
                break
            driver.checkpoint({"u1": u1, "eps": eps, "events": events, "leg": leg,
                               "after_break": after_break})
            continue
        if events >= scene.failure.max_cycles:
            driver.end(Outcome.MAX_EVENTS, f"stopped after {events} events (failure.max_cycles)")
            break
        events += 1
        eps = max(eps, next_event)
        stress = sigma1 * eps
        energy = eq.energy * eps * eps
        driver.record(sign * eps, stress, stress, energy, eq.iterations, 0, eq.residual,
                      Outcome.CONVERGED, t0, lateral1 * eps, gauge1 * eps)  # before the break
        driver.peak = max(driver.peak, abs(stress))
        driver.break_elements(np.array([best]), events, u1, sign, stress, energy)
        # just after: stress and energy filled by the next solve
        driver.record(sign * eps, np.nan, np.nan, np.nan, eq.iterations, 1, eq.residual,
                      Outcome.CONVERGED, time.perf_counter())
        after_break = True
        driver.report("event", events, None, eps, stress)
        driver.checkpoint({"u1": u1, "eps": eps, "events": events, "leg": leg,
                           "after_break": after_break})
    return u1 * eps, eq.grad * eps, 0.0
