"""Periodic cells (``lattice.periodic: x | xy``, lem.drive.cell): what a cell needs and what
its result holds. A cell is loaded by a test that can be (``Loading.periodic``: tension or
compression, without a pressure or a path); its run is the cell's own (its moduli, then its
fracture event by event), its result the rows of :data:`CELL_CONTRACT`."""

from __future__ import annotations

from ..errors import SceneError
from ..variables import Variable
from .base import FORCE_PER_LENGTH, Loading, Requires

# A periodic cell's result (lattice.periodic; lem.drive.cell, lem.post.cell): its own rows.
CELL_CONTRACT = (
    Variable("young_modulus", (), FORCE_PER_LENGTH, "Young modulus of the cell along the load "
             "axis: 1/S_aa (wrapped both ways), the loaded grip's stress per unit strain "
             "(wrapped along x)", "periodic"),
    Variable("poisson_ratio", (), "1", "Poisson ratio -S_ab/S_aa (both ways), the rows' "
             "stretch per unit strain (along x)", "periodic"),
    Variable("shear_modulus", (), FORCE_PER_LENGTH, "shear modulus 1/S_33 (wrapped both ways; "
             "NaN along x)", "periodic"),
    Variable("bulk_modulus", (), FORCE_PER_LENGTH, "2D bulk modulus 1/(S_11 + S_22 + 2 S_12) "
             "(wrapped both ways; NaN along x)", "periodic"),
    Variable("voigt", ("voigt",), "1", "Voigt component: xx, yy, xy (engineering shear)",
             "periodic", coord=True),
    Variable("voigt_strain", ("voigt_strain",), "1", "the unit mean strain of a column",
             "periodic", coord=True),
    Variable("stiffness", ("voigt", "voigt_strain"), FORCE_PER_LENGTH, "stiffness tensor C: "
             "mean stress per unit mean strain (wrapped both ways; NaN along x)", "periodic"),
    Variable("load_case", ("load_case",), "1", "unit load: a mean strain xx, yy, xy (both "
             "ways) or the grips' strain y (along x)", "periodic", coord=True),
    Variable("cell_ux", ("load_case", "node"), "length", "x displacement per unit load",
             "periodic"),
    Variable("cell_uy", ("load_case", "node"), "length", "y displacement per unit load",
             "periodic"),
    Variable("x", ("node",), "length", "reference x position (images: their master's plus "
             "the period)", "periodic"),
    Variable("y", ("node",), "length", "reference y position", "periodic"),
    Variable("master", ("node",), "1", "the node an image repeats (a master itself)",
             "periodic"),
    Variable("node_i", ("element",), "1", "first node of the element", "periodic"),
    Variable("node_j", ("element",), "1", "second node (an image where the element leaves "
             "the cell)", "periodic"),
    Variable("step", ("step",), "1", "row of the cell's fracture (0 unloaded; two per break)",
             "periodic", coord=True),
    Variable("strain", ("step",), "1", "mean strain along the load under uniaxial stress "
             "(wrapped both ways; between the grips, theirs)", "periodic"),
    Variable("stress", ("step",), FORCE_PER_LENGTH, "mean stress along the load: just "
             "before, then just after each break", "periodic"),
    Variable("n_broken", ("step",), "1", "elements broken so far", "periodic"),
    Variable("failure_stress", (), FORCE_PER_LENGTH, "peak mean stress of the cell's fracture "
             "(signed; NaN if nothing broke)", "periodic"),
    Variable("failure_strain", (), "1", "strain at that peak", "periodic"),
    Variable("break_element", ("break",), "1", "element broken, in order of breaking",
             "periodic"),
    Variable("broken_step", ("element",), "1", "row just before the element broke, -1 if "
             "intact", "periodic"),
)


class PeriodicCell(Loading):
    """A cell loaded by ``base`` (a periodic-capable loading): its sign and name, the cell's
    own run, rows and sweep scalars."""

    requires = Requires(length_dofs=2, dofs_why="a cell's mean strains stretch its nodes: it "
                        "needs two displacement dofs per node", meshes=("lattice",),
                        mesh_why="a packing is not periodic: a periodic cell is a lattice "
                        "without particles")
    simulate = "cell"
    variables = CELL_CONTRACT
    buckles = False

    def __init__(self, base: Loading):
        self.base = base
        self.name, self.sign, self.help = base.name, base.sign, base.help

    def kind(self, family) -> str:
        return "periodic"

    def sweep_scalars(self, family) -> tuple[str, ...]:
        return ("young_modulus", "failure_stress", "poisson_ratio", "shear_modulus",
                "bulk_modulus")

    def headline(self, family) -> tuple[str, ...]:
        return ("young_modulus", "poisson_ratio", "shear_modulus", "bulk_modulus",
                "failure_stress")

    def check(self, sections: dict, family, model, given: dict) -> dict:
        """A periodic cell is measured elastically on the lattice: what it cannot be is
        refused."""
        lattice, loading = sections["lattice"], sections["loading"]
        name = f"scene key 'lattice.periodic': {lattice.periodic}"
        if family.length_dofs < self.requires.length_dofs:
            raise SceneError(f"{name} with element.type {family.family}; allowed: none "
                             f"({self.requires.dofs_why})")
        if model.mesh not in self.requires.meshes or sections["packing"].particles:
            raise SceneError(f"{name} with model.type {sections['model'].type} and "
                             f"packing.particles {sections['packing'].particles}; allowed: "
                             f"none ({self.requires.mesh_why})")
        if lattice.shape != "rectangle":
            raise SceneError(f"{name} with lattice.shape {lattice.shape}; allowed: none (a "
                             "cell is the whole rectangle)")
        if not self.base.periodic or loading.confinement or loading.path:
            raise SceneError(f"{name} with loading.mode {loading.mode}, confinement "
                             f"{loading.confinement:g}, path {loading.path}; allowed: none (a "
                             "cell is measured in tension or compression without confinement "
                             "or path, lem.drive.cell)")
        if lattice.periodic == "x" and loading.axis != "y":
            raise SceneError(f"{name} with loading.axis {loading.axis}; allowed: y (the grips "
                             "hold the rows' ends of a cell wrapped along x)")
        if lattice.periodic == "xy" and lattice.ny % 2:
            raise SceneError(f"scene key 'lattice.ny': {lattice.ny} with lattice.periodic xy; "
                             "allowed: an even number (rows alternate their offset, so a cell "
                             "wraps after an even number of them)")
        if lattice.nx < 3 or (lattice.periodic == "xy" and lattice.ny < 4):
            raise SceneError(f"scene key 'lattice.nx': {lattice.nx}, ny {lattice.ny} with "
                             f"lattice.periodic {lattice.periodic}; allowed: nx >= 3 (and ny >= "
                             "4 for xy): a wrapped element must not double another")
        return sections

    def grips(self, model, loading):
        return self.base.grips(model, loading)
