"""A unilateral platen (``loading.platen: unilateral``): which of its contact nodes it holds.

A rigid platen pushes; it cannot pull. Bonded (the default), every contact node moves with it,
and once a bent beam's halves rotate about its cracked top the platen pulls some of them
back (docs/materials.md, "The platen that pulls"). Unilateral, a node leaves the platen where
its reaction would pull and comes back where it would pass through the platen's face. On the
event method's unit-strain solution both tests are independent of the load factor (every
state is the unit state scaled), so the contact set is settled once per stiffness, by
releasing or re-taking one node at a time (an active set) before the next event is chosen.
"""

from __future__ import annotations

import numpy as np

# a reaction or a gap below this fraction of the platen's total push (its displacement) is zero
CONTACT_TOL = 1e-9


def contact_change(grips, released: np.ndarray, u: np.ndarray, grad: np.ndarray,
                   sign: float) -> tuple[int, bool] | None:
    """The platen node to change at the unit-strain state ``u`` (N, dofs) with energy gradient
    ``grad``: ``(node, True)`` to release the node that pulls hardest, ``(node, False)`` to take
    back the released node that lags furthest behind the platen's face, or None if the set is
    settled. ``released``: (N,) bool. The last node in contact is never released."""
    nodes, column = grips.loaded_grip, grips.load_column
    held = ~released[nodes]
    r = grad[nodes, column]
    push = float(r[held].sum())
    if held.sum() > 1 and push != 0.0:
        pull = np.where(held, r * np.sign(push), np.inf)  # negative: the platen pulls
        k = int(np.argmin(pull))
        if pull[k] < -CONTACT_TOL * abs(push):
            return int(nodes[k]), True
    face = grips.constraints.template.reshape(u.shape)[nodes, column] * sign
    # how far a released node lags behind the face along the push (negative: inside it)
    lag = np.where(held, np.inf, (u[nodes, column] - face) * sign)
    k = int(np.argmin(lag))
    if lag[k] < -CONTACT_TOL * np.abs(face).max(initial=0.0):
        return int(nodes[k]), False
    return None
