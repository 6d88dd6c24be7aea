"""The interface every element family offers the driver, the solvers and the result (sec. 3, 4).

A model holds one family's elements on a network: per-element property arrays, rupture
thresholds, which elements are intact, and which are dormant (left out of the solves because
they hang from a node no other element holds; :func:`lem.drive.grips.stabilise`). Displacements
and gradients are ``(N, dofs)`` arrays: 1 dof per node for fuses (the potential), 2 for springs
(u_x, u_y), 3 for beams (u_x, u_y, rotation). Breaking an element or making it dormant bumps
``version``, so cached matrices and factors know they are stale. Failure is a criterion object
(:mod:`lem.elements.criteria`) chosen by ``element.criterion``, not a subclass.

A family is one module: a subclass of :class:`ElementModel` that declares what it is (the class
attributes below: its scene keys, its quantities and their units, its criteria's default) and
implements the abstract methods (the kernels); one line in ``lem.elements.FAMILIES`` makes it a
value of ``element.type``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
import scipy.sparse as sp

from ..geometry.dual import facet_ratio
from ..geometry.network import Network
from ..keys import Key
from .assembly import free_matrix
from .registry import CRITERIA, criteria_of

FORCE_PER_LENGTH = "force / length (2D stress, unit thickness)"

# The quantities of a family by role (lem.result names its variables from them): name, units,
# long_name. Springs and beams are mechanical, fuses electrical (sec. 3; Herrmann & Roux).
MECHANICAL = {
    "modulus": ("young_modulus", FORCE_PER_LENGTH,
                "Young modulus (initial slope of stress vs strain)"),
    "strength": ("failure_stress", FORCE_PER_LENGTH,
                 "failure stress sigma_Y (peak stress; negative in compression)"),
    "peak_load": ("failure_strain", "1", "strain at the peak stress"),
    "load": ("strain", "1", "imposed strain (grip displacement / L, eq. 2)"),
    "response": ("stress", FORCE_PER_LENGTH,
                 "stress (grip reaction / width, eq. 2) after the row's failures"),
    "elastic": ("elastic_stress", FORCE_PER_LENGTH,
                "stress at the row's first equilibrium, before its failures"),
    "energy": ("energy", "force length", "elastic energy stored after the row (eq. 17)"),
}
ELECTRICAL = {
    "modulus": ("conductivity", "current / potential",
                "conductivity (current density over field, initial slope)"),
    "strength": ("failure_current", "current / length",
                 "failure current (peak current per unit width)"),
    "peak_load": ("failure_field", "potential / length", "field at the peak current"),
    "load": ("field", "potential / length", "imposed field (potential drop / L, eq. 2)"),
    "response": ("current", "current / length",
                 "current per unit width through the grips after the row's failures"),
    "elastic": ("elastic_current", "current / length",
                "current per unit width at the row's first equilibrium, before failures"),
    "energy": ("energy", "power", "elastic energy stored after the row (eq. 17)"),
}
ROLES = tuple(MECHANICAL)

# The element keys of every family: threshold and the disorder of thresholds and of the
# family's property (its ``property_key``).
COMMON_KEYS = {
    "threshold": Key("float", 0.01, "rupture threshold: force f_c (spring, eq. 4), axial "
                     "force F_c = sigma_c A (beam) or current i_c (fuse); .inf = unbreakable",
                     low=0, low_open=True, allow_inf=True, unit="force", per_phase=True),
    "threshold_spread": Key("float", 0.0, "threshold disorder: each threshold uniform in "
                            "[f_c (1 - w), f_c (1 + w)], w this value (0: none)", low=0,
                            high=1, high_open=True, per_phase=True),
    "weibull_modulus": Key("float", float("inf"), "threshold disorder: each threshold "
                           "Weibull of shape m = this value and scale f_c (.inf: none); not "
                           "with threshold_spread", low=0, low_open=True, allow_inf=True,
                           per_phase=True),
    "stiffness_spread": Key("float", 0.0, "stiffness disorder: each element's k, E_b or g "
                            "times a factor uniform in [1 - w, 1 + w] (0: none)", low=0,
                            high=1, high_open=True, per_phase=True),
}


STIFFNESS_SCALING = Key(
    "choice", "uniform", "the element property (a spring's k, a beam's E_b) per element: "
    "uniform; inverse_length: times a / l0 (a spring of fixed section and modulus, k = EA/l, "
    "on a disordered mesh); voronoi: times sqrt3 h/l0, h the element's Voronoi facet, and a "
    "beam's E_b also by a / l0, so that its E_b A / l follows h / l0 (the regular lattice's "
    "interior keeps its value; Bolander & Saito's elastically uniform network, "
    "lem.geometry.dual)", choices=("uniform", "inverse_length", "voronoi"))


def scaled(scaling: str, network, value: np.ndarray, section: bool = False) -> np.ndarray:
    """``value`` (per element) under ``element.stiffness_scaling``; negative Voronoi facets
    (a non-Delaunay mesh) are clipped to 0. ``section``: the element's own stiffness already
    grows with its length (a beam's E_b A / l with A = (C_r l)^2), so the Voronoi scaling also
    takes a / l off: its axial stiffness then follows h / l as a spring's does."""
    if scaling == "inverse_length":
        return value * network.spacing / network.lengths
    if scaling == "voronoi":
        value = value * np.sqrt(3.0) * np.clip(facet_ratio(network), 0.0, None)
        return value * network.spacing / network.lengths if section else value
    return value


class ElementModel(ABC):
    """One element family on a network: its state, matrices and what the driver reads."""

    # ---- what a family declares ----------------------------------------------------------
    family: ClassVar[str]  # the value of element.type
    help: ClassVar[str]  # one line for element.type's help
    dofs: ClassVar[int]  # dofs per node
    length_dofs: ClassVar[int]  # the leading dof columns that are displacements (lengths)
    keys: ClassVar[dict[str, Key]]  # the family's own element keys (besides COMMON_KEYS)
    property_key: ClassVar[str]  # its per-element modulus-like key (k, E_b, g): phases set it
    threshold_units: ClassVar[str]  # units of element.threshold
    default_criterion: ClassVar[str]  # element.criterion when unset (lem.elements.criteria)
    quantities: ClassVar[dict]  # role -> (name, units, long_name): MECHANICAL or ELECTRICAL
    # (name, units, long_name) of each dof column and of each column of forces()
    node_variables: ClassVar[tuple]
    force_variables: ClassVar[tuple]
    # a softening family's saw-tooth (lem.elements.softening): (M, N) each element's secant
    # weights and strength factors, tooth by tooth; None: elastic-brittle (one tooth)
    teeth_weight: np.ndarray | None = None
    teeth_strength: np.ndarray | None = None
    thickness: float = 1.0  # out of plane: stresses are forces over it
    # the units of its stresses (and of the loadings' strengths, lem.result.with_units):
    # per unit thickness, or per area for a family with a thickness of its own
    stress_units: ClassVar[str] = FORCE_PER_LENGTH
    element_arrays: ClassVar[tuple[str, ...]] = ()  # per-phase keys it takes per element
    meshes: ClassVar[tuple[str, ...]] = ("lattice", "bonds")  # model meshes it can be on

    def __init__(self, network: Network, threshold: np.ndarray, linear: bool,
                 residual: float = 0.0, criterion: str | None = None, **criterion_keys):
        """``residual``: the stiffness a broken element keeps, relative to its own
        (solver.residual_stiffness: with it the stiffness keeps its structure and stays
        definite through the whole fracture, so the small-displacement solves update one
        factor, lem.solve.updates; 0 removes it). ``criterion``: a name of
        lem.elements.CRITERIA (the family's default if None) with its keys."""
        self.network = network
        self.positions = np.ascontiguousarray(network.positions)
        self.node_i = np.ascontiguousarray(network.node_i, dtype=np.int64)
        self.node_j = np.ascontiguousarray(network.node_j, dtype=np.int64)
        if threshold.shape != (network.n_elements,):
            raise ValueError("threshold must hold one value per element")
        self.threshold = threshold
        self.strength = threshold.copy()  # the failure criterion's, lowered tooth by tooth
        self.tooth = np.zeros(network.n_elements, dtype=np.int64)
        self.failures = 0  # failure events so far (breaks and teeth), in order
        self.linear = bool(linear)
        self.residual = float(residual)
        self.intact = np.ones(network.n_elements, dtype=bool)
        self.dormant = np.zeros(network.n_elements, dtype=bool)
        self._weights = np.ones(network.n_elements)
        self.version = 0
        self.pattern = network.pattern  # where assemble() scatters (lem.elements.assembly)
        self._size = self.dofs * self.dofs * int(self.pattern.node_ptr[-1])  # full matrix nnz
        self._update()
        name = criterion or self.default_criterion
        if name not in CRITERIA or self.family not in CRITERIA[name].families:
            raise ValueError(f"criterion {name!r} is not one of {self.family}'s: "
                             f"{', '.join(criteria_of(self.family))}")
        self.criterion = CRITERIA[name](self, **criterion_keys)

    @classmethod
    def from_scene(cls, element, network: Network, threshold: np.ndarray, value: np.ndarray,
                   linear: bool, residual: float, extra: dict | None = None) -> "ElementModel":
        """The model of a scene's ``element`` section (an object with the family's keys as
        attributes) on ``network``, with the per-element ``threshold``, property ``value`` and
        ``extra`` arrays (``element_arrays``) already drawn (lem.drive.sample), and the
        criterion it names with its keys."""
        criterion = {k: getattr(element, k) for k in CRITERIA[element.criterion].keys}
        arguments = {**cls.scene_arguments(element, network, value), **(extra or {})}
        return cls(network, threshold=threshold, linear=linear, residual=residual,
                   criterion=element.criterion, **arguments, **criterion)

    @classmethod
    @abstractmethod
    def scene_arguments(cls, element, network: Network, value: np.ndarray) -> dict:
        """The family's own constructor arguments from its scene keys and the drawn values of
        its ``property_key``."""

    @classmethod
    def shear_curve_wanted(cls, element) -> bool:
        """The family calibrates on its lattice's shear curve (facets): the scene's lattice
        geometry, (kind, alpha, min_distance), is then its ``geometry`` argument."""
        return False

    @classmethod
    def check_scene(cls, element) -> None:
        """Refuse (SceneError, naming the key) a combination of the family's own keys that
        cannot run; none by default."""

    @classmethod
    @abstractmethod
    def scene_stiffness(cls, element, spacing: float) -> float | None:
        """The axial stiffness k (force per unit extension) of an element of the scene's keys
        at the lattice spacing: what auto's estimate of the small-displacement model's error
        reads (lem.drive.auto); None for a linear family, which has no other model."""

    # ---- kernels ---------------------------------------------------------------------------
    @abstractmethod
    def _update(self, elements: np.ndarray | None = None) -> None:
        """Recompute the kernels' per-element arrays after a change of ``weights``: of the
        given elements (a break), or of all (None)."""

    @abstractmethod
    def energy_gradient(self, u: np.ndarray, grad: np.ndarray) -> float:
        """Total energy (eq. 17) at ``u`` (N, dofs) and its gradient into ``grad`` (N, dofs):
        forces on nodes (force units; moments for rotations)."""

    @abstractmethod
    def line_derivatives(self, u: np.ndarray, direction: np.ndarray,
                         t: float) -> tuple[float, float]:
        """First and second derivative of ``phi(t) = U(u + t direction)`` (the NCG line
        search)."""

    @abstractmethod
    def forces(self, u: np.ndarray) -> np.ndarray:
        """``(M, len(force_variables))``: each element's forces at ``u`` (0 where left out),
        in the units of ``force_variables``; column 0 is the radial force (current)."""

    @abstractmethod
    def element_stiffness(self, elements: np.ndarray) -> np.ndarray:
        """``(k, 2 dofs, 2 dofs)``: the small-displacement stiffness of each given element at
        full strength, on its local dofs ``[node_i dofs, node_j dofs]`` in global axes."""

    @abstractmethod
    def assemble(self, data: np.ndarray) -> None:
        """Add the small-displacement stiffness of the current weights into ``data``, the full
        CSR of the network's pattern (lem.elements.assembly.scatter)."""

    @abstractmethod
    def assemble_tangent(self, u: np.ndarray, data: np.ndarray) -> None:
        """Add the Hessian of the model's energy at ``u`` into ``data`` (as :meth:`assemble`)."""

    # ---- state -----------------------------------------------------------------------------
    @property
    def active(self) -> np.ndarray:
        """Elements the solves see: intact and not dormant."""
        return self.intact & ~self.dormant

    @property
    def weights(self) -> np.ndarray:
        """Per element, the share of its stiffness the solves see: 1 active, ``residual``
        broken, 0 dormant (kept current, not recomputed: read it, do not change it)."""
        return self._weights

    @property
    def n_nodes(self) -> int:
        return self.positions.shape[0]

    @property
    def n_dofs(self) -> int:
        return self.dofs * self.n_nodes

    def zeros(self) -> np.ndarray:
        return np.zeros((self.n_nodes, self.dofs))

    @property
    def teeth(self) -> int:
        """Saw-tooth steps of each element's failure (1: elastic-brittle)."""
        return 1 if self.teeth_weight is None else self.teeth_weight.shape[1]

    def break_elements(self, elements: np.ndarray) -> None:
        """Rupture (sec. 4.3): the element is gone from then on (but for its ``residual``)."""
        self.intact[elements] = False
        self._weights[elements] = self.residual
        self.failures += int(np.size(elements))
        self.version += 1
        self._update(elements)

    def fail(self, elements: np.ndarray) -> np.ndarray:
        """One failure event of each (distinct) element: its next tooth, a reduced stiffness
        and strength (the saw-tooth of its softening law), or its rupture after the last.
        Returns the elements that broke."""
        if self.teeth == 1:
            self.break_elements(elements)
            return elements
        nxt = self.tooth[elements] + 1
        done = nxt >= self.teeth
        soft, k = elements[~done], nxt[~done]
        if soft.size:
            self.tooth[soft] = k
            self._weights[soft] = self.teeth_weight[soft, k]
            self.strength[soft] = self.threshold[soft] * self.teeth_strength[soft, k]
            self.failures += soft.size
            self.version += 1
            self._update(soft)
        broke = elements[done]
        if broke.size:
            self.break_elements(broke)
        return broke

    def onset(self, elements: np.ndarray, u: np.ndarray) -> None:
        """Before ``elements`` fail at the state ``u`` (or one proportional to it by a positive
        factor): a family whose softening is set by the state at its onset sets it here
        (lem.elements.facet: the crack plane its fracture energy is projected on)."""

    def softening_state(self) -> dict:
        """The arrays :meth:`onset` set, for a checkpoint (lem.drive.checkpoint)."""
        return {}

    def restore_softening(self, state: dict) -> None:
        """Put back what :meth:`softening_state` returned (before the breaks are replayed)."""

    def fracture_area_ratio(self) -> np.ndarray:
        """Per element, the area its fracture energy is dissipated over, over its own facet's
        (1; lem.elements.facet's ``projected``: the facet's projection on its crack plane)."""
        return np.ones(self.network.n_elements)

    def saw_tooth_ripple(self) -> float:
        """The largest factor a softening family's teeth ride above its curve
        (lem.elements.softening.ripple; NaN without a saw-tooth)."""
        return float("nan")

    def tooth_weights(self) -> np.ndarray | float:
        """Each element's secant weight on its current tooth (1: elastic-brittle)."""
        if self.teeth == 1:
            return 1.0
        return self.teeth_weight[np.arange(self.tooth.size), self.tooth]

    def damage(self) -> np.ndarray:
        """Per element, 1 - its secant weight (0 intact and undamaged, 1 broken)."""
        return np.where(self.intact, 1.0 - self.tooth_weights(), 1.0)

    def set_dormant(self, dormant: np.ndarray) -> None:
        """Leave the given elements out of the solves (they stay intact)."""
        self.dormant = dormant.copy()
        self._weights = np.where(self.active, self.tooth_weights(),
                                 np.where(self.intact, 0.0, self.residual))
        self.version += 1
        self._update()

    # ---- matrices --------------------------------------------------------------------------
    def stiffness_matrix(self, free_index: np.ndarray, prescribed: np.ndarray):
        """Small-displacement stiffness on the free dofs (CSR) and ``-K_fp u_p``."""
        data = np.zeros(self._size)
        self.assemble(data)
        return free_matrix(self.pattern, self.dofs, data, free_index, prescribed)

    def tangent_matrix(self, u: np.ndarray, free_index: np.ndarray) -> sp.csr_matrix:
        """Hessian of the model's energy at ``u`` on the free dofs."""
        data = np.zeros(self._size)
        self.assemble_tangent(u, data)
        return free_matrix(self.pattern, self.dofs, data, free_index, np.zeros(self.n_dofs))[0]

    def full_stiffness(self) -> sp.csr_matrix:
        """Small-displacement stiffness on every dof (tests, rigid-mode checks)."""
        data = np.zeros(self._size)
        self.assemble(data)
        indptr, indices = self.pattern.dof_csr(self.dofs)
        n = self.n_dofs
        return sp.csr_matrix((data, indices, indptr), shape=(n, n))

    # ---- failure ---------------------------------------------------------------------------
    def failure_index(self, u: np.ndarray) -> np.ndarray:
        """Per element: >= 1 means it breaks (0 for elements already broken)."""
        index = self.criterion.index(self.forces(u))
        index[~self.intact] = 0.0
        return index

    def load_factors(self, u_unit: np.ndarray) -> np.ndarray:
        """Per element, the load factor ``lambda > 0`` at which ``failure_index`` reaches 1 when
        the state is ``lambda u_unit`` (inf if never, and for broken elements)."""
        lam = self.criterion.load_factors(self.forces(u_unit))
        lam[~self.intact] = np.inf
        return lam

    # ---- what the driver and the record read -----------------------------------------------
    def load_measure(self, u: np.ndarray) -> np.ndarray:
        """A per-element magnitude of what it carries (force units), for carrying_nodes: the
        first force column (radial force, current) unless the family says otherwise."""
        return np.abs(self.forces(u)[:, 0])

    def carrying_nodes(self, u: np.ndarray, rel: float = 1e-6) -> np.ndarray:
        """Nodes with at least one element carrying more than ``rel`` times the largest load:
        the load-bearing part of the sample (dormant, loose and unloaded parts carry none)."""
        f = self.load_measure(u)
        carry = np.flatnonzero(f > rel * f.max()) if f.size and f.max() > 0 else []
        out = np.zeros(self.n_nodes, dtype=bool)
        out[self.node_i[carry]] = out[self.node_j[carry]] = True
        return out

    def chords(self, u: np.ndarray) -> np.ndarray:
        """Element vectors ``x_j - x_i`` (M, 2) in the frame the model's forces act in: the
        reference chord for the small-displacement model, the current one otherwise."""
        r = self.network.vectors[:, :2].copy()
        if not self.linear:
            r += u[self.node_j, :2] - u[self.node_i, :2]
        return r

    def end_forces(self, u: np.ndarray, forces: np.ndarray | None = None) -> np.ndarray:
        """Force (M, 2) each element exerts on its node i (node j gets the opposite): the
        radial force along the chord plus, for beams, the shear force across it (sec. 3);
        0 for dormant elements, the residual stiffness's force for broken ones (so that every
        node balances). ``forces``: :meth:`forces` at ``u`` if already known. Mechanical
        families only."""
        if self.length_dofs < 2:
            raise ValueError(f"{self.family} elements carry no forces (no displacements)")
        f = self.forces(u) if forces is None else forces
        r = self.chords(u)
        length = np.linalg.norm(r, axis=1)[:, None]
        # an element whose ends met (a broken one, in the exact model) carries no force
        t = np.divide(r, length, out=np.zeros_like(r), where=length > 0)
        out = f[:, :1] * t
        if f.shape[1] > 1:  # beams: shear (M_i + M_j) / l across the chord (beam.py, _local)
            out += f[:, 1:2] * np.column_stack([t[:, 1], -t[:, 0]])
        return out

    def section_width(self) -> np.ndarray | None:
        """Per element, the width of its section (a beam's b), where the family has one: the
        contact length of a bond in the beam-particle model (post/contacts.py)."""
        return None

    @property
    @abstractmethod
    def axial(self) -> np.ndarray:
        """Per element, force per unit extension (k, E_b A / l, g) at full strength."""

    @property
    def property_values(self) -> np.ndarray:
        """Per element, the value of the family's ``property_key`` it was built with (drawn per
        element and per phase, lem.drive.sample): ``axial`` where the property is the force per
        unit extension itself (springs' k, fuses' g); beams return E_b."""
        return self.axial

    def unit_force(self) -> float:
        """Typical element force at unit strain (``k a``): the residual's yardstick."""
        k = self.axial[self.intact]
        return (float(k.mean()) if k.size else 1.0) * self.network.spacing

    def residual_weights(self) -> np.ndarray | None:
        """Per dof, what turns a gradient entry into a force (1 for forces, 1/a for moments);
        None: every entry is a force already."""
        return None

    def masses(self) -> np.ndarray | None:
        """Per dof, the inertia of the dynamic method; None: unit nodal masses."""
        return None

    def sample_size(self) -> tuple[float, float]:
        """The sample's width and height as its tests measure them: eq. 2's (a row and a
        column beyond the node span, the paper's convention) unless the family meshes the
        nodes' box itself."""
        return tuple(float(v) for v in self.network.size)

    def rigid_modes(self, positions: np.ndarray) -> np.ndarray:
        """``(n_modes, N, dofs)``: the zero-energy motions of a free piece; for the planar
        families two translations and a rotation (which turns a beam's nodes too)."""
        modes = np.zeros((3, positions.shape[0], self.dofs))
        modes[0, :, 0] = 1.0
        modes[1, :, 1] = 1.0
        modes[2, :, 0] = -positions[:, 1]
        modes[2, :, 1] = positions[:, 0]
        modes[2, :, 2:] = 1.0
        return modes
