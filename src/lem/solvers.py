"""Quasi-static equilibrium solvers (paper sec. 4, 4.1).

Two methods behind one call signature, both warm-started from the previous state and both
reporting iterations, final residual and a converged flag:

* :func:`solve_cg` minimises the total potential energy (eq. 17) by nonlinear conjugate gradient
  (Polak-Ribiere+, restarts) with a safeguarded Newton line search on ``phi(t) = U(u + t d)``.
  Preconditioned by the factorised small-displacement stiffness, or plain as in the paper.
* :func:`solve_linear` solves the small-displacement problem ``K_ff u_f = -K_fp u_p`` by
  conjugate gradient preconditioned with a (possibly stale) sparse Cholesky factor: right after a
  factorisation it converges in one or two iterations; after elements break, the old factor
  still preconditions well, and is refreshed when iterations pile up.

The residual is ``max |force on a free dof| / force_scale`` with ``force_scale`` the typical
element force ``k a |strain|`` (set by the caller), so ``tol`` means the same at every size.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


@dataclass(frozen=True)
class Constraints:
    """Dirichlet conditions on the flat dof vector (dof ``2 i + c`` of node ``i``): the imposed
    displacement is ``scale * template`` on the fixed dofs (``scale`` = imposed strain)."""

    fixed: np.ndarray  # (n_dofs,) bool
    template: np.ndarray  # (n_dofs,) imposed displacement per unit scale (read where fixed)
    scale: float = 0.0

    @property
    def values(self) -> np.ndarray:
        return self.scale * self.template

    @property
    def free_index(self) -> np.ndarray:
        idx = np.full(self.fixed.size, -1, dtype=np.int64)
        free = ~self.fixed
        idx[free] = np.arange(int(free.sum()))
        return idx


@dataclass(frozen=True)
class Equilibrium:
    """Outcome of one equilibrium: the state and how it was reached."""

    u: np.ndarray  # (N, 2)
    grad: np.ndarray  # (N, 2) energy gradient = force the supports exert on each node
    energy: float
    iterations: int
    residual: float
    converged: bool
    message: str


class Factor:
    """Sparse Cholesky factor of an SPD matrix (MKL PARDISO where available, else SuperLU).

    Keeps only the factor; ``version`` records which model state it was made from.
    """

    def __init__(self, matrix: sp.csr_matrix, version: int, indefinite: bool = False):
        self.version = version
        self.n = matrix.shape[0]
        self._mtype = -2 if indefinite else 2  # PARDISO: real symmetric indefinite / SPD
        self._pardiso = _pardiso_library()
        if self._pardiso is not None and self.n > 0:
            self._init_pardiso(sp.triu(matrix, format="csr"))
        else:
            self._pardiso = None
            self._lu = spla.splu(matrix.tocsc()) if self.n > 0 else None

    def _init_pardiso(self, upper: sp.csr_matrix) -> None:
        upper.sort_indices()
        self._pt = np.zeros(64, dtype=np.int64)
        self._iparm = np.zeros(64, dtype=np.int32)
        self._iparm[0] = 1  # user iparm
        self._iparm[1] = 3  # parallel nested dissection
        self._iparm[9] = 13  # pivot perturbation 1e-13
        self._iparm[34] = 1  # zero-based indices
        self._data = np.ascontiguousarray(upper.data, dtype=np.float64)
        self._ia = upper.indptr.astype(np.int32)
        self._ja = upper.indices.astype(np.int32)
        dummy = np.zeros(self.n)
        self._call(12, dummy, dummy.copy())

    def _call(self, phase: int, b: np.ndarray, x: np.ndarray) -> None:
        P = ctypes.POINTER
        err = ctypes.c_int32(0)
        one = ctypes.c_int32(1)
        self._pardiso(
            self._pt.ctypes.data_as(P(ctypes.c_int64)), ctypes.byref(one), ctypes.byref(one),
            ctypes.byref(ctypes.c_int32(self._mtype)), ctypes.byref(ctypes.c_int32(phase)),
            ctypes.byref(ctypes.c_int32(self.n)), self._data.ctypes.data_as(P(ctypes.c_double)),
            self._ia.ctypes.data_as(P(ctypes.c_int32)), self._ja.ctypes.data_as(P(ctypes.c_int32)),
            None, ctypes.byref(one), self._iparm.ctypes.data_as(P(ctypes.c_int32)),
            ctypes.byref(ctypes.c_int32(0)), b.ctypes.data_as(P(ctypes.c_double)),
            x.ctypes.data_as(P(ctypes.c_double)), ctypes.byref(err))
        if err.value != 0:
            raise np.linalg.LinAlgError(f"PARDISO phase {phase} failed with error {err.value}")

    @property
    def negative_eigenvalues(self) -> int:
        """Negative eigenvalues of the matrix (Sylvester's inertia of the LDL^T factor; only
        for ``indefinite=True`` with PARDISO)."""
        if self._mtype != -2 or self._pardiso is None:
            raise ValueError("inertia needs Factor(..., indefinite=True) with PARDISO")
        return int(self._iparm[22])

    def solve(self, b: np.ndarray) -> np.ndarray:
        if self.n == 0:
            return np.zeros(0)
        if self._pardiso is None:
            return self._lu.solve(b)
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        # The triangular solves are memory-bound and short: one thread is faster than two,
        # whose OpenMP hand-off and spin-waiting also slow the numpy work between solves
        # (measured: 2.4x on a 64x64 fracture run). Factorisation keeps every thread.
        previous = _MKL_THREADS_LOCAL[0](1) if _MKL_THREADS_LOCAL else None
        try:
            self._call(33, b, x)
        finally:
            if previous is not None:
                _MKL_THREADS_LOCAL[0](previous)
        return x

    def __del__(self):
        if getattr(self, "_pardiso", None) is not None:
            try:
                self._call(-1, np.zeros(1), np.zeros(1))
            except Exception:  # interpreter shutdown: nothing left to free
                pass


# Preconditioner shift: tiny for the linear PCG (the load is consistent with the floppy modes,
# CG never excites them). NCG escalates it when mechanisms (slack chains left by cracks) make
# the near-singular preconditioner throw huge steps along them: measured on a 20x20 fracture run,
# shift 1e-10 stalls, 1e-3 converges (docs/solvers.md).
SHIFT_LINEAR = 1e-10
SHIFT_MAX = 1e-3
STALE_BUDGET = 30  # CG iterations a stale factor may cost before it is refreshed

_PARDISO = []
_MKL_THREADS_LOCAL = []


def _pardiso_library():
    """MKL's ``pardiso`` entry point through pypardiso's loader, or None."""
    if not _PARDISO:
        try:
            import pypardiso

            solver = pypardiso.PyPardisoSolver()
            _PARDISO.append(solver._mkl_pardiso)
            _MKL_THREADS_LOCAL.append(solver.libmkl.MKL_Set_Num_Threads_Local)
        except Exception:  # no MKL on this platform: SuperLU fallback
            _PARDISO.append(None)
    return _PARDISO[0]


def regularised(matrix: sp.csr_matrix, delta: float) -> sp.csr_matrix:
    """``K + delta mean(diag K) I``: SPD even with floppy modes (whose load is zero); used only
    as a preconditioner, so ``delta`` trades speed, never accuracy."""
    diag = matrix.diagonal()
    scale = float(diag[diag > 0].mean()) if np.any(diag > 0) else 1.0
    return (matrix + sp.identity(matrix.shape[0], format="csr") * (delta * scale)).tocsr()


class StiffnessCache:
    """The small-displacement stiffness of the current model state and its factor.

    The matrix is rebuilt when the model's ``version`` changes (an element broke); the factor is
    rebuilt on request (``refresh``) so that a stale factor can keep preconditioning.
    """

    def __init__(self, model, constraints: Constraints):
        self.model = model
        self.template = constraints.template
        self.free_index = constraints.free_index
        self.matrix = None
        self.unit_rhs = None
        self.version = -1
        self.factor: Factor | None = None
        self.factorisations = 0
        self.stale_cost = 0
        self.shift = SHIFT_LINEAR

    def current(self) -> sp.csr_matrix:
        if self.version != self.model.version:
            self.matrix, self.unit_rhs = self.model.stiffness_matrix(self.free_index,
                                                                     self.template)
            self.version = self.model.version
        return self.matrix

    def refresh(self) -> Factor:
        self.factor = Factor(regularised(self.current(), self.shift), self.model.version)
        self.stale_cost = 0
        self.factorisations += 1
        return self.factor

    @property
    def stale(self) -> bool:
        """A factor exists but was made before the last change of the model."""
        return self.factor is not None and self.factor.version != self.model.version

    def charge_stale(self, iterations: int) -> None:
        """Refactor policy ('ski rental'): once the CG iterations a stale factor has cost exceed
        what a new factorisation costs, drop it for a fresh one. The price of a factorisation is
        a fixed STALE_BUDGET iterations (measured ratio of factor to solve time on 64^2-128^2
        lattices), not a clock reading: the same scene must give the same result, bit for bit."""
        if self.stale:
            self.stale_cost += iterations
            if self.stale_cost > STALE_BUDGET:
                self.factor = None

    def preconditioner(self) -> Factor:
        if self.factor is None:
            self.refresh()
        return self.factor


def _residual(grad_free: np.ndarray, force_scale: float) -> float:
    return float(np.max(np.abs(grad_free))) / force_scale if grad_free.size else 0.0


def solve_linear(model, constraints: Constraints, u0: np.ndarray, cache: StiffnessCache,
                 tol: float, force_scale: float, max_iter: int) -> Equilibrium:
    """Small-displacement equilibrium ``K_ff u_f = -K_fp u_p`` (``model.linear`` must be True)."""
    free = ~constraints.fixed
    matrix = cache.current()
    rhs = constraints.scale * cache.unit_rhs
    iterations = 0
    for attempt in range(2):
        factor = cache.preconditioner()
        x, its, ok = _pcg(matrix, rhs, u0.reshape(-1)[free], factor, tol * force_scale,
                          max_iter if attempt else min(max_iter, 50))
        iterations += its
        cache.charge_stale(its)
        if ok or factor.version == model.version:
            break
        cache.refresh()  # stale factor no longer preconditions well enough
    u = u0.reshape(-1).copy()
    u[constraints.fixed] = constraints.values[constraints.fixed]
    u[free] = x
    u = u.reshape(-1, 2)
    grad = np.empty_like(u)
    energy = model.energy_gradient(u, grad)
    res = _residual(grad.reshape(-1)[free], force_scale)
    ok = res <= tol
    msg = "converged" if ok else f"linear solve stopped at residual {res:.3g} > tol {tol:.3g}"
    return Equilibrium(u, grad, energy, iterations, res, ok, msg)


def _pcg(matrix, rhs, x0, factor: Factor, abs_tol: float, max_iter: int):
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


def solve_cg(model, constraints: Constraints, u0: np.ndarray, cache: StiffnessCache | None,
             tol: float, force_scale: float, max_iter: int) -> Equilibrium:
    """Minimise the total potential energy (eq. 15, 17) by preconditioned nonlinear CG.

    ``cache`` gives the preconditioner (the factorised small-displacement stiffness, refreshed
    when too stale); ``None`` runs plain NCG as in the paper.
    """
    free = ~constraints.fixed
    free_nodes = free.reshape(-1, 2)
    u = u0.copy()
    uf = u.reshape(-1)
    uf[constraints.fixed] = constraints.values[constraints.fixed]
    grad = np.empty_like(u)
    energy = model.energy_gradient(u, grad)
    g = np.where(free_nodes, grad, 0.0)
    res = _residual(g.reshape(-1)[free], force_scale)
    if res <= tol:
        return Equilibrium(u, grad, energy, 0, res, True, "converged")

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
            return Equilibrium(u, grad, energy, it, res, False,
                               f"line search failed at residual {res:.3g}")
        step = t
        u += t * d
        energy_new = model.energy_gradient(u, grad)
        g = np.where(free_nodes, grad, 0.0)
        res = _residual(g.reshape(-1)[free], force_scale)
        if res <= tol:
            return Equilibrium(u, grad, energy_new, it, res, True, "converged")
        if not np.isfinite(res):
            return Equilibrium(u, grad, energy_new, it, res, False, "diverged (non-finite forces)")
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
    return Equilibrium(u, grad, energy, max_iter, res, False,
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


def negative_curvature(matrix: sp.csr_matrix, tol: float) -> int:
    """Number of eigenvalues of a symmetric matrix below ``-tol * mean(diag)`` (PARDISO's LDL^T
    inertia, shifted; without MKL, 0 or 1 from the smallest eigenvalue by Lanczos)."""
    if matrix.shape[0] == 0:
        return 0
    diag = matrix.diagonal()
    shift = tol * float(np.abs(diag).mean())
    shifted = (matrix + sp.identity(matrix.shape[0], format="csr") * shift).tocsr()
    if _pardiso_library() is not None:
        return Factor(shifted, -1, indefinite=True).negative_eigenvalues
    low = spla.eigsh(shifted, k=1, which="SA", return_eigenvectors=False)[0]
    return int(low < 0)


def lowest_mode(matrix: sp.csr_matrix, preconditioner: Factor, seed: int = 0) -> np.ndarray:
    """Eigenvector of the smallest eigenvalue (LOBPCG, preconditioned by the factor of the
    small-displacement stiffness; the start vector from a seeded generator)."""
    start = np.random.default_rng(seed).standard_normal((matrix.shape[0], 1))
    op = spla.LinearOperator(matrix.shape, matvec=preconditioner.solve, dtype=float)
    _, vec = spla.lobpcg(matrix, start, M=op, largest=False, tol=1e-6, maxiter=500)
    return vec[:, 0]


def critical_time_step(matrix: sp.csr_matrix) -> float:
    """Stability limit ``2 / omega_max`` of explicit dynamics with unit nodal masses, from the
    Gershgorin bound ``omega_max^2 <= max_i sum_j |K_ij|`` (so it errs on the safe side)."""
    if matrix.shape[0] == 0:
        return 1.0
    bound = float(abs(matrix).sum(axis=1).max())
    return 2.0 / np.sqrt(bound) if bound > 0 else 1.0


def solve_dynamic(model, constraints: Constraints, u0: np.ndarray, cache: StiffnessCache,
                  tol: float, force_scale: float, max_iter: int, time_step: float,
                  damping: float, spacing: float) -> Equilibrium:
    """Damped explicit dynamics to rest, as in DEM (sec. 4): FIRE (Bitzek et al., PRL 97,
    170201, 2006) with unit nodal masses on the geometrically exact energy.

    ``time_step`` is the initial step in units of the critical step ``2/omega_max`` (FIRE may
    grow it to 10x, and halves it whenever the motion goes uphill); ``damping`` is FIRE's
    velocity-mixing ``alpha_start``. Beyond the stability limit the integration blows up: a
    node leaping more than a quarter spacing in one step, or the energy exploding, stops the
    solve as diverged (an unstable run can otherwise settle in a folded lattice, a stationary
    point of eq. 15 with inverted cells: a wrong answer that looks converged).
    """
    free = ~constraints.fixed
    free_nodes = free.reshape(-1, 2)
    u = u0.copy()
    u.reshape(-1)[constraints.fixed] = constraints.values[constraints.fixed]
    dt_c = critical_time_step(cache.current())
    dt = time_step * dt_c
    dt_max = 10.0 * dt
    alpha, n_pos = damping, 0
    grad = np.empty_like(u)
    energy = model.energy_gradient(u, grad)
    e_start = max(energy, 1e-300)
    force = np.where(free_nodes, -grad, 0.0)
    v = np.zeros_like(u)
    res = _residual(force.reshape(-1)[free], force_scale)
    for it in range(1, max_iter + 1):
        if res <= tol:
            return Equilibrium(u, grad, energy, it - 1, res, True, "converged")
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
        v += dt * force  # semi-implicit Euler, unit masses
        jump = dt * float(np.abs(v).max())
        if jump > 0.25 * spacing:  # explicit integration blew up: nodes leap across cells
            return Equilibrium(u, grad, energy, it, res, False,
                               f"diverged: a node moved {jump:.3g} in one step (> a/4); "
                               f"time_step {time_step:g} x critical is beyond the stability "
                               "limit")
        u += dt * v
        energy = model.energy_gradient(u, grad)
        force = np.where(free_nodes, -grad, 0.0)
        res = _residual(force.reshape(-1)[free], force_scale)
        if not np.isfinite(energy) or energy > 1e12 * e_start:
            return Equilibrium(u, grad, energy, it, res, False,
                               f"diverged: energy grew {energy / e_start:.3g}-fold "
                               f"(time_step {time_step:g} x critical)")
    if res <= tol:
        return Equilibrium(u, grad, energy, max_iter, res, True, "converged")
    return Equilibrium(u, grad, energy, max_iter, res, False,
                       f"no convergence in {max_iter} iterations (residual {res:.3g})")
