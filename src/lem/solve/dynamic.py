"""Damped explicit dynamics to rest (the DEM-like alternative of sec. 4)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..outcomes import Outcome
from .constraints import Constraints, Equilibrium
from .equilibrium import free_weights, residual_norm
from .factor import StiffnessCache


def critical_time_step(matrix: sp.csr_matrix, masses: np.ndarray | None = None) -> float:
    """Stability limit ``2 / omega_max`` of explicit dynamics, from the Gershgorin bound on
    ``M^-1 K``, ``omega_max^2 <= max_i sum_j |K_ij| / m_i`` (so it errs on the safe side)."""
    if matrix.shape[0] == 0:
        return 1.0
    rows = np.asarray(abs(matrix).sum(axis=1)).ravel()
    bound = float((rows / (1.0 if masses is None else masses)).max())
    return 2.0 / np.sqrt(bound) if bound > 0 else 1.0


def solve_dynamic(model, constraints: Constraints, u0: np.ndarray, cache: StiffnessCache,
                  tol: float, force_scale: float, max_iter: int, time_step: float,
                  damping: float, spacing: float) -> Equilibrium:
    """Damped explicit dynamics to rest, as in DEM (sec. 4): FIRE (Bitzek et al., PRL 97,
    170201, 2006) on the geometrically exact energy, unit nodal masses and the family's
    rotational inertia (``model.masses``).

    ``time_step`` is the initial step in units of the critical step ``2/omega_max`` (FIRE may
    grow it to 10x, and halves it whenever the motion goes uphill); ``damping`` is FIRE's
    velocity-mixing ``alpha_start``. Beyond the stability limit the integration blows up: a
    node leaping more than a quarter spacing in one step, or the energy exploding, stops the
    solve as diverged (an unstable run can otherwise settle in a folded lattice, a stationary
    point of eq. 15 with inverted cells: a wrong answer that looks converged).
    """
    free = ~constraints.fixed
    free_nodes = free.reshape(u0.shape)
    weights = free_weights(model, free)
    masses = model.masses()
    inverse_mass = None if masses is None else (1.0 / masses).reshape(u0.shape)
    lengths = model.length_dofs
    u = u0.copy()
    u.reshape(-1)[constraints.fixed] = constraints.values[constraints.fixed]
    dt_c = critical_time_step(cache.current(), None if masses is None else masses[free])
    dt = time_step * dt_c
    dt_max = 10.0 * dt
    alpha, n_pos = damping, 0
    grad = np.empty_like(u)
    energy = model.energy_gradient(u, grad)
    e_start = max(energy, 1e-300)
    force = np.where(free_nodes, -grad, 0.0)
    v = np.zeros_like(u)
    res = residual_norm(force.reshape(-1)[free], weights, force_scale)
    for it in range(1, max_iter + 1):
        if res <= tol:
            return Equilibrium(u, grad, energy, it - 1, res, Outcome.CONVERGED, "converged")
        power = float(np.vdot(force, v))
        if power > 0.0:
            fn = np.linalg.norm(force)
            v = (1.0 - alpha) * v + alpha * np.linalg.norm(v) * force / fn
            if n_pos > 5:
                dt = min(1.1 * dt, dt_max)
                alpha *= 0.99
            n_pos += 1
        else:
            v[:] = 0.0
            dt *= 0.5
            alpha, n_pos = damping, 0
        v += dt * force if inverse_mass is None else dt * force * inverse_mass  # semi-implicit
        jump = dt * float(np.abs(v[:, :lengths]).max()) if lengths else 0.0
        if jump > 0.25 * spacing:  # explicit integration blew up: nodes leap across cells
            return Equilibrium(u, grad, energy, it, res, Outcome.DIVERGED,
                               f"diverged: a node moved {jump:.3g} in one step (> a/4); "
                               f"time_step {time_step:g} x critical is beyond the stability "
                               "limit")
        u += dt * v
        energy = model.energy_gradient(u, grad)
        force = np.where(free_nodes, -grad, 0.0)
        res = residual_norm(force.reshape(-1)[free], weights, force_scale)
        if not np.isfinite(energy) or energy > 1e12 * e_start:
            return Equilibrium(u, grad, energy, it, res, Outcome.DIVERGED,
                               f"diverged: energy grew {energy / e_start:.3g}-fold "
                               f"(time_step {time_step:g} x critical)")
    if res <= tol:
        return Equilibrium(u, grad, energy, max_iter, res, Outcome.CONVERGED, "converged")
    return Equilibrium(u, grad, energy, max_iter, res, Outcome.ITERATION_LIMIT,
                       f"no convergence in {max_iter} iterations (residual {res:.3g})")
