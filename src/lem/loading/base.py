"""The interface every loading offers the scene, the driver and the result (sec. 4.3).

A loading is one laboratory test (``loading.mode``): what it needs of the elements and the
model, as capabilities (displacement dofs per node, the mesh), its own scene keys, the grips
it holds the sample by, the sign of its load, whether the exact model can buckle under it,
the names of its quantities, its own result rows and derived scalars, the scalars a sweep
collects, and the notes it owes a user. A loading is one module: an instance of a subclass of
:class:`Loading`; one line in ``lem.loading.LOADINGS`` makes it a value of ``loading.mode``.
The scene resolves ``loading.mode`` once into that object (``Scene.mode``); nothing else reads
the name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..keys import Key
from ..outcomes import Note
from ..solve.constraints import Constraints
from ..variables import Attribute, Variable

FORCE_PER_LENGTH = "force / length (2D stress, unit thickness)"


@dataclass(frozen=True)
class Grips:
    """Node sets of the two grips and the imposed-displacement pattern per unit strain."""

    fixed_grip: np.ndarray  # nodes held along the load
    loaded_grip: np.ndarray  # nodes displaced along the load
    load_axis: int  # geometric axis of the load: 0 = x, 1 = y
    load_column: int  # dof column driven by the grip (the potential's 0 for fuses; shear: across)
    length: float  # L along the load (eq. 2): strain = displacement / length
    width: float  # L across the load (eq. 2): stress = force / width
    constraints: Constraints


@dataclass(frozen=True)
class Gauge:
    """A test's gauge: the relative displacement ``u[node_b, column] - u[node_a, column]``
    (a notched beam's crack-mouth opening), recorded at every row."""

    node_a: int
    node_b: int
    column: int


@dataclass(frozen=True)
class Requires:
    """What a loading needs, as capabilities: displacement dofs per node of the family
    (``ElementModel.length_dofs``) and the meshes of the model types it can load
    (``ModelType.mesh``), each with the reason in the loading's own words."""

    length_dofs: int = 0
    dofs_why: str = ""
    meshes: tuple = ("lattice", "bonds")
    mesh_why: str = ""


def end_grips(model, axis: str, grips: str, width: float | None = None) -> Grips:
    """Grips on the network's two sides across ``axis`` (sec. 4.3): the loaded one (the high
    side) moves along the load by ``strain * L`` (L from eq. 2), the other is held along it.
    For springs and beams, frictionless grips leave their nodes free across the load with one
    node pinned against rigid translation, clamped grips fix them (and a beam's rotations);
    for fuses the "displacement along the load" is the potential. ``width``: what the
    reaction is divided by (the section across the load if None: its width, eq. 2's or the
    nodes' box's (ElementModel.sample_size), times the thickness)."""
    net = model.network
    low, high = net.sides[axis]
    lx, ly = model.sample_size()
    load_axis, length, across = (1, ly, lx) if axis == "y" else (0, lx, ly)
    across = across * model.thickness  # the section: its width times the thickness
    d = model.dofs
    column = load_axis if d >= 2 else 0
    fixed = np.zeros((net.n_nodes, d), dtype=bool)
    template = np.zeros((net.n_nodes, d))
    fixed[low, column] = fixed[high, column] = True
    template[high, column] = length
    if d >= 2:
        cross = 1 - load_axis
        if grips == "clamped":
            fixed[low, cross] = fixed[high, cross] = True
            fixed[low, 2:] = fixed[high, 2:] = True  # beam rotations
        else:
            fixed[low[low.size // 2], cross] = True  # pin against rigid translation
    return Grips(low, high, load_axis, column, length, across if width is None else width,
                 Constraints(fixed.reshape(-1), template.reshape(-1)))


class Loading:
    """One value of ``loading.mode``. Subclasses declare the class attributes and implement
    :meth:`grips`; the other methods have the defaults of a test that needs nothing more."""

    name: str  # the value of loading.mode
    help: ClassVar[str]  # one phrase for loading.mode's help
    keys: ClassVar[dict[str, Key]] = {}  # its own loading keys (besides COMMON_KEYS)
    requires: ClassVar[Requires] = Requires()
    sign: ClassVar[float] = 1.0  # of the imposed strain: -1 pushes (compression, platens)
    buckles: ClassVar[bool] = True  # the exact model can buckle under it: check stability
    shape: ClassVar[str] = "rectangle"  # the lattice.shape it loads (auto resolves to it)
    periodic: ClassVar[bool] = False  # a periodic cell can be loaded so (lem.drive.cell)
    pressure: ClassVar[bool] = False  # it takes a confining pressure (loading.confinement)
    exact_auto: ClassVar[str] = ""  # why auto takes Newton on the exact model ("": it need not)
    variables: ClassVar[tuple[Variable, ...]] = ()  # its own result rows
    # role -> (name, units, long_name) of the quantities it names itself (None: the family's)
    roles: ClassVar[dict | None] = None
    attributes: ClassVar[tuple[Attribute, ...]] = ()  # the geometry it adds to a result
    simulate: ClassVar[str] = "sample"  # the driver's path (lem.drive.run): sample or cell

    def quantities(self, family: dict) -> dict:
        """Role -> (name, units, long_name) of the run's macroscopic quantities (the roles of
        lem.elements.base): the family's own (``family``) but for those the test names
        (:attr:`roles`)."""
        return family if self.roles is None else {**family, **self.roles}

    def kind(self, family) -> str:
        """What a sweep of it measures (its dataset's ``quantities`` attribute), for the
        family ``family`` (an ElementModel class)."""
        if self.roles is not None:
            return self.name
        name = family.quantities["modulus"][0]
        return {"young_modulus": "mechanical", "conductivity": "electrical"}.get(name, name)

    def check(self, sections: dict, family, model, given: dict) -> dict:
        """The resolved scene sections after this test's own refusals (SceneError, naming the
        key); it may set keys the test fixes (shear: clamped grips). ``family``: the
        ElementModel class; ``model``: the model type (lem.scene.ModelType); ``given``: the
        loading keys as written."""
        return sections

    def grips(self, model, loading) -> Grips:
        """The grips of this test on ``model`` (an ElementModel) with the scene's loading
        section."""
        raise NotImplementedError

    def element_properties(self, network, loading, threshold: np.ndarray,
                           value: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per element, the threshold and the family's property as the test changes them
        (bearing strips); unchanged by default."""
        return threshold, value

    def gauge(self, model, scene) -> Gauge | None:
        """The test's gauge on ``model`` (recorded per row as the run's ``gauge``), or
        None."""
        return None

    def unilateral(self, loading) -> bool:
        """Whether its loaded grip only pushes, letting go of a node that it would pull
        (lem.drive.contact): a platen's choice (three-point bending), never a grip's."""
        return False

    def dead_loads(self, model, loading) -> np.ndarray | None:
        """Dead loads (N, dofs) the test applies besides its grips (a confining pressure),
        or None."""
        return None

    def attribute_values(self, run) -> dict:
        """The values of :attr:`attributes` for a finished run (a RunRecord)."""
        return {}

    def derived(self, run, measures) -> dict:
        """The test's own quantities of a finished run (a RunRecord) beyond its roles, by
        result name (rows of :attr:`variables`)."""
        return {}

    def notes(self, scene, linear: bool, exact: bool, can_buckle: bool) -> list[Note]:
        """What the scene asks of this test that the model will not do as the user may think
        (``linear``: the small-displacement model; ``exact``: the model type's forced solver
        is exact; ``can_buckle``: the family has a geometrically exact model)."""
        return []

    def sweep_scalars(self, family) -> tuple[str, ...]:
        """The scalars a sweep collects from each run of the family ``family`` (an
        ElementModel class): the modulus and the strength, the test's own scalars that apply
        to every run of it (or to every mechanical one), the load at the peak."""
        q = self.quantities(family.quantities)
        own = tuple(v.name for v in self.variables if not v.dims and (
            v.has == "all" or (v.has == "mechanical" and family.length_dofs >= 2)))
        return (q["modulus"][0], q["strength"][0], *own, q["peak_load"][0])

    def headline(self, family: dict | None) -> tuple[str, ...]:
        """The result names a one-line summary of a run shows (``family``: the run's family
        quantities): the modulus, the test's own scalars, the strength."""
        q = self.quantities(family)
        return (q["modulus"][0], *(v.name for v in self.variables if not v.dims),
                q["strength"][0])

    def __repr__(self) -> str:
        return f"<loading {self.name}>"


# the loading keys of every test
COMMON_KEYS = {
    "axis": Key("choice", "y", "loading direction", choices=("x", "y")),
    "grips": Key("choice", "frictionless", "frictionless: grip nodes slide freely across the "
                 "load, one node pinned; clamped: grip nodes fixed across the load",
                 choices=("frictionless", "clamped")),
    "max_strain": Key("float", 0.02, "imposed strain at the last step", low=0, high=0.5,
                      low_open=True),
    "steps": Key("int", 100, "number of equal strain steps", low=1),
    "confinement": Key("float", 0.0, "a pressure on the free sides (dead loads on their nodes "
                       "by tributary length), applied first at zero strain, then the axial "
                       "strain (a biaxial test); 0: none; tests that take one: {pressure}",
                       low=0, unit="force / length"),
}
PATH_KEY = Key("path", None, "null (monotonic to max_strain), or strain targets to go to in "
               "turn, each in [0, max_strain] along the mode (unload-reload cycles: "
               "[0.01, 0, 0.02]); the steps keep the size max_strain / steps, each leg ending "
               "on its target")
