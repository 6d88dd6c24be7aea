"""What every element family offers the solvers and the driver (sec. 3, 4).

A model holds one family's elements on a network: per-element property arrays, rupture
thresholds, which elements are intact, and which are dormant (left out of the solves because
they hang from a node no other element holds; :func:`lem.drive.grips.stabilise`). Displacements
and gradients are ``(N, dofs)`` arrays: 1 dof per node for fuses (the potential), 2 for springs
(u_x, u_y), 3 for beams (u_x, u_y, rotation). Breaking an element or making it dormant bumps
``version``, so cached matrices and factors know they are stale.

A family subclass supplies the kernels (energy and gradient, element forces, the stiffness
blocks), its failure index (>= 1 means broken) and its rigid modes; everything else is here.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..geometry.network import Network
from .assembly import free_matrix


class ElementModel:
    family = ""
    dofs = 0
    length_dofs = 0  # the leading dof columns that are displacements (lengths)
    # (name, units, long_name) of each dof column and of each column of forces()
    node_variables: tuple = ()
    force_variables: tuple = ()

    # stiffness a broken element keeps, relative to its own (solver.residual_stiffness): with
    # it the stiffness keeps its structure and stays definite through the whole fracture, so
    # the small-displacement solves update one factor (lem.solve.updates); 0 removes it
    residual = 0.0

    def __init__(self, network: Network, threshold: np.ndarray, linear: bool):
        self.network = network
        self.positions = np.ascontiguousarray(network.positions)
        self.node_i = np.ascontiguousarray(network.node_i, dtype=np.int64)
        self.node_j = np.ascontiguousarray(network.node_j, dtype=np.int64)
        if threshold.shape != (network.n_elements,):
            raise ValueError("threshold must hold one value per element")
        self.threshold = threshold
        self.linear = bool(linear)
        self.intact = np.ones(network.n_elements, dtype=bool)
        self.dormant = np.zeros(network.n_elements, dtype=bool)
        self.version = 0
        self._pattern = network.pattern
        self._size = self.dofs * self.dofs * int(self._pattern.node_ptr[-1])  # full matrix nnz
        self._update()

    # ---- state -----------------------------------------------------------------------------
    @property
    def active(self) -> np.ndarray:
        """Elements the solves see: intact and not dormant."""
        return self.intact & ~self.dormant

    @property
    def weights(self) -> np.ndarray:
        """Per element, the share of its stiffness the solves see: 1 active, ``residual``
        broken, 0 dormant."""
        return np.where(self.active, 1.0, np.where(self.intact, 0.0, self.residual))

    @property
    def n_nodes(self) -> int:
        return self.positions.shape[0]

    @property
    def n_dofs(self) -> int:
        return self.dofs * self.n_nodes

    def zeros(self) -> np.ndarray:
        return np.zeros((self.n_nodes, self.dofs))

    def break_elements(self, elements: np.ndarray) -> None:
        """Rupture (sec. 4.3): the element is gone from then on (but for its ``residual``)."""
        self.intact[elements] = False
        self.version += 1
        self._update()

    def set_dormant(self, dormant: np.ndarray) -> None:
        """Leave the given elements out of the solves (they stay intact)."""
        self.dormant = dormant.copy()
        self.version += 1
        self._update()

    def _update(self) -> None:
        """Recompute the kernels' per-element arrays after a change of the active set."""
        raise NotImplementedError

    # ---- matrices --------------------------------------------------------------------------
    def stiffness_matrix(self, free_index: np.ndarray, prescribed: np.ndarray):
        """Small-displacement stiffness on the free dofs (CSR) and ``-K_fp u_p``."""
        data = np.zeros(self._size)
        self._assemble(data)
        return free_matrix(self._pattern, self.dofs, data, free_index, prescribed)

    def element_stiffness(self, elements: np.ndarray) -> np.ndarray:
        """``(k, 2 dofs, 2 dofs)``: the small-displacement stiffness of each given element at full
        strength, on its local dofs ``[node_i dofs, node_j dofs]`` in global axes."""
        raise NotImplementedError

    def tangent_matrix(self, u: np.ndarray, free_index: np.ndarray) -> sp.csr_matrix:
        """Hessian of the model's energy at ``u`` on the free dofs."""
        data = np.zeros(self._size)
        self._assemble_tangent(u, data)
        return free_matrix(self._pattern, self.dofs, data, free_index, np.zeros(self.n_dofs))[0]

    def full_stiffness(self) -> sp.csr_matrix:
        """Small-displacement stiffness on every dof (tests, rigid-mode checks)."""
        data = np.zeros(self._size)
        self._assemble(data)
        indptr, indices = self._pattern.dof_csr(self.dofs)
        n = self.n_dofs
        return sp.csr_matrix((data, indices, indptr), shape=(n, n))

    # ---- what the driver reads -------------------------------------------------------------
    def failure_index(self, u: np.ndarray) -> np.ndarray:
        """Per element: >= 1 means it breaks (0 for elements already broken)."""
        index = self._index(u)
        index[~self.intact] = 0.0
        return index

    def _index(self, u: np.ndarray) -> np.ndarray:
        """The family's failure criterion, every element."""
        raise NotImplementedError

    def load_factors(self, u_unit: np.ndarray) -> np.ndarray:
        """Per element, the load factor ``lambda > 0`` at which ``failure_index`` reaches 1 when
        the state is ``lambda u_unit`` (inf if never). Every criterion here is positively
        homogeneous of degree 1 in the load, so ``lambda = 1 / index(u_unit)``; a criterion
        that is not (eq.-30 type, quadratic) overrides this."""
        index = self.failure_index(u_unit)
        with np.errstate(divide="ignore"):
            return np.where(index > 0, 1.0 / index, np.inf)

    def load_measure(self, u: np.ndarray) -> np.ndarray:
        """A per-element magnitude of what it carries (force units), for carrying_nodes: the
        first force column (radial force, current) unless the family says otherwise."""
        return np.abs(self.forces(u)[:, 0])

    def carrying_nodes(self, u: np.ndarray, rel: float = 1e-6) -> np.ndarray:
        """Nodes with at least one element carrying more than ``rel`` times the largest load:
        the load-bearing part of the sample (dormant, loose and unloaded parts carry none)."""
        f = self.load_measure(u)
        carry = np.flatnonzero(f > rel * f.max()) if f.size and f.max() > 0 else []
        out = np.zeros(self.n_nodes, dtype=bool)
        out[self.node_i[carry]] = out[self.node_j[carry]] = True
        return out

    def chords(self, u: np.ndarray) -> np.ndarray:
        """Element vectors ``x_j - x_i`` (M, 2) in the frame the model's forces act in: the
        reference chord for the small-displacement model, the current one otherwise."""
        r = self.network.vectors[:, :2].copy()
        if not self.linear:
            r += u[self.node_j, :2] - u[self.node_i, :2]
        return r

    def end_forces(self, u: np.ndarray) -> np.ndarray:
        """Force (M, 2) each element exerts on its node i (node j gets the opposite): the
        radial force along the chord plus, for beams, the shear force across it (sec. 3);
        0 for dormant elements, the residual stiffness's force for broken ones (so that every
        node balances). Mechanical families only."""
        if self.length_dofs < 2:
            raise ValueError(f"{self.family} elements carry no forces (no displacements)")
        f = self.forces(u)
        r = self.chords(u)
        t = r / np.linalg.norm(r, axis=1)[:, None]
        out = f[:, :1] * t
        if f.shape[1] > 1:  # beams: shear (M_i + M_j) / l across the chord (beam.py, _local)
            out += f[:, 1:2] * np.column_stack([t[:, 1], -t[:, 0]])
        return out

    axial: np.ndarray  # per element, force per unit extension (k, E_b A / l, g): set by the family

    def unit_force(self) -> float:
        """Typical element force at unit strain (``k a``): the residual's yardstick."""
        k = self.axial[self.intact]
        return (float(k.mean()) if k.size else 1.0) * self.network.spacing

    def residual_weights(self) -> np.ndarray | None:
        """Per dof, what turns a gradient entry into a force (1 for forces, 1/a for moments);
        None: every entry is a force already."""
        return None

    def masses(self) -> np.ndarray | None:
        """Per dof, the inertia of the dynamic method; None: unit nodal masses."""
        return None

    def rigid_modes(self, positions: np.ndarray) -> np.ndarray:
        """``(n_modes, N, dofs)``: the zero-energy motions of a free piece; for the planar
        families two translations and a rotation (which turns a beam's nodes too)."""
        modes = np.zeros((3, positions.shape[0], self.dofs))
        modes[0, :, 0] = 1.0
        modes[1, :, 1] = 1.0
        modes[2, :, 0] = -positions[:, 1]
        modes[2, :, 1] = positions[:, 0]
        modes[2, :, 2:] = 1.0
        return modes
