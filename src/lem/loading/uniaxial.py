"""Uniaxial tension and compression (``loading.mode: tension | compression``, sec. 4.3), with
an optional confining pressure on the free sides (``loading.confinement``: a biaxial test).

The grips hold the network's two sides across the load (lem.loading.base.end_grips); the
pressure is a dead load on the free sides' nodes by tributary length (:func:`side_pressure`),
applied first at zero strain. The test's own quantities: the free sides' lateral strain and
the Poisson ratio (mechanical families), and under a pressure the pressure and the 2D bulk
modulus at the hydrostatic state (lem.post.measure)."""

from __future__ import annotations

import numpy as np

from ..outcomes import Note
from ..variables import Variable
from .base import FORCE_PER_LENGTH, Grips, Loading, end_grips


def side_pressure(model, axis: str, pressure: float) -> np.ndarray:
    """Dead loads (N, dofs) of a pressure on the two free sides (the sides across the load):
    each side node pushed inwards by ``pressure`` times its tributary length (half the gaps to
    its neighbours along the side), scaled so that a side carries pressure x its length along
    the load (ElementModel.sample_size: eq. 2's for the paper's families) x the thickness."""
    net = model.network
    load_axis = 1 if axis == "y" else 0
    cross = 1 - load_axis
    loads = np.zeros((net.n_nodes, model.dofs))
    for nodes, inward in zip(net.sides["x" if cross == 0 else "y"], (1.0, -1.0)):
        order = nodes[np.argsort(net.positions[nodes, load_axis], kind="stable")]
        gaps = np.diff(net.positions[order, load_axis])
        share = 0.5 * (np.append(gaps, 0.0) + np.insert(gaps, 0, 0.0))
        side = model.sample_size()[load_axis] * model.thickness  # the side's area
        loads[order, cross] += inward * pressure * share * (side / share.sum())
    return loads


class Uniaxial(Loading):
    """The grips pulled apart (tension) or pushed together (compression) along the load."""

    periodic = True
    pressure = True
    variables = (
        Variable("lateral_strain", ("step",), "1", "strain of the free sides across the load "
                 "(their mean displacement apart over eq. 2's length)", "mechanical"),
        Variable("confining_pressure", (), FORCE_PER_LENGTH, "pressure on the free sides "
                 "(loading.confinement), applied before the axial strain", "confined"),
        Variable("bulk_modulus", (), FORCE_PER_LENGTH, "2D bulk modulus p / (-volumetric "
                 "strain) at the hydrostatic state (axial stress -p) of the pressure row and "
                 "the first strain step superposed; NaN if that step broke elements",
                 "confined"),
        Variable("poisson_ratio", (), "1", "Poisson ratio (homogeneous strain fitted to the "
                 "load-carrying nodes' displacements; confined: the free sides' strain "
                 "increment over the first strain step)", "mechanical"),
    )

    def __init__(self, name: str, sign: float, help: str, exact_auto: str = ""):
        self.name, self.sign, self.help = name, sign, help
        self.buckles = sign < 0  # in tension nothing in the exact model can buckle
        self.exact_auto = exact_auto

    def grips(self, model, loading) -> Grips:
        return end_grips(model, loading.axis, loading.grips)

    def dead_loads(self, model, loading) -> np.ndarray | None:
        return side_pressure(model, loading.axis, loading.confinement) \
            if loading.confinement else None

    def derived(self, run, measures) -> dict:
        out = {}
        if run.length_dofs >= 2:
            out["poisson_ratio"] = measures.poisson_ratio
            out["lateral_strain"] = run.history.lateral_strain
        if run.scene.loading.confinement > 0:
            out["confining_pressure"] = run.scene.loading.confinement
            out["bulk_modulus"] = measures.bulk_modulus
        return out

    def notes(self, scene, linear: bool, exact: bool, can_buckle: bool) -> list[Note]:
        if linear and self.buckles and can_buckle and not exact:
            return [Note("linear_cannot_buckle", "the small-displacement model cannot buckle: "
                         "under compression its stresses hold only below the buckling strain "
                         "of the sample; solver.method: cg follows the buckled branch "
                         "(docs/solvers.md)")]
        return []


TENSION = Uniaxial("tension", 1.0, "uniaxial tension (sec. 4.3)")
COMPRESSION = Uniaxial(
    "compression", -1.0, "uniaxial compression",
    exact_auto="only the geometrically exact model (eq. 15) can buckle, and Newton on its "
               "tangent settles the near-mechanisms of a compressed, cracking sample where NCG "
               "stalls")
