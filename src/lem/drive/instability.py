"""Leaving unstable equilibria of the exact model (buckling under compression)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..outcomes import Outcome
from ..solve.curvature import lowest_mode, negative_curvature

INSTABILITY_TOL = 1e-9  # eigenvalues below -1e-9 mean(diag) count as negative curvature
ESCAPES = 4  # perturb-and-reminimise attempts before an unstable equilibrium is reported


def escape_instability(model, constraints, eq, system, force_scale, equilibrium, spacing):
    """Leave an unstable equilibrium (a saddle of eq. 15: the symmetric state of a column past
    its buckling load, which a minimiser started on the symmetry never leaves).

    ``system`` gives the preconditioner of the lowest-mode search (the solver's factor of the
    small-displacement stiffness). The tangent stiffness's inertia tells whether ``eq`` is a minimum. If not, the state moves
    along the lowest mode, by up to a/10 per displacement, in the direction of lower energy,
    and is re-minimised; repeated up to ESCAPES times. Returns (equilibrium, escapes); an
    equilibrium still unstable comes back unconverged with the reason."""
    free = ~constraints.fixed
    free_index = constraints.free_index
    for escapes in range(ESCAPES + 1):
        tangent = model.tangent_matrix(eq.u, free_index)
        negative = negative_curvature(tangent, INSTABILITY_TOL)
        if negative == 0:
            return eq, escapes
        if escapes == ESCAPES:
            break
        mode = np.zeros(model.n_dofs)
        mode[free] = lowest_mode(tangent, system.preconditioner())
        mode = mode.reshape(eq.u.shape)
        mode = mode * (0.1 * spacing / np.abs(mode[:, :model.length_dofs]).max())
        grad = np.empty_like(eq.u)
        trials = [eq.u + sign * mode for sign in (1.0, -1.0)]
        energies = [model.energy_gradient(t, grad) for t in trials]
        start = trials[int(np.argmin(energies))]
        its = eq.iterations
        eq = equilibrium(constraints, start, force_scale)
        eq = replace(eq, iterations=its + eq.iterations)
        if not eq.converged:
            return eq, escapes + 1
    return replace(eq, reason=Outcome.UNSTABLE_EQUILIBRIUM,
                   message=f"unstable equilibrium: the tangent stiffness has {negative} negative "
                           f"eigenvalue(s) after {ESCAPES} escapes along the lowest mode"), ESCAPES
