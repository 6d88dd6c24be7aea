"""The small-displacement system of a whole fracture run on one factor (sec. 4, 4.3).

A broken element keeps ``residual`` (solver.residual_stiffness, default 1e-10) of its
stiffness, so the stiffness keeps its structure and its free set from the first step to the
last, and stays definite without re-pinning dangling nodes or loose pieces; the cost is an
error of order ``residual`` against exact deletion (tests/test_updates.py measures it).

Breaking elements changes the stiffness by a low-rank term: an element's block has rank 1
(spring, fuse) or 3 (beam), ``dK = (w_new - w_old) sum_r lambda_r v_r v_r^T``.
:class:`LowRankFactor` keeps ``K = A + U diag(mu) U^T`` on a factor of ``A`` by the
Sherman-Morrison-Woodbury identity, with the columns ``W = A^-1 U`` and the capacitance
``C = diag(1/mu) + U^T W``. The right-hand side of the prescribed grips,
``b = -K_fp u_p``, changes in the span of the same columns, so the solution at unit load
costs one product with ``W`` and no solve: each break costs one solve (its new columns, all
in one pass over the factor) plus that product, which grows with the number of columns.
:class:`LinearSystem` decides when a numerical refactorisation (the analysis kept: PARDISO
phase 22) is cheaper, by the ski-rental rule: the extra cost of the updates is accumulated
and the factor is bought again once it reaches the price of a factorisation.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numba import njit

from .constraints import Constraints
from .factor import SHIFT_MAX, Factor, regularised

# Price of a numerical refactorisation in solves with the same factor (PARDISO phase 22 over
# phase 33 at one right-hand side, both on every thread; measured 19 at 256^2:
# python benchmarks/bench_updates.py).
FACTOR_SOLVES = 19.0
# Diagonal shift of the factored matrix, over its mean diagonal, when it is needed: mechanisms
# of the small-displacement model (a node between two collinear springs, hinged quadrilaterals
# left by lattice.beta) make the stiffness singular though the load never reaches them, and the
# Cholesky factor meets a zero pivot. The first factorisation is unshifted (exact); on a
# non-positive pivot the shift starts at SHIFT_FIXED and grows x100 (to SHIFT_MAX). A shifted
# factor solves K + shift I: the residual check then finds up to ~1e-7 after cracks (128^2) and
# one PCG iteration on the same factor repairs it.
SHIFT_FIXED = 1e-12
# Eigenvalues of an element block below this fraction of its largest are its rigid modes.
RANK_TOL = 1e-12


@njit(cache=True)
def _combine(x, W, m, y):
    """``x + W[:, :m] @ y`` in one thread (numpy's BLAS would leave its threads spinning
    against PARDISO's: the next solve measured 24 instead of 14 ms at 256^2), four columns at
    a pass over the result: a quarter of its memory traffic (25 % faster at 2 M rows), each
    entry summing its columns in order as a column-by-column loop would (bit for bit)."""
    out = x.copy()
    n = out.size
    j = 0
    while j + 4 <= m:
        c0, c1, c2, c3 = y[j], y[j + 1], y[j + 2], y[j + 3]
        for i in range(n):
            out[i] = out[i] + W[i, j] * c0 + W[i, j + 1] * c1 + W[i, j + 2] * c2 + W[i, j + 3] * c3
        j += 4
    while j < m:
        c = y[j]
        for i in range(n):
            out[i] += W[i, j] * c
        j += 1
    return out


class LowRankFactor:
    """``K^-1`` of ``K = A + U diag(mu) U^T`` from a factor of ``A`` (Woodbury).

    Each column of ``U`` has a few entries (an element's free dofs): stored as ``rows`` (index
    ``n`` marks a prescribed dof, where the entry is 0) and ``vals``. ``x0 = A^-1 b0`` is the
    solution for the right-hand side ``b0`` the factor was made with; the current right-hand
    side is ``b0 + U c``.
    """

    def __init__(self, factor: Factor, rhs0: np.ndarray):
        self.base = factor
        self.n = factor.n
        self.x0 = factor.solve(rhs0)
        self._x0_ext = np.append(self.x0, 0.0)  # index n: a prescribed dof's zero entry
        self.m = 0
        self.W = np.empty((self.n, 0), order="F")
        self._rhs = np.zeros((self.n, 1), order="F")  # the new columns' right-hand sides
        self.rows = np.empty((0, 0), dtype=np.int64)
        self.vals = np.empty((0, 0))
        self.mu = np.empty(0)
        self.c = np.empty(0)
        self.P = np.empty((0, 0))  # U^T W
        self.ux0 = np.empty(0)  # U^T x0, grown with the columns
        self._capacitance = None

    def _ut(self, y: np.ndarray) -> np.ndarray:
        """``U^T y`` for y (n,) or (n, k) (a prescribed dof's index n has a zero entry)."""
        safe = np.minimum(self.rows, self.n - 1)
        return np.einsum("mq,mq...->m...", self.vals, y[safe])

    def add(self, rows: np.ndarray, vals: np.ndarray, mu: np.ndarray, c: np.ndarray) -> None:
        """Append k rank-1 terms ``mu_j u_j u_j^T`` (u_j from ``rows``/``vals``, (k, q)) and
        their right-hand-side coefficients ``c`` (k,): one solve with k right-hand sides,
        straight into the new columns of ``W``."""
        k = rows.shape[0]
        if self.W.shape[1] < self.m + k:  # grow by doubling, columns contiguous
            grown = np.empty((self.n, max(2 * self.W.shape[1], self.m + k, 8)), order="F")
            grown[:, :self.m] = self.W[:, :self.m]
            self.W = grown
        if self._rhs.shape[1] < k:
            self._rhs = np.zeros((self.n, k), order="F")
        rhs = self._rhs[:, :k]  # all zeros between calls
        free = rows < self.n  # index n: a prescribed dof, no entry
        cols = np.broadcast_to(np.arange(k)[:, None], rows.shape)
        np.add.at(rhs, (rows[free], cols[free]), vals[free])
        w_new = self.W[:, self.m:self.m + k]
        self.base.solve_into(rhs, w_new)
        rhs[rows[free], cols[free]] = 0.0
        old = self.m
        self.rows = rows.copy() if not old else np.concatenate([self.rows, rows])
        self.vals = vals.copy() if not old else np.concatenate([self.vals, vals])
        self.mu = np.concatenate([self.mu, mu])
        self.c = np.concatenate([self.c, c])
        self.ux0 = np.concatenate([self.ux0, np.einsum("kq,kq->k", vals, self._x0_ext[rows])])
        self.m = old + k
        P = np.empty((self.m, self.m))
        P[:old, :old] = self.P
        P[:, old:] = self._ut(w_new)  # U^T W_new, every row
        P[old:, :old] = P[:old, old:].T  # symmetric: U_new^T W_old = (U_old^T W_new)^T
        self.P = P
        self._capacitance = None

    def _solve_capacitance(self, r: np.ndarray) -> np.ndarray:
        if self._capacitance is None:
            self._capacitance = np.diag(1.0 / self.mu) + 0.5 * (self.P + self.P.T)
        return np.linalg.solve(self._capacitance, r)

    def solution(self) -> np.ndarray:
        """``K^-1 (b0 + U c)``: ``x0 + W (c - C^-1 (U^T x0 + P c))``, no solve."""
        if not self.m:
            return self.x0.copy()
        y = self.c - self._solve_capacitance(self.ux0 + self.P @ self.c)
        return _combine(self.x0, self.W, self.m, y)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``K^-1 b`` for any b: one solve with the factor of A and the correction."""
        z = self.base.solve(b)
        if not self.m:
            return z
        return _combine(z, self.W, self.m, -self._solve_capacitance(self._ut(z)))


class LinearSystem:
    """The small-displacement stiffness on a fixed free set and its factor, kept current
    through breaks by low-rank updates or numerical refactorisations (ski rental).

    Changes of the model's element weights (breaks) are picked up at the next
    :meth:`solution`, which is ``K^-1 b`` at unit load for the current state, to round-off.
    """

    def __init__(self, model, constraints: Constraints, analysis: Factor | None = None,
                 order: np.ndarray | None = None):
        """``analysis``: a factor of a matrix of this system's structure (another point's, on
        the same network: lem.drive.sample.SampleCache) whose ordering and symbolic analysis
        the first factorisation reuses; ``order``: the free dofs in the order to eliminate
        them (lem.geometry.ordering), else PARDISO's own."""
        self.model = model
        self._analysis = analysis
        self._order = order
        self.template = constraints.template
        self.fixed = constraints.fixed
        self.free_index = constraints.free_index
        self.factor: LowRankFactor | None = None
        self.shift = 0.0
        self.factorisations = 0
        self.updates = 0  # rank-1 terms added to a factor
        self.rent = 0.0  # extra cost of the updates since the last factorisation, in solves
        self._matrix = None
        self._matrix_version = -1
        self.version = model.version
        self._weights = model.weights.copy()
        # broken-element counts at the last factorisation, then at each update since: what
        # brings a fresh system to this one's factor, operation for operation (restore)
        self._replay: list[int] = []

    def current(self) -> sp.csr_matrix:
        """The stiffness of the model's current state on the free dofs (assembled on demand)."""
        if self._matrix_version != self.model.version:
            self._matrix, self._rhs = self.model.stiffness_matrix(self.free_index, self.template)
            self._matrix_version = self.model.version
        return self._matrix

    @property
    def unit_rhs(self) -> np.ndarray:
        self.current()
        return self._rhs

    def refresh(self) -> LowRankFactor:
        """Factor the current stiffness: numerically only after the first time."""
        version = self.model.version
        while True:
            matrix = regularised(self.current(), self.shift)
            try:
                if self.factor is None and self._analysis is not None:
                    base, self._analysis = self._analysis, None
                    try:
                        base.refactor(matrix, version)
                    except ValueError:  # another structure after all: analyse afresh
                        base = Factor(matrix, version, fixed_pattern=True, order=self._order)
                elif self.factor is None:
                    base = Factor(matrix, version, fixed_pattern=True, order=self._order)
                else:
                    base = self.factor.base
                    base.refactor(matrix, version)
                break
            except np.linalg.LinAlgError:  # a non-positive pivot: a mechanism the shift missed
                if self.shift >= SHIFT_MAX:
                    raise
                self.shift = min(SHIFT_MAX, self.shift * 100.0) if self.shift else SHIFT_FIXED
                self.factor = None  # analyse again
        self.factor = LowRankFactor(base, self._rhs)
        self.factorisations += 1
        self.rent = 0.0
        self.version = version
        self._weights = self.model.weights.copy()
        self._replay = [broken_count(self.model)]
        return self.factor

    def preconditioner(self) -> LowRankFactor:
        """The factor of the current state (made if there is none)."""
        if self.factor is None or self.version != self.model.version:
            self.update()
        return self.factor

    def update(self) -> None:
        """Bring the factor to the model's current weights: the changed elements as low-rank
        terms, or a refactorisation once the updates have cost as much as one (ski rental)."""
        if self.factor is None:
            self.refresh()
            return
        weights = self.model.weights
        changed = np.flatnonzero(weights != self._weights)
        if not changed.size:
            self.version = self.model.version
            return
        terms = self._terms(changed, weights[changed] - self._weights[changed])
        f = self.factor
        k = terms[0].shape[0]
        # a fresh factor also costs one solve per event; the updates cost k solves and a
        # product with all m + k columns at the next solution (8 n (m+k) bytes against the
        # 24 fill bytes of a solve)
        excess = k - 1 + (f.m + k) * f.n / (3.0 * max(f.base.fill, 1))
        if self.rent + excess > FACTOR_SOLVES:
            self.refresh()
            return
        self.rent += excess
        f.add(*terms)
        self.updates += k
        self.version = self.model.version
        self._weights[changed] = weights[changed]
        self._replay.append(broken_count(self.model))

    def _terms(self, elements, dw):
        """Rank-1 terms of ``sum_e dw_e K_e`` on the free dofs: rows, values, mu and the
        right-hand-side coefficient ``c = -mu v_p . u_p`` of the prescribed part."""
        model = self.model
        d = model.dofs
        blocks = model.element_stiffness(elements)
        lam, vec = np.linalg.eigh(blocks)  # (k, 2d), (k, 2d, 2d)
        keep = lam > RANK_TOL * lam.max(axis=1, keepdims=True)
        which, mode = np.nonzero(keep)
        v = vec[which, :, mode]  # (t, 2d)
        mu = dw[which] * lam[which, mode]
        nodes = np.stack([model.node_i[elements], model.node_j[elements]], axis=1)[which]
        dofs = (d * nodes[:, :, None] + np.arange(d)).reshape(len(which), 2 * d)
        index = self.free_index[dofs]
        prescribed = index < 0
        c = -mu * np.sum(np.where(prescribed, v * self.template[dofs], 0.0), axis=1)
        rows = np.where(prescribed, self.factor.n, index)
        vals = np.where(prescribed, 0.0, v)
        return rows, vals, mu, c

    def solution(self) -> np.ndarray:
        """``K^-1 b`` at unit load on the free dofs, for the current state."""
        return self.preconditioner().solution()

    def analysed_factor(self) -> Factor | None:
        """The factor whose analysis another system of the same structure may reuse."""
        return None if self.factor is None else self.factor.base

    def snapshot(self) -> dict:
        """What :meth:`restore` needs to rebuild this factor bit for bit (a checkpoint): the
        shift, the counters, and the broken counts of the operations since the last
        factorisation (the low-rank columns themselves, n x m, are not stored)."""
        return {"replay": np.asarray(self._replay, dtype=np.int64), "shift": self.shift,
                "factorisations": self.factorisations, "updates": self.updates}

    def restore(self, state: dict, break_to) -> None:
        """Redo, on a fresh system of the same model, the last factorisation and the updates
        since (``break_to(count)`` breaks the model's elements up to that count, in the
        run's order): the same operations on the same values, so the same factor."""
        counts = [int(c) for c in state["replay"]]
        if counts:
            break_to(counts[0])
            self.shift = float(state["shift"])
            self.factor = None
            self.refresh()
            for count in counts[1:]:
                break_to(count)
                self.update()
        self.factorisations = int(state["factorisations"])
        self.updates = int(state["updates"])


def broken_count(model) -> int:
    """The model's failure events so far (breaks and softening teeth, in the run's order:
    lem.drive.driver's break log)."""
    return int(model.failures)
