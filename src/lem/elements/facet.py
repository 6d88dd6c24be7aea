"""Facets: the rigid-body-spring element of a material (Bolander & Saito's network, OOFEM's
``lattice2d``), 3 dofs a node (u_x, u_y, rotation).

Each element joins two nodes across their Voronoi cells' shared facet (lem.geometry.dual: its
length h and its midpoint's offset e from the element's axis). At the facet's midpoint a normal
and a shear spring act on the relative displacement of the two cells moved as rigid bodies:

    eps_n = (n . u_ij - e (phi_j - phi_i)) / l,   gamma = (m . u_ij - (phi_i + phi_j) l / 2) / l,

with stiffnesses ``E_0 h t / l`` and ``alpha E_0 h t / l`` (t the thickness): the beam frame's
energy (lem.elements.beam) with ``c4 = c2 = k_s l^2 / 4`` and the axial spring off the chord by
e. On a Delaunay lattice the energy of an affine strain is ``E_0 [(1 - alpha)/8 (tr eps)^2 +
(1 + alpha)/4 eps:eps]`` per unit area (exactly on the regular lattice, on average on a random
one): E = 2 E_0 (1 + alpha) / (3 + alpha), nu = (1 - alpha) / (3 + alpha) (docs/materials.md).
The scene gives the material, E and nu, which lem.elements.calibration turns into E_0 and
alpha for the lattice at hand (the regular one: nu <= 1/3; a random one: nu <= 0.566). Its
strength is the tensile strength f_t (element.threshold, a stress), its softening a law of
the crack opening regularised by the element's length (lem.elements.softening: each element
dissipates G_F per unit facet area, in mixed mode too; or per unit of the facet's projection
on the crack plane, element.fracture_area projected), its failure surface the facet
criterion (the energy's ellipse in tension and Mohr-Coulomb, lem.elements.criteria)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..errors import SceneError
from ..geometry.dual import facets
from ..geometry.periodic import periodic_lattice
from ..geometry.random_lattice import periodic_random_lattice
from ..keys import Key
from ..solve.periodic import cell_system, tie_matrix
from .base import ElementModel
from .beam import BeamModel
from .calibration import AFFINE, DEFAULT_MIN_DISTANCE, RANDOM_SHEAR, affine_poisson, calibrate
from .softening import FITS, LAWS, ripple, saw_tooth, snap_back_length
from .virial import node_stress

STRESS = "force / length^2"
MATERIAL = {
    "modulus": ("young_modulus", STRESS, "Young modulus (initial slope of stress vs strain)"),
    "strength": ("failure_stress", STRESS, "failure stress sigma_Y (peak stress; negative in "
                 "compression)"),
    "peak_load": ("failure_strain", "1", "strain at the peak stress"),
    "load": ("strain", "1", "imposed strain (grip displacement / the grips' distance apart)"),
    "response": ("stress", STRESS, "stress (grip reaction / the sample's section, width x "
                 "thickness) after the row's failures"),
    "elastic": ("elastic_stress", STRESS, "stress at the row's first equilibrium, before its "
                "failures"),
    "energy": ("energy", "force length", "elastic energy stored after the row"),
}


class FacetModel(BeamModel):
    """A material's facets: E, nu, f_t and G_F, on the Voronoi facets of a triangulated
    network."""

    family = "facet"
    stress_units = STRESS
    help = ("facet (a material's rigid-body-spring network: normal and shear springs on the "
            "Voronoi facets, 3 dofs; E, nu, f_t, G_F)")
    keys = {
        "youngs_modulus": Key("float", 1.0, "facet: the material's Young modulus E (force / "
                              "length^2; plane stress)", low=0, low_open=True,
                              unit="force / length^2", per_phase=True),
        "poissons_ratio": Key("float", 0.2, "facet: the material's Poisson ratio nu (plane "
                              "stress), reached by the facets' shear ratio alpha: the regular "
                              "lattice up to 1/3, the random one up to 0.566 "
                              "(lem.elements.calibration)", low=0, high=0.5),
        "calibration": Key("choice", "lattice", "facet: lattice (alpha from the lattice's own "
                           "shear curve: E and nu exact in a periodic cell of it) or affine "
                           "(alpha = (1 - 3 nu) / (1 + nu), exact on the regular lattice only)",
                           choices=("lattice", "affine")),
        "thickness": Key("float", 1.0, "facet: the sample's thickness t (length): stiffness and "
                         "strength per element scale with it, stresses divide by it",
                         low=0, low_open=True, unit="length"),
        "fracture_energy": Key("float", float("inf"), "facet: fracture energy G_F (force / "
                               "length), dissipated per unit facet area by the softening law "
                               "(.inf: brittle)", low=0, low_open=True, allow_inf=True,
                               unit="force / length", per_phase=True),
        "softening": Key("choice", "linear", "facet: the tension softening law in the crack "
                         "opening (lem.elements.softening): linear, bilinear (Petersson), or "
                         "brittle (breaks at f_t)", choices=LAWS),
        "teeth": Key("int", 12, "facet: saw-tooth steps of the softening law (each a reduced "
                     "stiffness and strength: one event); the teeth ride a ripple s ~ (w_c E / "
                     "(f_t l))^(1/(2 teeth)) above the law, which biases the peaks up (the "
                     "result's saw_tooth_ripple)", low=1, high=1000),
        "teeth_fit": Key("choice", "ripple", "facet: how the teeth dissipate G_F: ripple "
                         "(Rots' energy-equivalent saw-tooth: the teeth s times above the law, "
                         "the first softened ones stronger than f_t) or stretch (the teeth on "
                         "the law with its openings stretched by the factor that makes them "
                         "dissipate G_F: none above f_t; the peaks converge in fewer teeth, "
                         "docs/materials.md)", choices=FITS),
        "fracture_area": Key("choice", "facet", "facet: the area a facet dissipates G_F over: "
                             "facet (its own, h t) or projected (its projection on the crack "
                             "plane, h t |n . p|, p the major principal stress direction at its "
                             "nodes at its onset: a tortuous crack dissipates G_F per unit area "
                             "of its mean plane; after Berton & Bolander 2006)",
                             choices=("facet", "projected")),
    }
    property_key = "youngs_modulus"
    element_arrays = ("fracture_energy",)  # a phase's own G_F (cement, interfaces)
    meshes = ("lattice",)  # on the facets of a triangulation
    threshold_units = STRESS
    default_criterion = "facet"
    quantities = MATERIAL
    force_variables = (
        ("facet_normal_force", "force", "facet normal force at the last step (tension "
         "positive)"),
        ("facet_shear_force", "force", "facet shear force (the beam frame's V = (M_i + M_j) / "
         "l)"),
        ("moment_i", "force length", "moment the node_i end carries (ccw positive)"),
        ("moment_j", "force length", "moment the node_j end carries (ccw positive)"))

    def __init__(self, network, young: np.ndarray, poisson: float, thickness: float,
                 threshold: np.ndarray, linear: bool, residual: float = 0.0,
                 criterion: str | None = None, fracture_energy=np.inf, softening="brittle",
                 teeth: int = 1, geometry: tuple | None = None, fracture_area="facet",
                 teeth_fit="ripple", **criterion_keys):
        """``geometry``: the lattice's (kind, alpha, min_distance), whose shear curve E and nu
        are calibrated on (:func:`shear_curve`); None: the affine closed form, exact on the
        regular lattice (element.calibration affine)."""
        curve = AFFINE if geometry is None else shear_curve(*geometry)
        length = network.lengths
        ratio, offset = facets(network)
        self.facet = np.clip(ratio, 0.0, None) * length  # h
        self.thickness = float(thickness)
        self.young = np.asarray(young, dtype=float) * np.ones(length.size)  # the material's E
        try:
            modulus, alpha = calibrate(self.young, poisson, curve)
        except ValueError as exc:
            raise SceneError(f"scene key 'element.poissons_ratio': {poisson:g}; allowed: {exc}")
        self.normal_modulus = modulus  # E_0
        self.alpha = alpha
        self.axial_stiffness = modulus * self.facet * self.thickness / length
        self.c4 = self.c2 = alpha * self.axial_stiffness * length ** 2 / 4.0
        self.ratio = 0.0
        self.shear = 0.0
        self.eccentricity = offset * length
        self.fracture_energy = np.asarray(fracture_energy, dtype=float) * np.ones(length.size)
        law = softening if np.all(np.isfinite(self.fracture_energy)) else "brittle"
        self.law = law
        self.n_teeth = teeth
        self.teeth_fit = teeth_fit
        self.fracture_area = fracture_area
        # the area each facet dissipates G_F over, over its own: NaN until its onset (projected)
        self.area_ratio = np.full(length.size, np.nan if fracture_area == "projected" else 1.0)
        self.teeth_weight, self.teeth_strength = saw_tooth(
            law, teeth, modulus, threshold, self.fracture_energy, length, teeth_fit)
        if not np.all(np.isfinite(self.teeth_strength)):
            limit = snap_back_length(law, modulus, threshold, self.fracture_energy)
            worst = int(np.argmax(np.where(np.isfinite(threshold), length / limit, 0.0)))
            raise SceneError(
                f"scene key 'lattice.spacing': {network.spacing:g} with element.softening "
                f"{law}: an element of length {length[worst]:.4g} would snap back (its law "
                f"allows {limit[worst]:.4g}: E_0 |dw/dsigma| on its steepest piece); allowed: "
                "a spacing a few times below that, or a larger element.fracture_energy")
        ElementModel.__init__(self, network, threshold, linear, residual, criterion,
                              **criterion_keys)

    @classmethod
    def check_scene(cls, element) -> None:
        """Each key's own range is all a facet needs (not a beam's theory check)."""

    @classmethod
    def scene_arguments(cls, element, network, value):
        return {"young": value, "poisson": element.poissons_ratio,
                "thickness": element.thickness, "fracture_energy": element.fracture_energy,
                "softening": element.softening, "teeth": element.teeth,
                "fracture_area": element.fracture_area, "teeth_fit": element.teeth_fit}

    @classmethod
    def shear_curve_wanted(cls, element) -> bool:
        """The scene asks for the lattice's own shear curve (:func:`shear_curve`)."""
        return element.calibration == "lattice"

    @classmethod
    def scene_stiffness(cls, element, spacing):
        """The facet's stress per unit extension, E_0 / l at l = a: the threshold (f_t, a
        stress) over it is the strain at which it fails, as a spring's f_c / k a."""
        return element.youngs_modulus / (1.0 - element.poissons_ratio) / spacing

    @property
    def property_values(self):
        return self.young

    def onset(self, elements: np.ndarray, u: np.ndarray) -> None:
        """``projected``: at a facet's first tooth, its G_F becomes G_F |n . p| (n its normal,
        the element's axis; p the major principal direction of the stress at its two nodes,
        their cells' virial): the facet's share of the crack's mean plane, normal to p. So a
        tortuous crack of facets dissipates G_F per unit area of that plane. Floored at twice
        the snap-back limit's share (an element cannot dissipate less than its law allows)."""
        if self.fracture_area != "projected" or self.teeth == 1:
            return
        new = elements[self.intact[elements] & (self.tooth[elements] == 0)
                       & np.isnan(self.area_ratio[elements])]
        if new.size == 0:
            return
        area = self.network.cell_area
        sigma = node_stress(self.network, self.chords(u), self.end_forces(u))
        i, j = self.node_i[new], self.node_j[new]
        local = sigma[i] * area[i, None, None] + sigma[j] * area[j, None, None]
        _, vectors = np.linalg.eigh(0.5 * (local + local.transpose(0, 2, 1)))
        major = vectors[:, :, -1]  # eigh: ascending, the last the most tensile
        axis = self.network.vectors[new, :2] / self.network.lengths[new, None]
        share = np.abs(np.sum(axis * major, axis=1))
        floor = 2.0 * self.network.lengths[new] / snap_back_length(
            self.law, self.normal_modulus[new], self.threshold[new], self.fracture_energy[new])
        self.area_ratio[new] = np.minimum(np.maximum(share, floor), 1.0)
        self._retooth(new)

    def _retooth(self, elements: np.ndarray) -> None:
        """The saw-tooth of ``elements`` for their G_F times their area ratio."""
        self.teeth_weight[elements], self.teeth_strength[elements] = saw_tooth(
            self.law, self.n_teeth, self.normal_modulus[elements], self.threshold[elements],
            self.fracture_energy[elements] * self.area_ratio[elements],
            self.network.lengths[elements], self.teeth_fit)

    def softening_state(self) -> dict:
        return {"area_ratio": self.area_ratio.copy()} if self.fracture_area == "projected" else {}

    def restore_softening(self, state: dict) -> None:
        if "area_ratio" in state:
            self.area_ratio = np.asarray(state["area_ratio"], dtype=float).copy()
            done = np.flatnonzero(np.isfinite(self.area_ratio))
            if done.size:
                self._retooth(done)

    def fracture_area_ratio(self) -> np.ndarray:
        return self.area_ratio.copy()

    def saw_tooth_ripple(self) -> float:
        if self.teeth == 1:
            return float("nan")
        return float(np.max(ripple(self.law, self.n_teeth, self.normal_modulus, self.threshold,
                                   self.fracture_energy, self.network.lengths,
                                   self.teeth_fit)))

    def section_width(self):
        return self.facet

    def stresses(self, forces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(sigma_n, tau) on each facet from the elements' forces (their damaged ones)."""
        area = np.where(self.facet > 0, self.facet * self.thickness, np.inf)
        return forces[:, 0] / area, forces[:, 1] / area

    def sample_size(self) -> tuple[float, float]:
        """The body the facets mesh: the nodes' box (their Voronoi cells are clipped at it)."""
        from ..geometry.lattice import node_span

        size, a = self.network.size, self.network.spacing
        return node_span(size, a, 0), node_span(size, a, 1)


CURVE_ALPHAS = (0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0)  # a geometry measured on the spot
CURVE_CELL = 32  # its cells: 32 x 32, seeds 1 and 2


def cell_shear(network, model) -> float:
    """G = 1 / S_33 of a periodic cell wrapped both ways (lem.drive.cell's measurement: the
    three unit mean strains' mean stresses, the compliance of their stiffness tensor)."""
    images, d = network.images, model.dofs
    held = np.zeros((network.n_nodes, d), dtype=bool)
    held[0, :2] = True  # the rigid translation
    period = np.array(images.period)
    system = cell_system(model.full_stiffness(), *tie_matrix(images.master,
                                                             images.shift / period, d, held,
                                                             None))
    stiffness = np.empty((3, 3))
    for column, strain in enumerate((((1.0, 0.0), (0.0, 0.0)), ((0.0, 0.0), (0.0, 1.0)),
                                     ((0.0, 0.5), (0.5, 0.0)))):
        template = np.zeros((network.n_nodes, d))
        template[:, :2] = network.positions @ np.asarray(strain).T
        _, forces, _ = system.solve(template.reshape(-1))
        virial = forces.reshape(-1, d)[:, :2].T @ network.positions / (period[0] * period[1])
        stiffness[:, column] = (virial[0, 0], virial[1, 1], 0.5 * (virial[0, 1] + virial[1, 0]))
    return 1.0 / np.linalg.inv(stiffness)[2, 2]


def measure_shear_curve(kind: str, disorder: float, min_distance: float, alphas, size: int,
                        seeds) -> tuple[tuple[float, float], ...]:
    """(alpha, G / E_0) of periodic facet cells of the geometry (E_0 = 1, facets given alpha
    directly), the mean over ``seeds``."""
    out = []
    for alpha in alphas:
        values = []
        for seed in seeds:
            if kind == "random":
                network = periodic_random_lattice(size, size, 1.0, min_distance, 0.0, seed)
            else:
                network = periodic_lattice(size, size, 1.0, disorder, 0.0, (), seed, "xy")
            threshold = np.full(network.n_elements, np.inf)
            model = FacetModel(network, 1.0 - affine_poisson(alpha), affine_poisson(alpha),
                               1.0, threshold, True)  # E = 1 - nu: E_0 = 1
            values.append(cell_shear(network, model))
        out.append((float(alpha), float(np.mean(values))))
    return tuple(out)


@lru_cache(maxsize=None)
def shear_curve(kind: str, disorder: float, min_distance: float) -> tuple:
    """The geometry's (alpha, G / E_0): the regular lattice's closed form, the random
    lattice's table at the default point process, else measured here on periodic cells of it
    (about a second, once per process)."""
    if kind == "triangular" and disorder == 0.0:
        return AFFINE
    if kind == "random" and min_distance == DEFAULT_MIN_DISTANCE:
        return RANDOM_SHEAR
    return measure_shear_curve(kind, disorder, min_distance, CURVE_ALPHAS, CURVE_CELL, (1, 2))
