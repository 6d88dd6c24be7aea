"""Sample shapes cut from a generated network (``lattice.shape``): the disk of the Brazilian
(splitting) test. The cut keeps the nodes inside the shape and the elements between two of
them, renumbers both, and says what it removed in the network's notes."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .network import Network


def cut_disk(net: Network, contact: float) -> Network:
    """The largest disk inscribed in the node span, centred in it. Its platens (the network's
    sides along x and y, where the grips attach) are the nodes within one spacing of the
    circle and within ``contact / 2`` spacings of the diameter across the load: the contact
    arcs of two rigid platens (at least the rim node nearest the diameter: a point load).
    ``size`` is (D, D): the platen strain is displacement / D."""
    pos, a = net.positions, net.spacing
    low, high = pos.min(axis=0), pos.max(axis=0)
    centre = 0.5 * (low + high)
    radius = 0.5 * float(np.min(high - low))
    r = np.linalg.norm(pos - centre, axis=1)
    inside = r <= radius * (1 + 1e-12)
    new_index = np.full(pos.shape[0], -1, dtype=np.int64)
    new_index[inside] = np.arange(int(inside.sum()))
    keep = inside[net.node_i] & inside[net.node_j]
    kept = pos[inside]
    rim = np.linalg.norm(kept - centre, axis=1) >= radius - a
    sides = {}
    for axis, name in ((1, "y"), (0, "x")):
        off = np.abs(kept[:, 1 - axis] - centre[1 - axis])
        below = kept[:, axis] < centre[axis]
        platens = []
        for half in (rim & below, rim & ~below):
            nodes = np.flatnonzero(half & (off <= 0.5 * contact * a))
            if not nodes.size:  # a contact narrower than the spacing: the rim node nearest
                candidates = np.flatnonzero(half)
                nodes = candidates[[np.argmin(off[candidates])]]
            platens.append(nodes)
        sides[name] = tuple(platens)
    triangles = None
    if net.triangles is not None:
        whole = inside[net.triangles].all(axis=1)
        triangles = new_index[net.triangles[whole]]
    diameter = 2 * radius
    notes = [*net.notes, f"lattice.shape disk: diameter {diameter:.4g} ({diameter / a:.4g} a); "
             f"the cut removed {int((~inside).sum())} nodes and {int((~keep).sum())} elements "
             f"outside it; platens of {sides['y'][0].size} and {sides['y'][1].size} nodes "
             f"(loading.contact {contact:g} a)"]
    return replace(net, positions=kept, node_i=new_index[net.node_i[keep]],
                   node_j=new_index[net.node_j[keep]], key=net.key[keep],
                   size=(diameter, diameter), sides=sides,
                   labels={k: v[keep] for k, v in net.labels.items()},
                   attrs={**net.attrs, "disk_diameter": diameter}, notes=notes,
                   triangles=triangles)
