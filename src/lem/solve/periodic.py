"""Equilibrium of a periodic cell (lem.geometry.periodic) in the small-displacement model.

Every dof of the image network is ``u = T v + s a``: ``v`` the unknowns (the masters' free
dofs, and the cell's lateral stretch where it is free), ``a`` the displacement per unit load
``s`` (the grips' template on held masters; on a cell wrapped both ways the affine field
``E X`` of a unit mean strain E, masters and images alike, so that an image moves as its
master plus ``E`` times its shift: the periodic condition ``u(X + L) = u(X) + E L``). An
image's row of ``T`` is its master's, plus the stretch's column times its shift in periods
along x. The energy ``1/2 u^T K u`` of the image network is then minimised by
``T^T K T v = -T^T K a s``, solved by one sparse factor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .factor import Factor


@dataclass(frozen=True)
class CellSystem:
    """The reduced stiffness of a cell and how its unknowns map onto the image network."""

    tie: sp.csr_matrix  # T: (image-network dofs, unknowns)
    stiffness: sp.csr_matrix  # K of the image network, every dof
    factor: Factor  # of T^T K T
    stretch: int  # the unknown of the lateral stretch (its displacement over one period), or -1

    def solve(self, template: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """At unit load ``template`` (flat, every dof): the displacement (flat), the forces
        the elements exert on the nodes ``K u`` (flat; reactions where held, and summed
        over a master's class zero where free) and the stretch (0 if not free)."""
        rhs = -(self.tie.T @ (self.stiffness @ template))
        v = self.factor.solve(rhs)
        u = self.tie @ v + template
        return u, self.stiffness @ u, float(v[self.stretch]) if self.stretch >= 0 else 0.0


def tie_matrix(master: np.ndarray, periods: np.ndarray, dofs: int, held: np.ndarray,
               stretch: int | None) -> tuple[sp.csr_matrix, int]:
    """``T`` of a cell: each node's dof ``c`` takes its master's unknown (none where the
    master's dof is held); with ``stretch`` an axis (0 x, 1 y), an image's dof along it also
    takes its shift along it in periods (``periods`` (N, 2)) times the stretch's unknown (the
    last column: the displacement across one period)."""
    n = master.size
    held = held.reshape(-1, dofs)
    column = np.full((n, dofs), -1, dtype=np.int64)
    is_master = master == np.arange(n)
    free_master = is_master[:, None] & ~held
    column[free_master] = np.arange(int(free_master.sum()))
    column = column[master]  # an image takes its master's column
    rows, cols = np.nonzero(column >= 0)
    r = rows * dofs + cols
    c = column[rows, cols]
    vals = np.ones(r.size)
    count = int(free_master.sum())
    index = -1
    if stretch is not None:
        index = count
        images = np.flatnonzero(periods[:, stretch] != 0)
        r = np.concatenate([r, images * dofs + stretch])
        c = np.concatenate([c, np.full(images.size, index)])
        vals = np.concatenate([vals, periods[images, stretch]])
        count += 1
    return sp.csr_matrix((vals, (r, c)), shape=(n * dofs, count)), index


def cell_system(stiffness: sp.csr_matrix, tie: sp.csr_matrix, index: int) -> CellSystem:
    """Factor ``T^T K T`` of a cell (``tie, index`` from :func:`tie_matrix`: it depends on
    the cell alone, the stiffness on its state)."""
    reduced = sp.csr_matrix(tie.T @ stiffness @ tie)
    reduced.sum_duplicates()
    reduced.sort_indices()
    return CellSystem(tie, stiffness, Factor(reduced, 0), index)
