"""Event-driven exact failure of linear elastic-brittle springs (``solver.method: event``).

For linear springs every element force is proportional to the imposed strain for a fixed set of
intact elements: ``f_e(eps) = eps f_e(1)``. So the strain at which the next element fails is
known exactly, ``eps* = min_e f_c,e / f_e(1)`` over elements in tension; there is no strain-step
error at all (the approach of Nukala & Simunovic for fuse and spring networks). Under strain
control the load never goes back: the next event happens at ``max(eps, eps*)``, so an element
that becomes critical below the current strain (an avalanche) breaks at the current strain.

One event = one linear solve of the unit-strain problem. The factorisation is reused across
events: CG preconditioned with the factor of an earlier stiffness converges in a few iterations
while few elements have broken since, and the factor is refreshed when it no longer does (the
policy of ``solvers.solve_linear``). Each event is two rows along ``step`` at its strain: the
stress just before the break (the critical element exactly at its threshold, where peaks
lie), then the stress just after it.
"""

from __future__ import annotations

import time

import numpy as np

from .solvers import Constraints, StiffnessCache, solve_linear


def run_events(scene, lattice, model, grips, constraints, history, broken_step, progress):
    """Fill ``history`` and ``broken_step`` event by event; returns (u, u_elastic,
    elastic_carrying, status, factorisations). Each event adds two rows at its strain: the
    stress just before the break (the critical element exactly at its threshold: an admissible
    state) and just after it."""
    from .loading import load_sign, reaction, stabilise, unit_force_scale

    sign = load_sign(scene)
    eps_max = scene.loading.max_strain
    force_scale = unit_force_scale(scene, model)
    cache = StiffnessCache(model, constraints)
    factorisations = 0
    u1 = np.zeros_like(lattice.positions)  # solution at unit strain, warm start
    u_elastic = None
    eps = 0.0  # strain magnitude reached so far
    peak = 0.0
    status = "completed"
    events = 0
    while True:
        t0 = time.perf_counter()
        unit = Constraints(constraints.fixed, constraints.template, sign)
        eq = solve_linear(model, unit, u1, cache, scene.solver.tol, force_scale,
                          scene.solver.max_iter)
        u1 = eq.u
        if not eq.converged:
            status = f"not converged after event {events}: {eq.message}"
            history.converged[-1] = False
            break
        sigma1 = reaction(eq.grad, grips) / grips.width  # stress at unit strain (signed)
        if u_elastic is None:
            u_elastic = u1.copy()
            carrying = model.carrying_nodes(u1)
        if events:  # complete the row after the last break
            history.stress[-1] = history.elastic_stress[-1] = sigma1 * eps
            history.iterations[-1] = eq.iterations
            history.residual[-1] = eq.residual
            history.wall_time[-1] += time.perf_counter() - t0
            stop = scene.failure.stop_stress_ratio
            if stop > 0 and abs(sigma1 * eps) <= stop * peak:
                status = f"sample failed: stress fell below {stop:g} of its peak at event {events}"
                break
        # u1 is the state at unit strain *in the loading direction* (scale = sign), so its
        # forces are those per unit |strain|: tension positive in compression too
        ratio = model.forces(u1) / model.threshold
        ratio[~model.intact()] = 0.0
        flat = ratio.reshape(-1)
        best = int(np.argmax(flat))
        if flat[best] <= 0.0:  # nothing can break: the load goes elastically to max_strain
            _row(history, sign * eps_max, sigma1 * eps_max, eq, t0)
            eps = eps_max
            status = f"no element is loaded towards its threshold after {events} events"
            break
        eps_event = max(eps, 1.0 / flat[best])
        if eps_event > eps_max:
            _row(history, sign * eps_max, sigma1 * eps_max, eq, t0)
            eps = eps_max
            status = f"reached max_strain after {events} events"
            break
        if events >= scene.failure.max_cycles:
            status = f"stopped after {events} events (failure.max_cycles)"
            break
        events += 1
        eps = eps_event
        _row(history, sign * eps, sigma1 * eps, eq, t0)  # just before the break
        peak = max(peak, abs(sigma1 * eps))
        broken_step.reshape(-1)[best] = events
        model.break_slots(np.array([best]))
        _row(history, sign * eps, np.nan, eq, t0)  # just after: stress filled next solve
        history.n_broken[-1] += 1
        history.cycles[-1] = 1
        new = stabilise(model, grips, u1, sign)  # pinned nodes keep u1 at scale sign
        if not np.array_equal(new.fixed, constraints.fixed):
            factorisations += cache.factorisations
            cache = StiffnessCache(model, new)
        constraints = new
        if progress is not None:
            progress(events, scene.failure.max_cycles)
    u_final = u1 * eps  # u1 already points along the load
    if u_elastic is None:
        u_elastic = np.full_like(u1, np.nan)
        carrying = np.zeros(lattice.n_nodes, dtype=bool)
    return u_final, u_elastic, carrying, status, factorisations + cache.factorisations


def _row(history, strain, stress, eq, t0):
    history.strain.append(strain)
    history.stress.append(stress)
    history.elastic_stress.append(stress)
    history.n_broken.append(history.n_broken[-1])
    history.iterations.append(eq.iterations)
    history.cycles.append(0)
    history.residual.append(eq.residual)
    history.converged.append(True)
    history.wall_time.append(time.perf_counter() - t0)
