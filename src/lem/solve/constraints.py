"""Dirichlet conditions and the outcome of one equilibrium."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..outcomes import Outcome


@dataclass(frozen=True)
class Constraints:
    """Dirichlet conditions on the flat dof vector (dof ``d i + c`` of node ``i``, d dofs per node): the imposed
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

    u: np.ndarray  # (N, dofs)
    grad: np.ndarray  # (N, dofs) energy gradient = force the supports exert on each node
    energy: float
    iterations: int
    residual: float
    reason: Outcome  # why it ended (lem.outcomes)
    message: str  # the same, for people
    remark: str = ""  # a kind of converged state the driver notes once (its message)

    @property
    def converged(self) -> bool:
        return self.reason is Outcome.CONVERGED
