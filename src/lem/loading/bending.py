"""Three-point bending (``loading.mode: bending``): two supports on the low side
``loading.span`` of the node span apart about the middle (a pin and a roller), the load on the
high side's nodes within ``loading.contact / 2`` spacings of the middle, moved towards the
supports by ``strain * S``; strain is the deflection over the span S, the response the load P
per unit thickness, the flexural strength 3 P_max S / (2 h^2) over the net section
(docs/running.md, "Three-point bending")."""

from __future__ import annotations

import numpy as np

from ..errors import SceneError
from ..geometry.lattice import node_span
from ..keys import Key
from ..solve.constraints import Constraints
from ..variables import Attribute, Variable
from .base import FORCE_PER_LENGTH, Gauge, Grips, Loading, Requires
from .brazilian import CONTACT

# the roles of lem.elements.base, named for the load P at mid-span and the deflection over S
BENDING = {
    "modulus": ("bending_stiffness", "force", "initial slope of P against the deflection ratio"),
    "strength": ("peak_bending_load", "force", "peak load P at mid-span (negative: downwards)"),
    "peak_load": ("failure_deflection_ratio", "1", "deflection ratio at the peak load"),
    "load": ("deflection_ratio", "1", "load-point deflection / span S"),
    "response": ("bending_load", "force", "load per unit thickness P at mid-span after the "
                 "row's failures (negative: downwards)"),
    "elastic": ("elastic_bending_load", "force", "load P at the row's first equilibrium"),
}
SPAN = Key("float", 0.8, "bending: support span S as a fraction of the node span across the "
           "load", low=0, high=1, low_open=True)
PLATEN = Key("choice", "bonded", "bending: the load platen's contact: bonded (every contact "
             "node moves with the platen) or unilateral (a node leaves it where the platen "
             "would pull it and comes back where it would pass through the platen's face: a "
             "platen pushes, lem.drive.contact; solver.method event)",
             choices=("bonded", "unilateral"))
REQUIRES = Requires(length_dofs=2, dofs_why="a beam bends: it needs two displacement dofs "
                    "per node", meshes=("lattice",),
                    mesh_why="the bonded models have no beam to bend")


def _face_notches(notches, axis: int):
    """Each notch cut into the supports' face: (its mouth's position across the load, its
    depth, the span it covers across the load), fractions of the node spans."""
    for seg in notches:
        (x0, y0), (x1, y1) = (seg[0], seg[1]), (seg[2], seg[3])
        along, across = ((y0, y1), (x0, x1)) if axis == 1 else ((x0, x1), (y0, y1))
        if min(along) == 0.0:
            yield (across[0] if along[0] == 0.0 else across[1], max(along),
                   min(across), max(across))


def notch_cut(notches, axis: int) -> float:
    """How deep (a fraction of the node span along the load) notches cut into the supports'
    face at mid-span (``[0.5, 0, 0.5, d]`` cuts d); 0 for none."""
    return max((depth for _, depth, low, high in _face_notches(notches, axis)
                if low <= 0.5 <= high), default=0.0)


def face_notch(notches, axis: int) -> tuple[float, float] | None:
    """The notch cut into the supports' face nearest mid-span, anywhere along the beam (an
    off-centre notch: a mixed-mode test): its mouth's position across the load and its depth,
    fractions of the node spans (the deeper of two as near); None for none."""
    found = min(_face_notches(notches, axis), key=lambda n: (abs(n[0] - 0.5), -n[1]),
                default=None)
    return None if found is None else found[:2]


def ligament(run) -> float:
    """The depth of a bent beam's net section: its depth (eq. 2's for the paper's families,
    a row holding a strip of sqrt(3)/2 a: the bending stiffness is Timoshenko's for it,
    docs/running.md; the nodes' box for facets) less the notch cut into the supports' face
    at mid-span."""
    axis, net = run.grips.load_axis, run.network
    depth, span = float(run.sample_size[axis]), node_span(net.size, net.spacing, axis)
    return depth - notch_cut(run.scene.lattice.notch, axis) * span


def mouth_gauge(model, scene) -> Gauge | None:
    """A notched beam's crack-mouth opening (CMOD): the supports' face nodes nearest the
    notch's mouth on either side (the notch nearest mid-span, :func:`face_notch`), their
    displacement across the load apart; None without a notch in that face."""
    axis = 1 if scene.loading.axis == "y" else 0
    notch = face_notch(scene.lattice.notch, axis)
    if notch is None or notch[1] == 0.0:
        return None
    net, cross = model.network, 1 - axis
    low = net.sides[scene.loading.axis][0]
    mouth = notch[0] * node_span(net.size, net.spacing, cross)
    place = net.positions[low, cross]
    left, right = low[place < mouth], low[place > mouth]
    if not (left.size and right.size):
        return None
    return Gauge(int(left[np.argmax(net.positions[left, cross])]),
                 int(right[np.argmin(net.positions[right, cross])]), cross)


def gauged(run) -> dict:
    """The crack-mouth opening of a run that measured it (one gauge: the notch's)."""
    return {"cmod": run.history.gauge} if np.isfinite(run.history.gauge).any() else {}


CMOD = Variable("cmod", ("step",), "length", "crack-mouth opening displacement: the notch's "
                "mouth nodes apart across the load (a notched beam)", "gauged")


def beam_grips(model, axis: str, span: float, contact: float, points: tuple) -> Grips:
    """A beam bent along ``axis``: two supports on the low side ``span`` (a fraction of the
    node span across the load) apart about the middle, each the side's node nearest its
    place, both held along the load and the first across it too (a pin and a roller); the load
    on the high side's nodes within ``contact / 2`` spacings of each of ``points`` (offsets
    from the middle in units of the support span S; the nearest node if none, so contact 0
    loads one node each), moved by ``strain * S`` towards the supports."""
    net = model.network
    low, high = net.sides[axis]
    load_axis = 1 if axis == "y" else 0
    cross = 1 - load_axis
    pos = net.positions
    extent = node_span(net.size, net.spacing, cross)  # nominal: the lattice starts at 0
    middle, length = 0.5 * extent, span * extent
    supports = np.array([low[np.argmin(np.abs(pos[low, cross] - (middle + side * length / 2)))]
                         for side in (-1.0, 1.0)])
    patches = []
    for offset in points:
        place = middle + offset * length
        patch = high[np.abs(pos[high, cross] - place) <= 0.5 * contact * net.spacing]
        if not patch.size:  # a contact narrower than the spacing: the node nearest its place
            patch = high[[np.argmin(np.abs(pos[high, cross] - place))]]
        patches.append(patch)
    loaded = np.concatenate(patches)
    if np.unique(loaded).size < loaded.size:
        raise SceneError("scene key 'loading.load_span': the load points fall on one node; "
                         "allowed: a load span wider than the spacing")
    d = model.dofs
    fixed = np.zeros((net.n_nodes, d), dtype=bool)
    template = np.zeros((net.n_nodes, d))
    fixed[supports, load_axis] = fixed[loaded, load_axis] = True
    fixed[supports[0], cross] = True
    template[loaded, load_axis] = length
    return Grips(supports, loaded, load_axis, load_axis, length, 1.0,
                 Constraints(fixed.reshape(-1), template.reshape(-1)))


BEAM_ATTRIBUTES = (
    Attribute("span", "support span S (length)"),
    Attribute("depth", "the beam's net section depth h: eq. 2's depth less the mid-span notch "
              "(length)"),
    Attribute("notch_depth", "depth of the notch cut into the supports' face at mid-span "
              "(length; 0: none)"),
)


def beam_attributes(run) -> dict:
    """A bent beam's geometry: its span, net depth and notch."""
    depth = ligament(run)
    return {"span": float(run.grips.length), "depth": float(depth),
            "notch_depth": float(run.sample_size[run.grips.load_axis] - depth)}


class ThreePointBending(Loading):
    name = "bending"
    roles = BENDING
    help = ("bending: three-point bending, supports on the low side, the load on the high "
            "side's middle (docs/running.md)")
    keys = {"span": SPAN, "contact": CONTACT, "platen": PLATEN}
    requires = REQUIRES
    attributes = BEAM_ATTRIBUTES
    sign = -1.0  # towards the supports
    variables = (Variable("flexural_strength", (), FORCE_PER_LENGTH, "flexural strength "
                          "3 P_max S / (2 h^2), h the net section's depth (less the mid-span "
                          "notch)", "all"), CMOD)

    def check(self, sections: dict, family, model, given: dict) -> dict:
        """A unilateral platen settles its contact on the event method's unit solution."""
        method = sections["solver"].method
        if sections["loading"].platen == "unilateral" and method != "event":
            raise SceneError(f"scene key 'loading.platen': unilateral with solver.method "
                             f"{method}; allowed: unilateral with solver.method event, bonded "
                             "with any")
        return sections

    def unilateral(self, loading) -> bool:
        return loading.platen == "unilateral"

    def grips(self, model, loading) -> Grips:
        return beam_grips(model, loading.axis, loading.span, loading.contact, (0.0,))

    def attribute_values(self, run) -> dict:
        return beam_attributes(run)

    def gauge(self, model, scene):
        return mouth_gauge(model, scene)

    def derived(self, run, measures) -> dict:
        # 3 P S / (2 h^2) over the net section
        return {"flexural_strength": (3 * abs(measures.failure_stress) * run.grips.length
                                      / (2 * ligament(run) ** 2 * run.thickness)),
                **gauged(run)}


THREE_POINT = ThreePointBending()
