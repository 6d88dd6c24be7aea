"""Phases of a cemented granular sample on the lattice (sec. 1, 5.3).

Every node lies in one particle (a disk of the packing), in the binding matrix or in a pore.
The matrix fills ``matrix.fraction`` of the pore nodes, placed as cement sits in the paper's
materials: at and near the contacts first. For a pore node let ``d1 <= d2`` be its distances to
the surfaces of the two nearest disks; ``d1 + d2`` is the width of the gap between those two
disks through the node (0 at a contact, largest at a pore's centre). Pore nodes are filled in
order of increasing ``d1 + d2`` (ties: smaller ``d1``), so a small fraction makes thin bridges
at the contacts, which widen and grow into the pores as the fraction rises; 1 fills every pore.

Each element gets a phase from its end nodes: ``particle`` (both in one particle), ``matrix``
(both in the matrix), ``particle_matrix`` interface (one of each), ``particle_particle``
interface (ends in two particles); an element with an end in a pore is absent. Each solid node
also has an *owner*: its particle, or for a matrix node the particle whose surface is nearest.
The owners split the solid into one cell per particle; the elements between two cells are the
section of their contact (post/contacts.py).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .network import Network, signed_areas
from .packing import Packing

# element phase codes are indices into PHASES (the phases.* sections of a scene); node phases
PHASES = ("particle", "matrix", "particle_matrix", "particle_particle")
NODE_PHASES = ("pore", "particle", "matrix")
PORE, PARTICLE, MATRIX = range(3)
NEIGHBOURS = 12  # nearest centres searched per node: enough for size ratios up to ~4


def surface_distances(positions: np.ndarray, packing: Packing):
    """For every node: the nearest and second-nearest disk (by distance to the surface) and
    those distances (negative inside a disk)."""
    k = min(NEIGHBOURS, packing.n_particles)
    from scipy.spatial import cKDTree  # here: 0.2 s of every start-up otherwise
    dist, idx = cKDTree(packing.centres).query(positions, k=k)
    dist, idx = dist.reshape(len(positions), k), idx.reshape(len(positions), k)
    surface = dist - packing.radii[idx]
    order = np.argsort(surface, axis=1)[:, :2]
    rows = np.arange(len(positions))[:, None]
    near = idx[rows, order]
    gaps = surface[rows, order]
    if k == 1:
        near = np.column_stack([near[:, 0], near[:, 0]])
        gaps = np.column_stack([gaps[:, 0], np.full(len(positions), np.inf)])
    return near, gaps


def node_phases(positions: np.ndarray, packing: Packing, matrix_fraction: float):
    """Node phase codes, particle ids (-1 outside particles) and owners (-1 in pores)."""
    near, gaps = surface_distances(positions, packing)
    inside = gaps[:, 0] < 0.0
    phase = np.full(len(positions), PORE, dtype=np.int8)
    phase[inside] = PARTICLE
    pore = np.flatnonzero(~inside)
    width = gaps[pore, 0] + gaps[pore, 1]
    order = np.lexsort((gaps[pore, 0], width))
    filled = pore[order[: int(round(matrix_fraction * pore.size))]]
    phase[filled] = MATRIX
    particle = np.where(inside, near[:, 0], -1)
    owner = np.where(phase != PORE, near[:, 0], -1)
    return phase, particle, owner


def element_phases(node_phase: np.ndarray, particle: np.ndarray, node_i: np.ndarray,
                   node_j: np.ndarray) -> np.ndarray:
    """Phase code (index into PHASES) of every element, -1 where an end is in a pore."""
    pi, pj = node_phase[node_i], node_phase[node_j]
    out = np.full(node_i.size, -1, dtype=np.int8)
    both = (pi == PARTICLE) & (pj == PARTICLE)
    out[both & (particle[node_i] == particle[node_j])] = PHASES.index("particle")
    out[both & (particle[node_i] != particle[node_j])] = PHASES.index("particle_particle")
    out[(pi == MATRIX) & (pj == MATRIX)] = PHASES.index("matrix")
    out[((pi == PARTICLE) & (pj == MATRIX)) | ((pi == MATRIX) & (pj == PARTICLE))] = \
        PHASES.index("particle_matrix")
    return out


def area_fractions(network: Network, phase: np.ndarray, particle: np.ndarray) -> dict:
    """Area fractions of the phases as the lattice represents them: a triangle is particle
    material if its three corners lie in one particle, pore if any corner is in a pore, matrix
    otherwise (it holds at least two matrix or interface elements). The node cells would count
    each particle's boundary ring of soft interface elements as particle (docs/granular.md)."""
    tri = network.triangles
    if tri is None:
        return {}
    area = np.abs(signed_areas(network.positions, tri))
    ptri = particle[tri]
    solid = (ptri[:, 0] >= 0) & (ptri[:, 0] == ptri[:, 1]) & (ptri[:, 1] == ptri[:, 2])
    pore = (phase[tri] == PORE).any(axis=1)
    total = area.sum()
    return {"particle": float(area[solid].sum() / total),
            "matrix": float(area[~solid & ~pore].sum() / total),
            "pore": float(area[pore].sum() / total)}


def mesh_phases(network: Network, packing: Packing, matrix_fraction: float) -> Network:
    """The network of a granular sample: the generator's network with its nodes labelled, its
    elements in pores left out and the rest labelled by phase."""
    phase, particle, owner = node_phases(network.positions, packing, matrix_fraction)
    return phased_network(network, phase, particle, owner, packing.centres, packing.radii,
                          {"particles": packing.n_particles, "packing_fraction": packing.fraction,
                           "packing_status": packing.status})


def phased_network(network: Network, phase: np.ndarray, particle: np.ndarray,
                   owner: np.ndarray, centres: np.ndarray, radii: np.ndarray,
                   attrs: dict) -> Network:
    """``network`` with its nodes labelled (phase, particle, owner), its elements in pores
    left out and the rest labelled by phase; the particles' centres and radii; its mesh counts
    in the attributes (with ``attrs``, the source's)."""
    eph = element_phases(phase, particle, network.node_i, network.node_j)
    keep = eph >= 0
    labels = {k: v[keep] for k, v in network.labels.items()}
    labels["phase"] = eph[keep]
    n_pore_space = int((phase != PARTICLE).sum())
    fractions = area_fractions(network, phase, particle)
    out_attrs = dict(network.attrs)
    out_attrs.update(
        **attrs,
        **{f"area_fraction_{name}": f for name, f in fractions.items()},
        matrix_fraction_nodes=float((phase == MATRIX).sum() / n_pore_space)
        if n_pore_space else 0.0,
        **{f"nodes_{name}": int((phase == code).sum()) for code, name in enumerate(NODE_PHASES)},
        **{f"elements_{name}": int((eph[keep] == code).sum())
           for code, name in enumerate(PHASES)})
    notes = list(network.notes)
    loose = np.setdiff1d(np.arange(radii.size),
                         np.unique(owner[np.concatenate([network.node_i[keep],
                                                         network.node_j[keep]])]))
    if loose.size:
        notes.append(f"{loose.size} particles have no element left (smaller than the lattice "
                     "can resolve at this spacing)")
    return replace(network, node_i=network.node_i[keep], node_j=network.node_j[keep],
                   key=network.key[keep], labels=labels, attrs=out_attrs, notes=notes,
                   node_labels={**network.node_labels, "phase": phase, "particle": particle,
                                "owner": owner},
                   particles={"x": centres[:, 0], "y": centres[:, 1], "radius": radii})
