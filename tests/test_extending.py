"""The code is as easy to extend as the physics: a new element family, a new failure
criterion and a new loading, each written here, outside the package, against the declared
interfaces (lem.elements.base.ElementModel, lem.elements.criteria.Criterion,
lem.loading.base.Loading) and made known by one registry line; then the result contract,
which names every quantity a run can hold."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

import lem
from lem.elements import FAMILIES, ElementModel, register_criterion, register_family
from lem.elements.assembly import scatter
from lem.elements.criteria import Criterion
from lem.keys import Key
from lem.loading import LOADINGS, Loading, PeriodicCell, Requires, end_grips, register_loading
from lem.variables import Variable

ROOT = Path(__file__).resolve().parents[1]


class Thermal(ElementModel):
    """Heat conduction on the lattice: one temperature per node, an element carries the flux
    ``q = k (T_i - T_j)`` and burns out above a threshold flux. Written in plain numpy."""

    family = "thermal"
    help = "thermal (a test's toy family: 1 dof, the temperature)"
    dofs = 1
    length_dofs = 0
    keys = {"thermal_conductance": Key("float", 2.0, "element conductance k (flux / "
                                       "temperature)", low=0, low_open=True,
                                       unit="flux / temperature", per_phase=True)}
    property_key = "thermal_conductance"
    threshold_units = "flux"
    default_criterion = "absolute-flux"
    quantities = {
        "modulus": ("thermal_conductivity", "flux / temperature", "effective conductivity"),
        "strength": ("failure_flux", "flux / length", "peak flux per unit width"),
        "peak_load": ("failure_gradient", "temperature / length", "gradient at the peak"),
        "load": ("temperature_gradient", "temperature / length", "imposed gradient"),
        "response": ("flux", "flux / length", "flux per unit width after the row"),
        "elastic": ("elastic_flux", "flux / length", "flux at the row's first equilibrium"),
        "energy": ("energy", "flux temperature", "half the dissipation"),
    }
    node_variables = (("temperature", "temperature", "node temperature"),)
    force_variables = (("element_flux", "flux", "flux from node_i to node_j"),)

    def __init__(self, network, conductance, threshold, linear=True, residual=0.0,
                 criterion=None):
        self.conductance = np.asarray(conductance, dtype=float)
        super().__init__(network, threshold, True, residual, criterion)

    @classmethod
    def scene_arguments(cls, element, network, value):
        return {"conductance": value}

    @classmethod
    def scene_stiffness(cls, element, spacing):
        return None  # linear: no other model

    @property
    def axial(self):
        return self.conductance


    def _update(self, elements=None):
        self._k = self.weights * self.conductance

    def energy_gradient(self, u, grad):
        drop = u[self.node_j, 0] - u[self.node_i, 0]
        grad[:] = 0.0
        np.add.at(grad[:, 0], self.node_j, self._k * drop)
        np.add.at(grad[:, 0], self.node_i, -self._k * drop)
        return float(0.5 * np.sum(self._k * drop * drop))

    def line_derivatives(self, u, direction, t):
        p = direction[self.node_j, 0] - direction[self.node_i, 0]
        drop = u[self.node_j, 0] - u[self.node_i, 0] + t * p
        return float(np.sum(self._k * drop * p)), float(np.sum(self._k * p * p))

    def forces(self, u):
        return (self._k * (u[self.node_i, 0] - u[self.node_j, 0]))[:, None]

    def element_stiffness(self, elements):
        return self.conductance[elements, None, None] * np.array([[1.0, -1.0], [-1.0, 1.0]])

    def assemble(self, data):
        p = self.pattern
        for e in range(self.node_i.size):
            block = self._k[e] * np.array([[1.0, -1.0], [-1.0, 1.0]])
            scatter(data, p.node_ptr, 1, self.node_i[e], self.node_j[e], p.slot_ii[e],
                    p.slot_ij[e], p.slot_ji[e], p.slot_jj[e], block)

    def assemble_tangent(self, u, data):
        self.assemble(data)

    def rigid_modes(self, positions):
        return np.ones((1, positions.shape[0], 1))


class AbsoluteFlux(Criterion):
    """|q| / q_c, either direction."""

    name = "absolute-flux"
    help = "absolute-flux: |flux| over the threshold (the toy thermal family)"
    families = ("thermal",)

    def index(self, forces):
        return np.abs(forces[:, 0]) / self.threshold


class Squared(Criterion):
    """``(f+ / f_c)^2``: breaks exactly where the axial criterion does, but is of degree 2 in
    the load, so its load factor is its own (``1 / sqrt(index)``), not ``1 / index``."""

    name = "squared"
    help = "squared: (f+ / f_c)^2 (a test's toy criterion)"
    families = ("spring",)
    keys = {"squared_scale": Key("float", 1.0, "a factor on the toy criterion's threshold",
                                 low=0, low_open=True)}

    def __init__(self, model, squared_scale=1.0):
        super().__init__(model)
        self.scale = squared_scale

    def index(self, forces):
        return (np.maximum(forces[:, 0], 0.0) / (self.scale * self.threshold)) ** 2

    def load_factors(self, forces):
        index = self.index(forces)
        with np.errstate(divide="ignore"):
            return np.where(index > 0, 1.0 / np.sqrt(index), np.inf)


@pytest.fixture
def toys():
    """The two registry lines (and their undoing: the registries are the package's)."""
    from lem.elements import CRITERIA

    register_family(Thermal)
    register_criterion(AbsoluteFlux)
    register_criterion(Squared)
    yield
    FAMILIES.pop("thermal")
    CRITERIA.pop("absolute-flux")
    CRITERIA.pop("squared")


def test_a_new_family_is_one_class_and_one_registry_line(toys):
    """The toy family runs every way a built-in one does: the scene knows its keys (and
    refuses another family's), auto picks its method, the solvers and the event method run
    it, and the result names its quantities with its units. Physics: the regular lattice's
    conductivity is sqrt(3) k exactly, as for fuses."""
    scene = lem.scene_from_dict({"lattice": {"nx": 10, "ny": 10},
                                 "element": {"type": "thermal", "threshold": 0.01,
                                             "threshold_spread": 0.5},
                                 "loading": {"max_strain": 0.05},
                                 "failure": {"rule": "most-critical"}})
    assert scene.element.thermal_conductance == 2.0
    assert scene.element.criterion == "absolute-flux"
    ds = lem.run_scene(scene)
    assert ds.attrs["solver_method"] == "event" and ds.attrs["converged"] == 1
    assert float(ds.thermal_conductivity) == pytest.approx(np.sqrt(3) * 2.0, rel=1e-12)
    assert ds.temperature_gradient.attrs["units"] == "temperature / length"
    assert ds.threshold.attrs["units"] == "flux" and ds.element_flux.dims == ("element",)
    assert ds.broken_step.max() > 0 and "young_modulus" not in ds and "stress_xx" not in ds
    # a fine-stepped run of the same sample burns the same elements first
    stepped = lem.run_scene(dataclasses.replace(scene, solver=dataclasses.replace(
        scene.solver, method="linear"), loading=dataclasses.replace(scene.loading,
                                                                    steps=4000)))
    first = ds.break_element.values[:10]
    assert np.array_equal(stepped.break_element.values[:10], first)
    with pytest.raises(lem.SceneError, match="element.stiffness.*spring"):
        lem.scene_from_dict({"element": {"type": "thermal", "stiffness": 1.0}})
    assert "thermal_conductance" in lem.scene.spec_text()


def test_a_new_criterion_is_one_class_and_one_registry_line(toys):
    """The toy criterion breaks where the axial one does, but is quadratic in the load: the
    event method uses its own load factors, and both break the same elements at the same
    strains; its key is a spring key now, and refused with another criterion's family."""
    base = {"lattice": {"nx": 12, "ny": 12, "alpha": 0.3}, "loading": {"max_strain": 0.03},
            "failure": {"rule": "most-critical"}, "solver": {"method": "event"}}
    axial = lem.run_scene(lem.scene_from_dict(base))
    squared = lem.run_scene(lem.scene_from_dict({**base, "element": {"criterion": "squared"}}))
    assert np.array_equal(axial.break_element.values, squared.break_element.values)
    np.testing.assert_allclose(squared.strain.values, axial.strain.values, rtol=1e-12)
    halved = lem.run_scene(lem.scene_from_dict({**base, "element": {"criterion": "squared",
                                                                    "squared_scale": 0.5}}))
    assert float(halved.failure_stress) < 0.6 * float(axial.failure_stress)
    with pytest.raises(lem.SceneError, match="element.criterion"):
        lem.scene_from_dict({"element": {"type": "beam", "criterion": "squared"}})


def test_the_registry_refuses_an_incomplete_family():
    class Half(ElementModel):
        family = "half"

    with pytest.raises(TypeError, match="does not implement"):
        register_family(Half)
    assert "half" not in FAMILIES


class Pull(Loading):
    """A test's toy loading: uniaxial tension read as the grips' force over ``pull_width``
    (1: the force itself), with its own names, key and derived scalar."""

    name = "pull"
    help = "pull: a test's toy mode, tension read as the grip force"
    keys = {"pull_width": Key("float", 1.0, "pull: the width the grip force is divided by",
                              low=0, low_open=True)}
    requires = Requires(length_dofs=2, dofs_why="the toy pull reads a grip's force: it needs "
                        "two displacement dofs per node")
    buckles = False
    roles = {"modulus": ("pull_stiffness", "force", "initial slope of the pull force"),
             "strength": ("peak_pull", "force", "peak pull force"),
             "peak_load": ("pull_strain_at_peak", "1", "strain at the peak pull"),
             "load": ("pull_strain", "1", "imposed strain"),
             "response": ("pull_force", "force", "grip force after the row"),
             "elastic": ("elastic_pull_force", "force", "grip force before the row's breaks")}
    variables = (Variable("pull_strength", (), "force / length",
                          "peak pull over the sample's width", "all"),)

    def grips(self, model, loading):
        return end_grips(model, loading.axis, loading.grips, width=loading.pull_width)

    def derived(self, run, measures):
        return {"pull_strength": measures.failure_stress * run.scene.loading.pull_width
                / run.network.size[0]}


@pytest.fixture
def pull():
    """The one registry line (and its undoing: the registry is the package's)."""
    register_loading(Pull())
    yield
    LOADINGS.pop("pull")


def test_a_new_loading_is_one_class_and_one_registry_line(pull, tmp_path):
    """The toy mode runs every way a built-in one does: the scene knows its mode and key, the
    event method and strain steps run it, the result names its quantities and scalar, a sweep
    collects them. Physics: its peak force over the width is tension's sigma_Y exactly, and it
    breaks the same elements in the same order."""
    from lem.studies.sweep import collect, config_schema, point_scene, points

    base = {"lattice": {"nx": 12, "ny": 12, "alpha": 0.3}, "loading": {"max_strain": 0.03},
            "failure": {"rule": "most-critical"}, "solver": {"method": "event"}}
    tension = lem.run_scene(lem.scene_from_dict(base))
    scene = lem.scene_from_dict({**base, "loading": {"mode": "pull", "max_strain": 0.03}})
    assert scene.mode is LOADINGS["pull"] and scene.loading.pull_width == 1.0
    ds = lem.run_scene(scene)
    width = ds.attrs["L_x"]
    assert float(ds.peak_pull) == pytest.approx(width * float(tension.failure_stress),
                                                rel=1e-12)
    assert float(ds.pull_strength) == pytest.approx(float(tension.failure_stress), rel=1e-12)
    assert np.array_equal(ds.break_element.values, tension.break_element.values)
    assert ds.pull_force.attrs["units"] == "force" and "break_pull_force" in ds
    assert "young_modulus" not in ds and "poisson_ratio" not in ds
    stepped = lem.run_scene(lem.scene_from_dict({**base, "loading": {
        "mode": "pull", "max_strain": 0.03, "steps": 3000, "pull_width": width},
        "solver": {"method": "linear"}}))
    assert float(stepped.pull_strength) == pytest.approx(float(tension.failure_stress),
                                                         rel=2e-3)
    assert "pull" in lem.scene.spec_text() and "pull_width [pull]" in lem.scene.spec_text()
    assert "pull" in config_schema()["$defs"]["scene_loading"]["properties"]["mode"]["enum"]
    sweep = {"nx": [8, 10], "seeds": [1, 2], "loading": {"mode": "pull", "steps": 20},
             "solver": {"method": "linear"}}
    runs = {p: lem.run_scene(point_scene({}, sweep, p)) for p in points(sweep)}
    out = collect("toy", sweep, {}, runs)
    assert out.attrs["quantities"] == "pull"
    for name in ("pull_stiffness", "peak_pull", "pull_strength", "pull_strain_at_peak"):
        assert out[name].dims == ("nx", "alpha", "beta", "seed") and np.isfinite(out[name]).all()
    with pytest.raises(lem.SceneError, match="the toy pull reads a grip's force"):
        lem.scene_from_dict({"element": {"type": "fuse"}, "loading": {"mode": "pull"}})


def test_a_one_dof_family_is_refused_by_every_test_that_needs_displacements(toys, pull):
    """Guards by capability: the toy thermal family (1 dof, no displacement) is refused by
    every registered mode that needs two displacement dofs, each in its own words, and by the
    periodic cell and the confining pressure; tension takes it."""
    thermal = {"element": {"type": "thermal"}}
    needing = [m for m in LOADINGS.values() if m.requires.length_dofs >= 2]
    assert {"shear", "brazilian", "bending", "four-point", "pull"} <= {m.name for m in needing}
    for mode in needing:
        shape = {"shape": "disk"} if mode.shape == "disk" else {}
        with pytest.raises(lem.SceneError) as err:
            lem.scene_from_dict({**thermal, "lattice": shape, "loading": {"mode": mode.name}})
        assert mode.requires.dofs_why in str(err.value) and "thermal" in str(err.value)
        assert "allowed: tension, compression" in str(err.value)
    with pytest.raises(lem.SceneError, match=PeriodicCell.requires.dofs_why):
        lem.scene_from_dict({**thermal, "lattice": {"periodic": "xy"}})
    with pytest.raises(lem.SceneError, match="loading.confinement.*thermal"):
        lem.scene_from_dict({**thermal, "loading": {"confinement": 0.001}})
    assert lem.scene_from_dict(thermal).mode is LOADINGS["tension"]


def test_the_loading_registry_refuses_what_it_cannot_run():
    class Half(Loading):
        name, help = "half", "half: no grips"

    with pytest.raises(TypeError, match="does not implement grips"):
        register_loading(Half())

    class Clash(Pull):
        name = "clash"
        keys = {"span": Key("float", 2.0, "another span")}

    with pytest.raises(TypeError, match="differs from"):
        register_loading(Clash())
    assert "half" not in LOADINGS and "clash" not in LOADINGS


RUNS = {
    "spring": {"lattice": {"nx": 10, "ny": 10}, "loading": {"steps": 20, "max_strain": 0.03}},
    "beam": {"lattice": {"nx": 8, "ny": 8}, "element": {"type": "beam", "threshold": 0.001},
             "loading": {"steps": 20, "max_strain": 0.03}},
    "fuse": {"lattice": {"nx": 8, "ny": 8}, "element": {"type": "fuse"},
             "loading": {"max_strain": 0.05}},
    "granular": {"lattice": {"nx": 24, "ny": 24}, "packing": {"particles": 8},
                 "phases": {"particle": {"stiffness": 10.0}}, "loading": {"steps": 5}},
    "brazilian": {"lattice": {"nx": 20, "ny": 22}, "loading": {"mode": "brazilian",
                                                                "steps": 10}},
    "bending": {"lattice": {"nx": 30, "ny": 8, "notch": [0.5, 0, 0.5, 0.2]},
                "loading": {"mode": "bending", "steps": 10}},
    "four-point": {"lattice": {"nx": 30, "ny": 8}, "loading": {"mode": "four-point",
                                                               "steps": 10}},
    "confined": {"lattice": {"nx": 10, "ny": 10}, "loading": {"mode": "compression",
                                                             "confinement": 0.001,
                                                             "steps": 5}},
    "beam-particle": {"lattice": {"nx": 24, "ny": 24}, "packing": {"particles": 8},
                      "model": {"type": "beam-particle"},
                      "element": {"type": "beam", "threshold": float("inf")},
                      "loading": {"steps": 1, "max_strain": 1e-4}},
}


@pytest.fixture(scope="module")
def records():
    return {name: lem.simulate(lem.scene_from_dict(data)) for name, data in RUNS.items()}


@pytest.mark.parametrize("name", list(RUNS))
def test_a_result_holds_exactly_the_rows_of_the_contract_that_apply(records, name):
    """Every variable of a result has a row of lem.result.CONTRACT (or of its family), with
    its units and long name; a row is in the result if and only if its group applies to the
    run (lem.post.quantities.APPLIES); every attribute is a contract attribute."""
    from lem.post.quantities import APPLIES
    from lem.result import attribute_names, contract

    record = records[name]
    ds = lem.to_dataset(record)
    table = contract(record)
    expected = {n for n, row in table.items() if APPLIES[row.has](record)}
    assert set(ds.variables) == expected
    for n, var in ds.variables.items():
        assert var.attrs["units"] == table[n].units and var.attrs["long_name"], n
        assert var.dims == table[n].dims, n
    known = attribute_names()
    assert set(ds.attrs) <= known, set(ds.attrs) - known
    assert {a.name for a in record.scene.mode.attributes} <= set(ds.attrs)  # the test's own


def test_the_record_is_plain_data(records):
    """Post-processing reads a frozen record of arrays: no model or kernel in it, and a copy
    of its arrays gives the same result."""
    record = records["granular"]
    for f in dataclasses.fields(record):
        value = getattr(record, f.name)
        assert not isinstance(value, ElementModel), f.name
        assert type(value).__module__.split(".")[0] in ("numpy", "builtins", "lem"), f.name
    with pytest.raises(dataclasses.FrozenInstanceError):
        record.status = "changed"
    copied = dataclasses.replace(record, **{f.name: getattr(record, f.name).copy() for f in
                                            dataclasses.fields(record)
                                            if isinstance(getattr(record, f.name), np.ndarray)})
    a, b = lem.to_dataset(record), lem.to_dataset(copied)
    for n in a.data_vars:
        assert np.array_equal(a[n].values, b[n].values, equal_nan=True), n


def test_help_readme_and_docs_are_the_contract():
    """lem --help, the README's result table and docs/results.md are generated from the
    contract table (`lem contract` writes docs/results.md)."""
    from lem.cli import _parser
    from lem.result import contract_markdown, contract_rows, contract_summary, contract_text

    helptext = _parser().format_help()
    assert contract_text() in helptext
    for name, *_ in contract_rows():
        assert name in helptext
    docs = (ROOT / "docs" / "results.md").read_text()
    assert contract_markdown() in docs
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- contract -->\n(.*?)<!-- /contract -->", readme, re.S).group(1)
    assert block == contract_summary()


def test_config_comment_names_the_registered_figures():
    """One figure registry: the schema's enum and the config's comment list its entries."""
    from lem.studies.figures import FIGURES
    from lem.studies.sweep import config_schema

    schema = config_schema()
    assert schema["$defs"]["sweep"]["properties"]["figure"]["enum"] == list(FIGURES)
    comment = " ".join(line.lstrip("# ") for line in (ROOT / "config.yaml").read_text()
                       .splitlines() if line.startswith("#"))
    listed = re.search(r"figure \(lem.studies.figures\): ([a-z_ |]+?);", comment).group(1)
    assert [f.strip() for f in listed.split("|")] == list(FIGURES)
