"""The contact graph of a packing as a network: the beam-particle model's mesh (sec. 7).

Nodes are the particle centres (3 dofs each for beams: u_x, u_y and the particle's rotation);
one element joins every pair of particles in contact or within ``gap`` (a fraction of the mean
radius) of it. The grips attach to the particles that touch a wall (within the same gap). The
sample box of eq. 2 becomes the span of the centres between the grips, so strain is the grip
displacement over that span. Every node is its own particle and its own contact cell, so the
contacts of post/contacts.py are the bonds themselves, in the LEM's ``contact`` layout.
"""

from __future__ import annotations

import numpy as np

from .lattice import segments_cross
from .network import Network
from .packing import Packing
from .phases import PARTICLE, PHASES


def bonded_pairs(packing: Packing, gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i < j, sorted) whose surfaces are within ``gap`` times the mean radius."""
    r = packing.radii
    reach = gap * r.mean()
    from scipy.spatial import cKDTree  # here: 0.2 s of every start-up otherwise
    pairs = cKDTree(packing.centres).query_pairs(2.0 * r.max() + reach, output_type="ndarray")
    if not len(pairs):
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    i, j = pairs[:, 0], pairs[:, 1]
    dist = np.linalg.norm(packing.centres[j] - packing.centres[i], axis=1)
    keep = dist - r[i] - r[j] <= reach
    order = np.lexsort((j[keep], i[keep]))
    return i[keep][order].astype(np.int64), j[keep][order].astype(np.int64)


def bond_network(packing: Packing, gap: float,
                 notches: tuple[tuple[float, float, float, float], ...] = (),
                 contact_friction: float | None = None) -> Network:
    """The beam-particle model's network on ``packing`` (walls from its spec). ``notches``:
    the lattice's notch segments, in fractions of the lattice's node span (the box less one
    spacing on each side); a bond whose centre-to-centre segment crosses one is left out, as
    the lattice's elements are. ``contact_friction``: particles touching without a bond repel
    with this friction (the cohesive DEM's bare contacts; an attribute the solver reads)."""
    spec = packing.spec
    c, r = packing.centres, packing.radii
    a = spec["spacing"]
    walls = {"x": (-a, spec["box_x"] - a), "y": (-a, spec["box_y"] - a)}
    reach = gap * r.mean()
    sides, size = {}, []
    for axis, k in (("x", 0), ("y", 1)):
        low = np.flatnonzero(c[:, k] - r - walls[axis][0] <= reach)
        high = np.flatnonzero(walls[axis][1] - c[:, k] - r <= reach)
        sides[axis] = (low, high)
        size.append(float(c[high, k].mean() - c[low, k].mean()) if low.size and high.size
                    else walls[axis][1] - walls[axis][0])
    node_i, node_j = bonded_pairs(packing, gap)
    if notches:
        span = np.array([spec["box_x"] - 2 * a, spec["box_y"] - 2 * a])
        keep = np.ones(node_i.size, dtype=bool)
        for x0, y0, x1, y1 in notches:
            keep &= ~segments_cross(c[node_i], c[node_j], np.array([x0, y0]) * span,
                                    np.array([x1, y1]) * span)
        node_i, node_j = node_i[keep], node_j[keep]
    n_p = packing.n_particles
    lengths = np.linalg.norm(c[node_j] - c[node_i], axis=1)
    code = PHASES.index("particle_particle")
    notes = []
    attrs = {"particles": n_p, "packing_fraction": packing.fraction,
             "packing_status": packing.status, "bonds": int(node_i.size), "bond_gap": gap,
             "mean_coordination": 2.0 * node_i.size / n_p}
    if contact_friction is not None:
        attrs["contact_friction"] = float(contact_friction)
    loose = n_p - np.unique(np.concatenate([node_i, node_j])).size
    if loose:
        notes.append(f"{loose} particles have no bond within packing gap {gap:g} (rattlers): "
                     "they are held where they are")
    return Network(
        positions=c.copy(), node_i=node_i, node_j=node_j, key=np.arange(node_i.size),
        n_keys=int(node_i.size), size=(size[0], size[1]),
        spacing=float(lengths.mean()) if lengths.size else float(2 * r.mean()),
        sides=sides, labels={"phase": np.full(node_i.size, code, dtype=np.int8)},
        attrs=attrs,
        notes=notes,
        node_labels={"phase": np.full(n_p, PARTICLE, dtype=np.int8),
                     "particle": np.arange(n_p), "owner": np.arange(n_p)},
        particles={"x": c[:, 0].copy(), "y": c[:, 1].copy(), "radius": r.copy()})
