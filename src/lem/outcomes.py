"""Why a solve or a run ended, by name (as PETSc's converged reasons), and the named notes a
run hands its user. Control flow reads these, never the sentences: ``status`` and a note's
text are for people."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum


class Outcome(IntEnum):
    """Why an equilibrium (a solve) or a whole run ended; the result's per-step ``outcome``
    (flag_values / flag_meanings) and its ``reason`` attribute."""

    CONVERGED = 0  # the residual met solver.tol
    ITERATION_LIMIT = 1  # solver.max_iter (or Newton's) iterations spent
    LINE_SEARCH_FAILED = 2  # no step along the search direction lowered the energy
    NO_DESCENT = 3  # Newton: no shift of the tangent gave a descent step
    NON_FINITE = 4  # forces or energy became NaN or infinite
    DIVERGED = 5  # explicit dynamics left its stability limit
    RESIDUAL_ABOVE_TOL = 6  # the linear solve's residual check failed after its refinements
    UNSTABLE_EQUILIBRIUM = 7  # still a saddle after the escapes along the lowest mode
    CONTACT_CLOSED = 8  # LAMMPS: particles without a bond came into contact
    MAX_CYCLES = 9  # relaxation cycles of one step spent (failure.max_cycles)
    REACHED_END = 10  # the run reached loading.max_strain or the end of loading.path
    SAMPLE_FAILED = 11  # the stress fell below failure.stop_stress_ratio of its peak
    NOTHING_LOADED = 12  # events: no intact element is loaded towards its threshold
    MAX_EVENTS = 13  # events: failure.max_cycles events made
    NO_LOAD_PATH = 14  # no rigid path of elements joins the grips
    SAMPLE_COLLAPSED = 15  # after breaks, no equilibrium carries the dead loads

    @property
    def meaning(self) -> str:
        return MEANINGS[self]

    @property
    def failed(self) -> bool:
        """The run did not converge: its last state is not an equilibrium of the scene."""
        return self in FAILURES


MEANINGS = {
    Outcome.CONVERGED: "converged: the residual met solver.tol",
    Outcome.ITERATION_LIMIT: "iteration limit: the iterations allowed were spent",
    Outcome.LINE_SEARCH_FAILED: "line search failed: no step lowered the energy",
    Outcome.NO_DESCENT: "no descent step: no shift of Newton's tangent gave one",
    Outcome.NON_FINITE: "non-finite: forces or energy became NaN or infinite",
    Outcome.DIVERGED: "diverged: explicit dynamics beyond its stability limit",
    Outcome.RESIDUAL_ABOVE_TOL: "residual above tol: the linear solve's check failed",
    Outcome.UNSTABLE_EQUILIBRIUM: "unstable equilibrium: a saddle after every escape",
    Outcome.CONTACT_CLOSED: "contact closed: unbonded particles touched (LAMMPS)",
    Outcome.MAX_CYCLES: "relaxation cycles spent (failure.max_cycles)",
    Outcome.REACHED_END: "reached the end of the load path",
    Outcome.SAMPLE_FAILED: "sample failed: the stress fell below its stop ratio",
    Outcome.NOTHING_LOADED: "no intact element is loaded towards its threshold",
    Outcome.MAX_EVENTS: "events spent (failure.max_cycles)",
    Outcome.NO_LOAD_PATH: "no load path: no rigid path of elements joins the grips",
    Outcome.SAMPLE_COLLAPSED: "sample collapsed: after breaks no equilibrium carries its "
                              "dead loads",
}
FAILURES = frozenset({Outcome.ITERATION_LIMIT, Outcome.LINE_SEARCH_FAILED, Outcome.NO_DESCENT,
                      Outcome.NON_FINITE, Outcome.DIVERGED, Outcome.RESIDUAL_ABOVE_TOL,
                      Outcome.UNSTABLE_EQUILIBRIUM, Outcome.CONTACT_CLOSED,
                      Outcome.MAX_CYCLES, Outcome.NO_LOAD_PATH})


def flag_attrs() -> dict:
    """The CF flag attributes of a variable of outcomes."""
    import numpy as np

    return {"flag_values": np.array([o.value for o in Outcome], dtype=np.int8),
            "flag_meanings": " ".join(o.name.lower() for o in Outcome)}


@dataclass(frozen=True)
class Note:
    """What a user must read about a run: a name that code may test (lem.studies.stability)
    and the sentence (the result's ``notes``)."""

    name: str
    text: str
