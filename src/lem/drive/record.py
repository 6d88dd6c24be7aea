"""What a finished simulation hands on: a frozen record of plain arrays.

The driver (driver.py) records a load path row by row (:class:`History`, :class:`Breaks`) and,
when it finishes, freezes what post-processing needs into a :class:`RunRecord`: the sample's
geometry, the family's declarations, the history, the states and the element forces at them.
Post-processing (lem.post) reads only this record; it never re-enters a model or a kernel.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry.network import Network
from ..loading import Grips
from ..outcomes import Outcome
from ..scene import Scene


@dataclass(frozen=True)
class Progress:
    """What a run reports after each load step or event (``simulate(progress=...)``)."""

    unit: str  # "step" or "event"
    done: int  # steps or events so far
    total: int | None  # the load path's steps; None for events (not known ahead)
    strain: float  # applied strain now
    max_strain: float  # loading.max_strain
    stress: float  # stress carried now [force / length]
    broken: int  # elements broken so far


@dataclass
class History:
    """What one load path records, row by row (row 0 is the unloaded state)."""

    strain: list = field(default_factory=lambda: [0.0])
    stress: list = field(default_factory=lambda: [0.0])
    elastic_stress: list = field(default_factory=lambda: [0.0])  # before the row's breaks
    energy: list = field(default_factory=lambda: [0.0])  # elastic energy after the row
    n_broken: list = field(default_factory=lambda: [0])
    iterations: list = field(default_factory=lambda: [0])
    cycles: list = field(default_factory=lambda: [0])
    residual: list = field(default_factory=lambda: [0.0])
    converged: list = field(default_factory=lambda: [True])
    wall_time: list = field(default_factory=lambda: [0.0])
    lateral_strain: list = field(default_factory=lambda: [0.0])  # of the free sides
    outcome: list = field(default_factory=lambda: [0])  # lem.outcomes.Outcome of the row
    failures: list = field(default_factory=lambda: [0])  # failure events so far (teeth too)
    gauge: list = field(default_factory=lambda: [0.0])  # the test's gauge (a notch's CMOD)

    def frozen(self) -> "Rows":
        return Rows(np.asarray(self.strain, dtype=float), np.asarray(self.stress, dtype=float),
                    np.asarray(self.elastic_stress, dtype=float),
                    np.asarray(self.energy, dtype=float),
                    np.asarray(self.n_broken, dtype=np.int64),
                    np.asarray(self.iterations, dtype=np.int64),
                    np.asarray(self.cycles, dtype=np.int64),
                    np.asarray(self.residual, dtype=float), np.asarray(self.converged, dtype=bool),
                    np.asarray(self.wall_time, dtype=float),
                    np.asarray(self.lateral_strain, dtype=float),
                    np.asarray(self.outcome, dtype=np.int8),
                    np.asarray(self.failures, dtype=np.int64),
                    np.asarray(self.gauge, dtype=float))


HISTORY_COLUMNS = ("strain", "stress", "elastic_stress", "energy", "n_broken", "iterations",
                   "cycles", "residual", "converged", "wall_time", "lateral_strain", "outcome",
                   "failures", "gauge")


@dataclass(frozen=True)
class Rows:
    """The history of a finished run, one array per column (the step dim of the result)."""

    strain: np.ndarray  # imposed strain (field for fuses), signed
    stress: np.ndarray  # response after the row's breaks
    elastic_stress: np.ndarray  # response at the row's first equilibrium
    energy: np.ndarray
    n_broken: np.ndarray
    iterations: np.ndarray
    cycles: np.ndarray
    residual: np.ndarray
    converged: np.ndarray  # bool
    wall_time: np.ndarray  # s
    lateral_strain: np.ndarray  # the free sides' strain across the load (grips.lateral_strain)
    outcome: np.ndarray  # int8: how the row's equilibria ended (lem.outcomes.Outcome)
    failures: np.ndarray  # failure events (breaks and teeth) up to the row's end
    gauge: np.ndarray  # the test's gauge at the row (NaN where it has none)


@dataclass
class Breaks:
    """Every break in order: the element, the macroscopic stress of the state it broke from
    (the load of a load-controlled test, for bursts) and the elastic energy released at fixed
    grips (shared equally by the elements broken together)."""

    element: list = field(default_factory=list)
    stress: list = field(default_factory=list)
    energy_released: list = field(default_factory=list)
    tooth: list = field(default_factory=list)  # the tooth entered (the teeth count: broken)
    pending: tuple = ()  # (first index, count, energy before) awaiting the next equilibrium

    def frozen(self) -> "BreakLog":
        return BreakLog(np.asarray(self.element, dtype=np.int64),
                        np.asarray(self.stress, dtype=float),
                        np.asarray(self.energy_released, dtype=float),
                        np.asarray(self.tooth, dtype=np.int64))


@dataclass(frozen=True)
class BreakLog:
    element: np.ndarray  # (B,) in order of breaking (every failure event: teeth too)
    stress: np.ndarray  # macroscopic stress of the state it broke from
    energy_released: np.ndarray
    tooth: np.ndarray  # the tooth the element entered (the teeth count: it broke)


@dataclass(frozen=True)
class RunRecord:
    """A finished simulation (``lem.simulate``): plain data, nothing live."""

    scene: Scene
    network: Network  # the sample's geometry (frozen): nodes, elements, labels, cells
    grips: Grips
    # what the family declared (lem.elements.base.ElementModel)
    family: str
    dofs: int
    length_dofs: int
    linear: bool  # the small-displacement model
    quantities: dict  # role -> (name, units, long_name)
    node_variables: tuple
    force_variables: tuple
    threshold_units: str
    # the elements
    threshold: np.ndarray  # (M,) drawn rupture thresholds
    properties: dict  # the family's property_key -> (M,) drawn values (k, E_b or g)
    section_width: np.ndarray | None  # (M,) a beam's b; None for families without a section
    sample_size: tuple  # (width, height) as the tests measure them (ElementModel.sample_size)
    thickness: float  # out of plane (1: the paper's unit thickness)
    teeth: int  # saw-tooth steps of a failure (1: elastic-brittle)
    element_damage: np.ndarray  # (M,) 1 - the secant weight at the end (1: broken)
    fracture_area_ratio: np.ndarray  # (M,) the area each dissipates G_F over / its facet's
    saw_tooth_ripple: float  # the teeth's largest factor above the curve (NaN: no saw-tooth)
    # the load path
    history: Rows
    breaks: BreakLog
    broken_step: np.ndarray  # (M,) int, -1 where intact
    # the states and what the elements carry in them
    u_final: np.ndarray  # (N, dofs) at the last row
    gradient: np.ndarray  # (N, dofs) energy gradient at u_final: forces the supports exert
    forces: np.ndarray  # (M, len(force_variables)) at u_final
    chords: np.ndarray | None  # (M, 2) element vectors the forces act along, at u_final
    end_forces: np.ndarray | None  # (M, 2) force of each element on its node i, at u_final
    u_elastic: np.ndarray  # first equilibrium, before any break there (E, nu)
    elastic_carrying: np.ndarray  # (N,) bool: nodes carrying load in u_elastic
    elastic_end_forces: np.ndarray | None  # (M, 2) at u_elastic (granular networks)
    # how it ran
    method: str
    method_reason: str
    ordering: str  # the small-displacement factor's elimination order (metis, geometric)
    status: str  # how it ended, in words
    reason: Outcome  # and by name
    notes: tuple  # lem.outcomes.Note: what a user must read (result attrs)
    factorisations: int
    updates: int  # rank-1 terms added to factors instead of refactorising (solve/updates.py)
    wall_time: float  # s, the simulation (not the post-processing)
    step_overshoot: float  # largest failure index - 1 at a step's first failure check

    @property
    def converged(self) -> bool:
        """The run ended for a reason that is not a solver's failure (a collapse's last row
        has no equilibrium, and is the sample's failure)."""
        return not self.reason.failed
