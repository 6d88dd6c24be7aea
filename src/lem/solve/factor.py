"""Sparse factorisation of the small-displacement stiffness and its cache (sec. 4).

:class:`Factor` is a sparse Cholesky (MKL PARDISO where available, else SuperLU);
:class:`StiffnessCache` is the exact energy's preconditioner: the small-displacement stiffness
of the model's current state and a factor that may be stale (made before the last break) but
still preconditions well, refreshed by the nonlinear CG when it slows. The small-displacement
methods keep one factor current instead (:mod:`lem.solve.updates`).
"""

from __future__ import annotations

import ctypes

import numpy as np
import scipy.sparse as sp

from numba import njit

from .constraints import Constraints


@njit(cache=True)
def _upper(indptr, indices, data, tiny):
    n = indptr.size - 1
    ptr = np.zeros(n + 1, dtype=np.int64)
    for r in range(n):
        for p in range(indptr[r], indptr[r + 1]):
            if indices[p] > r and abs(data[p]) > tiny or indices[p] == r:
                ptr[r + 1] += 1
    for r in range(n):
        ptr[r + 1] += ptr[r]
    idx = np.empty(ptr[n], dtype=np.int32)
    val = np.empty(ptr[n])
    for r in range(n):
        w = ptr[r]
        for p in range(indptr[r], indptr[r + 1]):
            if indices[p] > r and abs(data[p]) > tiny or indices[p] == r:
                idx[w] = indices[p]
                val[w] = data[p]
                w += 1
    return ptr, idx, val


def upper_triangle(matrix: sp.csr_matrix, drop: bool = True) -> sp.csr_matrix:
    """The upper triangle (diagonal included) of a CSR matrix with sorted rows, in one pass
    (PARDISO reads a symmetric matrix from it; scipy's triu goes through COO, 7x slower).
    With ``drop``, zeros off the diagonal are dropped, and so is round-off: the pattern keeps
    every block of a node pair (a spring along x has zero xy and yy entries), and a node's own
    block sums its elements' (the xy entry of a regular lattice's node comes out ~1e-17, not
    0); entries below 1e-13 of the mean diagonal would only change the ordering and fill the
    factor (measured: 1.5 % more entries, 5 % slower PARDISO at 580^2). Without ``drop`` the
    structure is the pattern's, whatever the values: a factor refactored on it numerically
    (:meth:`Factor.refactor`) keeps one analysis for a whole run."""
    diag = np.abs(matrix.diagonal())
    tiny = 1e-13 * (float(diag.mean()) if diag.size else 0.0) if drop else -1.0
    ptr, idx, val = _upper(matrix.indptr, matrix.indices, matrix.data, tiny)
    return sp.csr_matrix((val, idx, ptr), shape=matrix.shape)


class Factor:
    """Sparse Cholesky factor of an SPD matrix (MKL PARDISO where available, else SuperLU).

    Keeps only the factor; ``version`` records which model state it was made from. With
    ``fixed_pattern`` the structure is kept whatever the values, so :meth:`refactor` redoes
    only the numerical factorisation (PARDISO phase 22: the ordering and symbolic analysis are
    done once per run). ``fill`` is the factor's entry count (what a solve reads).
    """

    def __init__(self, matrix: sp.csr_matrix, version: int, indefinite: bool = False,
                 fixed_pattern: bool = False, order: np.ndarray | None = None,
                 threads: int | None = None):
        """``order``: the rows in the order to eliminate them (lem.geometry.ordering), else
        PARDISO orders them (parallel METIS). ``threads``: PARDISO's for every phase of this
        factor (0 all); by default one below SERIAL_BELOW unknowns, where waking a second
        costs more than it saves, else all."""
        self.version = version
        self.n = matrix.shape[0]
        self.fixed_pattern = fixed_pattern
        self._mtype = -2 if indefinite else 2  # PARDISO: real symmetric indefinite / SPD
        self._perm = None if order is None else np.ascontiguousarray(order, dtype=np.int32)
        self._pardiso = pardiso_library()
        if threads is None:
            threads = 1 if self.n < SERIAL_BELOW else 0
        if threads < 0:
            raise ValueError(f"Factor: threads must be >= 0 (0: all), got {threads}")
        self._threads = threads
        if self._pardiso is not None and self.n > 0:
            self._init_pardiso(upper_triangle(matrix, drop=not fixed_pattern))
        else:
            self._pardiso = None
            self._superlu(matrix)

    def _superlu(self, matrix):
        import scipy.sparse.linalg as spla  # the fallback only: 0.09 s of start-up

        self._lu = spla.splu(matrix.tocsc()) if self.n > 0 else None
        self.fill = int(self._lu.L.nnz + self._lu.U.nnz) if self.n > 0 else 0

    def _init_pardiso(self, upper: sp.csr_matrix) -> None:
        upper.sort_indices()
        self._pt = np.zeros(64, dtype=np.int64)
        self._iparm = np.zeros(64, dtype=np.int32)
        self._iparm[0] = 1  # user iparm
        self._iparm[1] = 3  # parallel nested dissection
        self._iparm[4] = 0 if self._perm is None else 1  # the user's order: perm[k] eliminated k-th
        self._iparm[9] = 13  # pivot perturbation 1e-13
        self._iparm[17] = -1  # report the factor's entries
        # two-level factorisation: the default's scheduling makes the factor differ in the last
        # bits from process to process (a 30^2 beam tangent, one time in three, both LDL^T and
        # Cholesky), which no run that resumes or repeats may do; this one was bitwise the
        # same in every trial and 13 % faster at 256^2 (docs/throughput.md)
        self._iparm[23] = 1
        self._iparm[34] = 1  # zero-based indices
        self._data = np.ascontiguousarray(upper.data, dtype=np.float64)
        self._ia = np.ascontiguousarray(upper.indptr, dtype=np.int32)
        self._ja = np.ascontiguousarray(upper.indices, dtype=np.int32)
        dummy = np.zeros(self.n)
        self._call(12, dummy, dummy.copy())
        self.fill = int(self._iparm[17])

    def refactor(self, matrix: sp.csr_matrix, version: int) -> None:
        """Factor new values of the same structure (``fixed_pattern`` only): numerical phase
        alone, the analysis kept."""
        if not self.fixed_pattern:
            raise ValueError("refactor needs Factor(..., fixed_pattern=True)")
        self.version = version
        if self._pardiso is None:
            self._superlu(matrix)
            return
        upper = upper_triangle(matrix, drop=False)
        upper.sort_indices()
        if not (np.array_equal(upper.indptr, self._ia) and np.array_equal(upper.indices, self._ja)):
            raise ValueError("refactor: the matrix structure changed")
        self._data[:] = upper.data
        dummy = np.zeros(self.n)
        self._call(22, dummy, dummy.copy())

    def _call(self, phase: int, b: np.ndarray, x: np.ndarray, nrhs: int = 1) -> None:
        """One PARDISO phase, on this factor's thread count (every phase of a factor on the
        same count: a refactorisation on another count than the analysis's crashes)."""
        if self._threads:
            _set_threads(self._threads)
            try:
                self._pardiso_call(phase, b, x, nrhs)
            finally:
                _set_threads(0)
        else:
            self._pardiso_call(phase, b, x, nrhs)

    def _pardiso_call(self, phase: int, b: np.ndarray, x: np.ndarray, nrhs: int) -> None:
        P = ctypes.POINTER
        err = ctypes.c_int32(0)
        one = ctypes.c_int32(1)
        self._pardiso(
            self._pt.ctypes.data_as(P(ctypes.c_int64)), ctypes.byref(one), ctypes.byref(one),
            ctypes.byref(ctypes.c_int32(self._mtype)), ctypes.byref(ctypes.c_int32(phase)),
            ctypes.byref(ctypes.c_int32(self.n)), self._data.ctypes.data_as(P(ctypes.c_double)),
            self._ia.ctypes.data_as(P(ctypes.c_int32)), self._ja.ctypes.data_as(P(ctypes.c_int32)),
            None if self._perm is None else self._perm.ctypes.data_as(P(ctypes.c_int32)),
            ctypes.byref(ctypes.c_int32(nrhs)),
            self._iparm.ctypes.data_as(P(ctypes.c_int32)), ctypes.byref(ctypes.c_int32(0)),
            b.ctypes.data_as(P(ctypes.c_double)), x.ctypes.data_as(P(ctypes.c_double)),
            ctypes.byref(err))
        if err.value != 0:
            raise np.linalg.LinAlgError(f"PARDISO phase {phase} failed with error {err.value}")

    @property
    def negative_eigenvalues(self) -> int:
        """Negative eigenvalues of the matrix (Sylvester's inertia of the LDL^T factor; only
        for ``indefinite=True`` with PARDISO)."""
        if self._mtype != -2 or self._pardiso is None:
            raise ValueError("inertia needs Factor(..., indefinite=True) with PARDISO")
        return int(self._iparm[22])

    @property
    def perturbed_pivots(self) -> int:
        """Pivots PARDISO had to perturb (a singular or nearly singular matrix; PARDISO only)."""
        return int(self._iparm[13]) if self._pardiso is not None else 0

    def solve_into(self, b: np.ndarray, out: np.ndarray) -> None:
        """``out = A^-1 b`` for the columns of (n, k) arrays, ``b`` and ``out`` both
        column-major (Fortran) contiguous."""
        if self.n == 0:
            return
        if self._pardiso is None:
            out[...] = self._lu.solve(b)
            return
        if not (b.flags.f_contiguous and out.flags.f_contiguous):
            raise ValueError("solve_into needs column-major arrays")
        # The factorisation's threads: switching to one for the solves alone makes the next
        # refactorisation (phase 22) crash, and at 256^2 two are faster (5.6 against 12.2 ms);
        # KMP_BLOCKTIME=0 (lem/__init__.py) stops idle OpenMP threads spinning between solves.
        self._call(33, b, out, 1 if b.ndim == 1 else b.shape[1])

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``A^-1 b`` for a vector or the columns of an (n, k) array (one pass over the factor
        for all k)."""
        if self.n == 0:
            return np.zeros(b.shape)
        if self._pardiso is None:
            return self._lu.solve(b)
        b = np.asfortranarray(b, dtype=np.float64)
        x = np.empty_like(b, order="F")
        self.solve_into(b, x)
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

_PARDISO = []

# Unknowns below which a factor runs on one thread. Measured (benchmarks/bench_threads.py,
# docs/throughput.md): with the two-level factorisation a solve on two threads costs a
# wake-up of ~0.3 ms, 3.5x one thread's at 32^2 springs; the two break even near 80^2.
SERIAL_BELOW = 10_000


def _set_threads(count: int) -> None:
    """MKL's thread count for this thread's next calls (0: back to the global one)."""
    _PARDISO[1](count)


def pardiso_library():
    """MKL's ``pardiso`` entry point through pypardiso's loader, or None.

    pypardiso looks for ``mkl_rt`` by a recursive glob of the whole environment (0.9 s, paid by
    every process: every workflow job); the wheel puts it in ``<prefix>/lib``, so look there
    first and hand the path over in the variable pypardiso reads."""
    if not _PARDISO:
        import glob
        import os
        import sys

        if "PYPARDISO_MKL_RT" not in os.environ:
            found = sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*")), key=len)
            if found:
                os.environ["PYPARDISO_MKL_RT"] = found[0]
        try:
            import pypardiso

            solver = pypardiso.PyPardisoSolver()
            local = solver.libmkl.MKL_Set_Num_Threads_Local  # C interface, by value
            local.argtypes = [ctypes.c_int]
            _PARDISO.extend([solver._mkl_pardiso, local])
        except Exception:  # no MKL on this platform: SuperLU fallback
            _PARDISO.extend([None, None])
    return _PARDISO[0]


def regularised(matrix: sp.csr_matrix, delta: float) -> sp.csr_matrix:
    """``K + delta mean(diag K) I``: SPD even with floppy modes (whose load is zero); used only
    as a preconditioner, so ``delta`` trades speed, never accuracy."""
    diag = matrix.diagonal()
    scale = float(diag[diag > 0].mean()) if np.any(diag > 0) else 1.0
    data = matrix.data.copy()
    if _shift_diagonal(matrix.indptr, matrix.indices, data, delta * scale):
        return sp.csr_matrix((data, matrix.indices, matrix.indptr), shape=matrix.shape)
    return (matrix + sp.identity(matrix.shape[0], format="csr") * (delta * scale)).tocsr()


@njit(cache=True)
def _shift_diagonal(indptr, indices, data, shift):
    """Add ``shift`` to the stored diagonal in place; False if a row stores none (the caller
    then adds an identity instead)."""
    for r in range(indptr.size - 1):
        found = False
        for p in range(indptr[r], indptr[r + 1]):
            if indices[p] == r:
                data[p] += shift
                found = True
        if not found:
            return False
    return True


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
        self.updates = 0  # it refactors; it never updates (lem.solve.updates does)
        self.shift = SHIFT_LINEAR
        self._made_at = None  # (broken count, dormant elements) of the model at the factor

    def current(self) -> sp.csr_matrix:
        if self.version != self.model.version:
            self.matrix, self.unit_rhs = self.model.stiffness_matrix(self.free_index,
                                                                     self.template)
            self.version = self.model.version
        return self.matrix

    def refresh(self) -> Factor:
        self.factor = Factor(regularised(self.current(), self.shift), self.model.version)
        self.factorisations += 1
        self._made_at = (int(np.count_nonzero(~self.model.intact)), self.model.dormant.copy())
        return self.factor

    @property
    def stale(self) -> bool:
        """A factor exists but was made before the last change of the model."""
        return self.factor is not None and self.factor.version != self.model.version

    def preconditioner(self) -> Factor:
        if self.factor is None:
            self.refresh()
        return self.factor

    def analysed_factor(self) -> None:
        """None: its factors follow the pattern of the elements left (lem.solve.updates keeps
        one structure; this cache does not)."""
        return None

    def snapshot(self) -> dict:
        """What :meth:`restore` needs (a checkpoint): the constraints it was made for, the
        shift, and the model state its factor was made from (a stale factor preconditions the
        rest of the run: it must be the same one)."""
        state = {"fixed": self.free_index < 0, "template": self.template, "shift": self.shift,
                 "factorisations": self.factorisations, "made_at": -1}
        if self._made_at is not None:
            state["made_at"], state["made_dormant"] = self._made_at
        return state

    def restore(self, state: dict, break_to) -> None:
        """Remake the factor from the model state it was made from (``break_to(count)``
        breaks the model's elements up to that count, in the run's order)."""
        self.shift = float(state["shift"])
        if int(state["made_at"]) >= 0:
            break_to(int(state["made_at"]))
            if not np.array_equal(state["made_dormant"], self.model.dormant):
                self.model.set_dormant(state["made_dormant"])
            self.refresh()
        self.factorisations = int(state["factorisations"])
