"""Contact forces between particles from the LEM's element forces (sec. 6, eq. 25).

Every solid node has an owner (geometry/phases.py): its particle, or for a matrix node the
particle whose surface is nearest. The owners split the solid into one cell per particle, and
the elements joining the cells of particles p and q are the *section* of their contact: the
particle-particle interface elements and the matrix elements that cross the bridge between
them. The contact force is the sum of the forces those elements exert across the section
(``force``: exerted by p's side on q's). By equilibrium of each cell this is exact: the
contact forces of a particle whose cell no grip touches sum to zero.

The contact normal ``n`` is the branch vector, centre of p to centre of q (Fig. 9), ``t`` is n
turned by +90 degrees. Normal force ``f_n = -force . n`` (tension positive), tangential force
``f_t = force . t``.

Eq. 25 as printed, ``f_n = sigma . n . n``, is a traction (force per unit length in 2D), not a
force: the force is the traction integrated over the contact section of length L,
``f_n = L n . sigma . n`` and ``f_t = -L t . sigma . n``, with sigma the mean stress of the nodes
at the section (``stress_normal_force``, ``stress_tangential_force``). L comes from the number
of section elements by the line-crossing count of the triangular lattice: a straight section of
length L with normal n is crossed by ``L a S(n) / Omega`` elements, ``S(n)`` the sum over the
three lattice axes of ``|e_d . n|`` and Omega the cell area, so ``L = N Omega / (a S(n))``
(docs/granular.md). The two estimates are compared in the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

AXES = np.array([[1.0, 0.0], [0.5, np.sqrt(3.0) / 2.0], [-0.5, np.sqrt(3.0) / 2.0]])


@dataclass(frozen=True)
class Contacts:
    particle_i: np.ndarray  # (K,) p < q
    particle_j: np.ndarray  # (K,)
    force: np.ndarray  # (K, 2) exerted by p's side on q's side
    normal: np.ndarray  # (K, 2) unit branch vector p -> q
    normal_force: np.ndarray  # tension positive
    tangential_force: np.ndarray
    contact_length: np.ndarray  # L of the section (line-crossing count)
    stress_normal_force: np.ndarray  # L n . sigma . n (eq. 25, integrated)
    stress_tangential_force: np.ndarray  # -L t . sigma . n
    n_elements: np.ndarray  # section elements of each contact

    @property
    def size(self) -> int:
        return self.particle_i.size


def section_elements(network):
    """Elements joining two cells: indices, their (p, q) with p < q, and whether node i is on
    the p side. Broken or not: the contacts of a sample are fixed, a broken section element
    carries no force."""
    owner = network.node_labels["owner"]
    oi, oj = owner[network.node_i], owner[network.node_j]
    cross = np.flatnonzero((oi >= 0) & (oj >= 0) & (oi != oj))
    p = np.minimum(oi[cross], oj[cross])
    q = np.maximum(oi[cross], oj[cross])
    return cross, p, q, oi[cross] == p


def contact_forces(network, end_force: np.ndarray, stress: np.ndarray | None,
                   section_width: np.ndarray | None = None) -> Contacts:
    """The contacts of a granular network from the elements' end forces (force on node i,
    ElementModel.end_forces, 0 where broken) and the node stresses (post/stress.py; None on a
    network without cells, the beam-particle model's: no eq. 25, and the contact's length is
    its one element's ``section_width``, the bond's b, where given). The contact list depends
    on the network only, so the states of one run share it."""
    n_p = network.particles["x"].size
    cross, p, q, i_on_p = section_elements(network)
    pair, inverse = np.unique(p * n_p + q, return_inverse=True)
    k = pair.size
    # force exerted by p's side on q's side: on the q-end node of each section element
    on_q = np.where(i_on_p[:, None], -end_force[cross], end_force[cross])
    force = np.column_stack([np.bincount(inverse, weights=on_q[:, c], minlength=k)
                             for c in range(2)])
    pi, pj = pair // n_p, pair % n_p
    centres = np.column_stack([network.particles["x"], network.particles["y"]])
    branch = centres[pj] - centres[pi]
    normal = branch / np.linalg.norm(branch, axis=1)[:, None]
    tangent = np.column_stack([-normal[:, 1], normal[:, 0]])
    count = np.bincount(inverse, minlength=k).astype(float)
    if stress is None:
        nan = np.full(k, np.nan)
        length = nan
        if section_width is not None:  # one element per contact: the bond's own width
            length = np.bincount(inverse, weights=section_width[cross], minlength=k) / count
        return Contacts(pi, pj, force, normal, -np.einsum("ka,ka->k", force, normal),
                        np.einsum("ka,ka->k", force, tangent), length, nan, nan,
                        count.astype(np.int64))
    area = 0.5 * (network.cell_area[network.node_i[cross]]
                  + network.cell_area[network.node_j[cross]])
    mean_area = np.bincount(inverse, weights=area, minlength=k) / count
    crossing = np.abs(normal @ AXES.T).sum(axis=1)  # S(n)
    length = count * mean_area / (network.spacing * crossing)
    ends = 0.5 * (stress[network.node_i[cross]] + stress[network.node_j[cross]]).reshape(-1, 4)
    sigma = (np.column_stack([np.bincount(inverse, weights=ends[:, c], minlength=k)
                              for c in range(4)]) / count[:, None]).reshape(-1, 2, 2)
    traction = np.einsum("kab,kb->ka", sigma, normal)
    return Contacts(pi, pj, force, normal, -np.einsum("ka,ka->k", force, normal),
                    np.einsum("ka,ka->k", force, tangent), length,
                    length * np.einsum("ka,ka->k", traction, normal),
                    -length * np.einsum("ka,ka->k", traction, tangent), count.astype(np.int64))


def particle_balance(contacts: Contacts, n_particles: int) -> np.ndarray:
    """Net contact force on every particle's cell, (P, 2): zero where no grip holds it."""
    net = np.zeros((n_particles, 2))
    for c in range(2):
        net[:, c] = (np.bincount(contacts.particle_j, weights=contacts.force[:, c],
                                 minlength=n_particles)
                     - np.bincount(contacts.particle_i, weights=contacts.force[:, c],
                                   minlength=n_particles))
    return net
