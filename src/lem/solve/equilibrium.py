"""Quasi-static equilibrium solvers (paper sec. 4, 4.1), for any element family.

Three methods behind one call signature, both warm-started from the previous state and both
reporting iterations, final residual and a converged flag:

* :func:`solve_cg` minimises the total potential energy (eq. 17) by nonlinear conjugate gradient
  (Polak-Ribiere+, restarts) with a safeguarded Newton line search on ``phi(t) = U(u + t d)``.
  Preconditioned by the factorised small-displacement stiffness, or plain as in the paper.
* :func:`solve_newton` minimises the same energy by Newton's method on its tangent stiffness,
  shifted until positive definite (a descent step at saddles and near-mechanisms), with the
  same line search: the exact-model solver that converges where NCG stalls.
* :func:`solve_linear` solves the small-displacement problem ``K_ff u_f = -K_fp u_p`` directly,
  on a factor kept current through breaks by low-rank updates (:mod:`lem.solve.updates`), and
  checks the residual: PCG on the same factor mops up any drift.

The residual is ``max |force on a free dof| / force_scale`` with ``force_scale`` the typical
element force ``k a |strain|`` (set by the caller), so ``tol`` means the same at every size;
moments count as forces at an arm of one spacing (``model.residual_weights``).
"""

from __future__ import annotations

import numpy as np

from ..outcomes import Outcome
from .constraints import Constraints, Equilibrium
from .factor import SHIFT_MAX, Factor, StiffnessCache, pardiso_library, regularised
from .updates import LinearSystem


def residual_norm(grad_free: np.ndarray, weights, force_scale: float) -> float:
    """Largest free-dof force (moments over a length: ``weights``, None for all ones) over
    ``force_scale``."""
    if not grad_free.size:
        return 0.0
    forces = grad_free if weights is None else grad_free * weights
    return float(np.max(np.abs(forces))) / force_scale


def free_weights(model, free: np.ndarray):
    """The model's residual weights on the free dofs (None: all ones)."""
    w = model.residual_weights()
    return None if w is None else w[free]


def solve_linear(model, constraints: Constraints, u0: np.ndarray, system: LinearSystem,
                 tol: float, force_scale: float, max_iter: int) -> Equilibrium:
    """Small-displacement equilibrium ``K_ff u_f = -K_fp u_p`` (``model.linear`` must be True):
    the system's direct solution at unit load, scaled; if the residual check finds that the
    updates drifted, PCG from it preconditioned by the same factor, then by a fresh one."""
    if not (np.array_equal(constraints.fixed, system.fixed)
            and np.array_equal(constraints.template, system.template)):
        raise ValueError("solve_linear: the constraints are not the system's (free set, template)")
    free = ~constraints.fixed
    weights = free_weights(model, free)
    x = constraints.scale * system.solution()
    load = getattr(model, "dead_load", None)  # lem.solve.loads: K_ff u_f = -K_fp u_p + f_f
    load_free = None if load is None else load.reshape(-1)[free]
    if load_free is not None:
        x = x + system.preconditioner().solve(load_free)
    iterations = 1
    for attempt in range(3):
        u = u0.reshape(-1).copy()
        u[constraints.fixed] = constraints.values[constraints.fixed]
        u[free] = x
        u = u.reshape(u0.shape)
        grad = np.empty_like(u)
        energy = model.energy_gradient(u, grad)
        res = residual_norm(grad.reshape(-1)[free], weights, force_scale)
        if res <= tol or attempt == 2:
            break
        if attempt == 1:
            system.refresh()  # the updated factor no longer solves well enough
        rhs = constraints.scale * system.unit_rhs
        if load_free is not None:
            rhs = rhs + load_free
        x, its, _ = _pcg(system.current(), rhs, x, system.preconditioner(), tol * force_scale,
                         max_iter if attempt else min(max_iter, 20))
        iterations += its
    if res <= tol:
        return Equilibrium(u, grad, energy, iterations, res, Outcome.CONVERGED, "converged")
    return Equilibrium(u, grad, energy, iterations, res, Outcome.RESIDUAL_ABOVE_TOL,
                       f"linear solve stopped at residual {res:.3g} > tol {tol:.3g}")


def _pcg(matrix, rhs, x0, factor, abs_tol: float, max_iter: int):
    """Preconditioned CG on ``matrix x = rhs`` to ``max |r| <= abs_tol``; (x, iterations, ok)."""
    x = x0.copy()
    r = rhs - matrix @ x
    if r.size == 0 or np.max(np.abs(r)) <= abs_tol:
        return x, 0, True
    z = factor.solve(r)
    p = z.copy()
    rz = r @ z
    for it in range(1, max_iter + 1):
        q = matrix @ p
        pq = p @ q
        if pq <= 0:
            return x, it, False
        a = rz / pq
        x += a * p
        r -= a * q
        if np.max(np.abs(r)) <= abs_tol:
            return x, it, True
        z = factor.solve(r)
        rz_new = r @ z
        p = z + (rz_new / rz) * p
        rz = rz_new
    return x, max_iter, False


def _start(model, constraints: Constraints, u0: np.ndarray, force_scale: float):
    """The exact-energy solvers' first state: ``u0`` with the prescribed values, its energy,
    gradient and residual (free mask by dof and by node, residual weights)."""
    free = ~constraints.fixed
    weights = free_weights(model, free)
    u = u0.copy()
    u.reshape(-1)[constraints.fixed] = constraints.values[constraints.fixed]
    grad = np.empty_like(u)
    energy = model.energy_gradient(u, grad)
    res = residual_norm(grad.reshape(-1)[free], weights, force_scale)
    return free, free.reshape(u0.shape), weights, u, grad, energy, res


def solve_cg(model, constraints: Constraints, u0: np.ndarray, cache: StiffnessCache | None,
             tol: float, force_scale: float, max_iter: int) -> Equilibrium:
    """Minimise the total potential energy (eq. 15, 17) by preconditioned nonlinear CG.

    ``cache`` gives the preconditioner (the factorised small-displacement stiffness, refreshed
    when too stale); ``None`` runs plain NCG as in the paper.
    """
    free, free_nodes, weights, u, grad, energy, res = _start(model, constraints, u0,
                                                             force_scale)
    g = np.where(free_nodes, grad, 0.0)
    if res <= tol:
        return Equilibrium(u, grad, energy, 0, res, Outcome.CONVERGED, "converged")

    def precondition(vec):
        if cache is None:
            return vec.copy()
        out = np.zeros_like(vec)
        out.reshape(-1)[free] = cache.preconditioner().solve(vec.reshape(-1)[free])
        return out

    z = precondition(g)
    d = -z
    gz = float(np.vdot(g, z))
    step = None
    stale_checks = 0
    for it in range(1, max_iter + 1):
        slope = float(np.vdot(g, d))
        t, ok_ls = _line_search(model, u, d, slope, step)
        if not ok_ls:
            if cache is not None and cache.stale and stale_checks == 0:
                cache.refresh()
                stale_checks += 1
                z = precondition(g)
                d = -z
                gz = float(np.vdot(g, z))
                continue
            return Equilibrium(u, grad, energy, it, res, Outcome.LINE_SEARCH_FAILED,
                               f"line search failed at residual {res:.3g}")
        step = t
        u += t * d
        energy_new = model.energy_gradient(u, grad)
        g = np.where(free_nodes, grad, 0.0)
        res = residual_norm(g.reshape(-1)[free], weights, force_scale)
        if res <= tol:
            return Equilibrium(u, grad, energy_new, it, res, Outcome.CONVERGED, "converged")
        if not np.isfinite(res):
            return Equilibrium(u, grad, energy_new, it, res, Outcome.NON_FINITE,
                               "diverged (non-finite forces)")
        if cache is not None and it % 50 == 0:
            if cache.stale:
                cache.refresh()  # a stale preconditioner costs more than a new factor
            elif it % 100 == 0 and cache.shift < SHIFT_MAX:
                cache.shift = min(SHIFT_MAX, cache.shift * 1e3)  # slow: mechanisms, see above
                cache.refresh()
        energy = energy_new
        z_new = precondition(g)
        gz_new = float(np.vdot(g, z_new))
        beta = max(0.0, (gz_new - float(np.vdot(g, z))) / gz) if gz > 0 else 0.0
        d = -z_new + beta * d
        if float(np.vdot(g, d)) >= 0.0:
            d = -z_new  # restart along the preconditioned steepest descent
        z, gz = z_new, gz_new
    return Equilibrium(u, grad, energy, max_iter, res, Outcome.ITERATION_LIMIT,
                       f"no convergence in {max_iter} iterations (residual {res:.3g})")


def _line_search(model, u, d, slope0: float, t_guess):
    """Safeguarded Newton on ``phi'(t) = 0`` along ``d`` (descent: ``phi'(0) = slope0 < 0``).

    Keeps a bracket [lo, hi] with ``phi'(lo) < 0 < phi'(hi)``; stops when
    ``|phi'(t)| <= 1e-3 |phi'(0)|``. Returns (t, ok).
    """
    if not slope0 < 0.0:
        return 0.0, False
    lo, hi = 0.0, np.inf
    d1, d2 = model.line_derivatives(u, d, 0.0)
    t = -d1 / d2 if d2 > 0 else (t_guess or 1.0)
    for _ in range(60):
        d1, d2 = model.line_derivatives(u, d, t)
        if not np.isfinite(d1):
            hi = t
            t = 0.5 * (lo + hi)
            continue
        if abs(d1) <= 1e-3 * abs(slope0):
            return t, True
        if d1 < 0:
            lo = t
        else:
            hi = t
        newton = t - d1 / d2 if d2 > 0 else np.nan
        if np.isfinite(hi):
            t = newton if lo < newton < hi else 0.5 * (lo + hi)
        else:
            t = newton if newton > t else 2.0 * t
    return t, lo > 0.0


# Shifts of the tangent (times its mean diagonal) tried in turn until it is positive definite.
# 0 first: at a stable minimum Newton is then exact and converges quadratically; 1e-10 is the
# small-displacement methods' residual stiffness, enough for the floppy mechanisms and loose
# pieces a crack leaves; larger shifts make the step tend to (scaled) steepest descent.
NEWTON_SHIFTS = (0.0, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 1.0)


def solve_newton(model, constraints: Constraints, u0: np.ndarray, tol: float,
                 force_scale: float, max_iter: int) -> Equilibrium:
    """Minimise the total potential energy (eq. 15, 17) by Newton's method.

    Each iteration factors the tangent stiffness ``H`` (the energy's Hessian on the free dofs)
    shifted to ``H + mu mean(diag H) I`` with the first ``mu`` of :data:`NEWTON_SHIFTS`, from
    one below the last that served, whose LDL^T factor has no negative or perturbed pivot
    (PARDISO's inertia; without it, the first that gives a descent step), then searches the
    energy along the step (:func:`_line_search`); a step cut below a quarter raises the next
    iteration's first shift by two (the quadratic model is poor: Levenberg-Marquardt's rule),
    a full one lowers it by one. Compressed, buckling or fragmented states
    whose near-mechanisms stall NCG get a descent step from the shift; near a stable minimum
    the shift returns to 0 and the convergence is quadratic.
    """
    free, free_nodes, weights, u, grad, energy, res = _start(model, constraints, u0,
                                                             force_scale)
    inertia = pardiso_library() is not None
    factor, start = None, 0
    for it in range(1, max_iter + 1):
        if res <= tol:
            return Equilibrium(u, grad, energy, it - 1, res, Outcome.CONVERGED, "converged")
        if not np.isfinite(res):
            return Equilibrium(u, grad, energy, it - 1, res, Outcome.NON_FINITE,
                               "diverged (non-finite forces)")
        g = grad.reshape(-1)[free]
        tangent = model.tangent_matrix(u, constraints.free_index)
        step = None
        for level in range(start, len(NEWTON_SHIFTS)):
            shifted = regularised(tangent, NEWTON_SHIFTS[level]) if level else tangent
            if factor is None:
                factor = Factor(shifted, it, indefinite=inertia, fixed_pattern=True)
            else:
                factor.refactor(shifted, it)
            if inertia and (factor.negative_eigenvalues or factor.perturbed_pivots):
                continue
            d = np.zeros_like(u)
            d.reshape(-1)[free] = -factor.solve(g)
            slope = float(np.vdot(np.where(free_nodes, grad, 0.0), d))
            if not np.isfinite(slope) or slope >= 0.0:
                continue
            t, ok = _line_search(model, u, d, slope, 1.0)
            if ok:
                step = t * d
                break
        # trust in the quadratic model, as Levenberg-Marquardt: a step the line search cut
        # short (near-mechanisms) starts the next iteration two shifts higher; a full step
        # one lower
        if step is not None:
            start = min(level + 2, len(NEWTON_SHIFTS) - 1) if t < 0.25 else \
                (max(level - 1, 0) if t > 0.75 else level)
        if step is None:
            return Equilibrium(u, grad, energy, it, res, Outcome.NO_DESCENT,
                               f"Newton found no descent step at residual {res:.3g}")
        u += step
        energy = model.energy_gradient(u, grad)
        res = residual_norm(grad.reshape(-1)[free], weights, force_scale)
    if res <= tol:
        return Equilibrium(u, grad, energy, max_iter, res, Outcome.CONVERGED, "converged")
    return Equilibrium(u, grad, energy, max_iter, res, Outcome.ITERATION_LIMIT,
                       f"no convergence in {max_iter} Newton iterations (residual {res:.3g})")
