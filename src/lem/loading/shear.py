"""Simple shear (``loading.mode: shear``): both grips clamped, the loaded one moved across the
load by ``strain * H``, H the grips' distance apart (their node rows, (N_y - 1) sqrt(3)/2 a
along y: the shear strain the sample sees, not eq. 2's height, which counts a row more); the
shear strain gamma, the loaded grip's reaction across the load over the width the shear stress
(docs/running.md)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import SceneError
from ..geometry.lattice import node_span
from ..solve.constraints import Constraints
from .base import FORCE_PER_LENGTH, Grips, Loading, Requires

# the roles of lem.elements.base, named for shear
SHEAR = {
    "modulus": ("shear_modulus", FORCE_PER_LENGTH,
                "shear modulus G (initial slope of shear stress vs shear strain)"),
    "strength": ("shear_strength", FORCE_PER_LENGTH, "peak shear stress"),
    "peak_load": ("failure_shear_strain", "1", "shear strain at the peak shear stress"),
    "load": ("shear_strain", "1", "imposed shear strain gamma (grip displacement across the "
             "load / the grips' distance apart)"),
    "response": ("shear_stress", FORCE_PER_LENGTH,
                 "shear stress (grip reaction across the load / width) after the row's failures"),
    "elastic": ("elastic_shear_stress", FORCE_PER_LENGTH,
                "shear stress at the row's first equilibrium, before its failures"),
}


class Shear(Loading):
    name = "shear"
    roles = SHEAR
    help = ("simple shear: the loaded grip moved across the load by strain x L, both grips "
            "clamped (springs, beams)")
    requires = Requires(length_dofs=2, dofs_why="simple shear moves a grip across the load: "
                        "it needs two displacement dofs per node")

    def check(self, sections: dict, family, model, given: dict) -> dict:
        """Simple shear holds both grips along the load: clamped, whatever the default says."""
        if given.get("grips") == "frictionless":
            raise SceneError("scene key 'loading.grips': frictionless with loading.mode shear; "
                             "allowed: clamped (simple shear holds both grips along the load)")
        return {**sections, "loading": replace(sections["loading"], grips="clamped")}

    def grips(self, model, loading) -> Grips:
        net = model.network
        low, high = net.sides[loading.axis]
        load_axis = 1 if loading.axis == "y" else 0
        length = node_span(net.size, net.spacing, load_axis)  # the grips' rows apart
        # the section: eq. 2's width (each node a column of the sample) or the facets' box,
        # times the thickness
        width = model.sample_size()[1 - load_axis] * model.thickness
        d = model.dofs
        column = 1 - load_axis  # the grip moves, and its reaction is read, across the load
        fixed = np.zeros((net.n_nodes, d), dtype=bool)
        template = np.zeros((net.n_nodes, d))
        fixed[low, :] = fixed[high, :] = True
        template[high, column] = length
        return Grips(low, high, load_axis, column, length, width,
                     Constraints(fixed.reshape(-1), template.reshape(-1)))


SHEAR_TEST = Shear()
