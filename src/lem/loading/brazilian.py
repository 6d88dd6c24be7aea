"""The Brazilian test (``loading.mode: brazilian``): a disk cut from the lattice
(``lattice.shape: disk``, lem.geometry.shapes) split between two rigid platens along the load;
the response is the platens' force per unit thickness P, the splitting tensile strength
2 P_max / (pi D) (docs/running.md, "The Brazilian disk")."""

from __future__ import annotations

import numpy as np

from ..errors import SceneError
from ..keys import Key
from ..outcomes import Note
from ..variables import Attribute, Variable
from .base import FORCE_PER_LENGTH, Grips, Loading, Requires, end_grips

# the roles of lem.elements.base, named for the platens' force per unit thickness P
BRAZILIAN = {
    "modulus": ("disk_stiffness", "force", "initial slope of P against the platen strain"),
    "strength": ("peak_load", "force", "peak platen force P (negative: compressive)"),
    "peak_load": ("failure_platen_strain", "1", "platen strain at the peak load"),
    "load": ("platen_strain", "1", "imposed platen displacement / D"),
    # not "load": xarray's Dataset.load() would hide it from ds.load
    "response": ("platen_load", "force", "platen force per unit thickness P after the row's "
                 "failures (negative: compressive)"),
    "elastic": ("elastic_platen_load", "force", "platen force at the row's first equilibrium"),
}
CONTACT = Key("float", 3.0, "brazilian: width of each platen's contact, in spacings: the rim "
              "nodes within half of it of the diameter across the load; bending: width of "
              "the loaded patch at mid-span", low=0, low_open=True)


def bearing_strips(network, depth: float, axis: str) -> np.ndarray:
    """Elements with both ends within ``depth`` spacings of a platen's nodes (the disk's
    sides along the load, lem.geometry.shapes.cut_disk): a Brazilian test's bearing strips."""
    pos = network.positions
    near = np.zeros(network.n_nodes, dtype=bool)
    for platen in network.sides[axis]:
        for node in platen:
            near |= np.hypot(*(pos - pos[node]).T) <= depth * network.spacing
    return near[network.node_i] & near[network.node_j]


class Brazilian(Loading):
    name = "brazilian"
    roles = BRAZILIAN
    help = "brazilian: a disk (lattice.shape) between two rigid platens along the axis"
    keys = {
        "contact": CONTACT,
        "strip": Key("float", 0.0, "brazilian: elements within this many spacings of a "
                     "platen's nodes do not break (bearing strips: the split starts inside, "
                     "not at the contact); 0: none", low=0),
        "strip_stiffness": Key("float", 1.0, "brazilian: the bearing strips' stiffness (k, "
                               "E_b) as a fraction of the element's: below 1 a soft strip "
                               "spreads the platen's load as a laboratory's packing does",
                               low=0, low_open=True),
    }
    requires = Requires(length_dofs=2, dofs_why="platens press a disk: it needs two "
                        "displacement dofs per node", meshes=("lattice",),
                        mesh_why="the bonded models have no lattice to cut a disk from")
    sign = -1.0
    shape = "disk"
    attributes = (Attribute("contact_width", "width of each platen's contact (length)"),)
    variables = (Variable("tensile_strength", (), FORCE_PER_LENGTH, "splitting tensile "
                          "strength 2 P_max / (pi D) of the Brazilian test", "all"),)

    def grips(self, model, loading) -> Grips:
        grips = end_grips(model, loading.axis, loading.grips, width=1.0)  # P per thickness
        low, high = grips.fixed_grip, grips.loaded_grip
        if loading.grips == "frictionless" and min(low.size, high.size) < 2:
            # one node per platen, free to slide: the disk turns about the contacts (a rigid
            # rotation accommodates the platens' approach; both models carry no load)
            raise SceneError(
                f"scene key 'loading.contact': the frictionless platens hold {low.size} and "
                f"{high.size} rim nodes; allowed: a contact holding 2 or more on each (wider "
                "loading.contact), or loading.grips: clamped (a point load that cannot turn "
                "the disk)")
        return grips

    def element_properties(self, network, loading, threshold, value):
        if loading.strip > 0:
            strips = bearing_strips(network, loading.strip, loading.axis)
            threshold = np.where(strips, np.inf, threshold)
            value = np.where(strips, loading.strip_stiffness * value, value)
        return threshold, value

    def attribute_values(self, run) -> dict:
        return {"contact_width": float(run.scene.loading.contact * run.network.spacing)}

    def derived(self, run, measures) -> dict:
        # the splitting strength 2 P_max / (pi D)
        return {"tensile_strength": 2 * abs(measures.failure_stress)
                / (np.pi * run.network.size[0] * run.thickness)}

    def notes(self, scene, linear: bool, exact: bool, can_buckle: bool) -> list[Note]:
        if not linear:
            return []
        return [Note("rigid_platens", "the small-displacement model at rigid platens: the "
                     "elements next to the contacts turn, which it cannot follow; the exact "
                     "model's splitting strength is 0.18 of the event method's at a 2 a "
                     "contact on a 34 a disk, 0.94 at 6 a, 0.95 at 12 a (stability map, "
                     "docs/solvers.md); solver.method cg or newton follows them")]


BRAZILIAN_TEST = Brazilian()
