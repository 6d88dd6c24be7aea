"""Where methods fail: each case either converges to the right answer or stops with a clear
status, never a silent wrong number (issue 4; more cases to come)."""

import numpy as np
import pytest

from lem import load_scene, run_scene

BASE = ["lattice.nx=30", "lattice.ny=30", "loading.steps=2", "loading.max_strain=0.002",
        "element.threshold=.inf", "solver.max_iter=3000"]


def test_rigidity_percolation_linear_is_robust_and_cg_never_silently_wrong(scene):
    """Removing beta of the elements of the central-force triangular lattice destroys its
    rigidity near beta = 1/3 (effective medium; ~0.34 numerically): E -> 0 and floppy modes
    everywhere. The linear solve converges through it; NCG, slow on floppy modes, either agrees
    with the exact model's tight reference or says it did not converge."""
    E = {}
    for beta in (0.3, 0.34, 0.4):
        lin = run_scene(scene(*BASE, f"lattice.beta={beta}", "solver.method=linear"))
        assert lin.attrs["converged"] == 1
        E[beta] = float(lin.young_modulus)
        cg = run_scene(scene(*BASE, f"lattice.beta={beta}", "solver.method=cg"))
        if cg.attrs["converged"]:
            tight = run_scene(scene(*BASE, f"lattice.beta={beta}", "solver.method=cg",
                                    "solver.tol=1e-10", "solver.max_iter=20000"))
            assert tight.attrs["converged"] == 1
            assert float(cg.young_modulus) == pytest.approx(float(tight.young_modulus),
                                                            rel=1e-3, abs=1e-6)
        else:
            assert "not converged" in cg.attrs["status"]
            assert np.isnan(float(cg.young_modulus))
    assert E[0.3] > 10 * E[0.34] > 0
    assert abs(E[0.4]) < 1e-8  # no rigid path from grip to grip


def test_floppy_mechanisms_buckle_at_any_tensile_strain():
    """Why the exact and linear models part near percolation (E 0.093 against 0.099 at
    beta = 0.3, even as the strain -> 0): a mechanism of the linear model joined to elements
    the Poisson contraction compresses has exact tangent stiffness ~ -|f|/l along it, negative
    at any strain. The intact lattice has none."""
    from lem.loading import build_model, make_grips, stabilise
    from lem.solvers import Constraints, StiffnessCache, negative_curvature, solve_linear

    counts = {}
    for beta in (0.0, 0.3):
        s = load_scene(None, ["lattice.nx=30", "lattice.ny=30", f"lattice.beta={beta}"])
        lat, lin = build_model(s, True)
        _, exact = build_model(s, False)
        grips = make_grips(lat, "y", "frictionless")
        c = stabilise(lin, grips, np.zeros_like(lat.positions), 0.0)
        exact.set_dormant(lin.active == 0)
        c = Constraints(c.fixed, c.template, 2e-5)
        eq = solve_linear(lin, c, np.zeros_like(lat.positions), StiffnessCache(lin, c), 1e-10,
                          2e-5, 1000)
        counts[beta] = negative_curvature(exact.tangent_matrix(eq.u, c.free_index), 1e-12)
    assert counts[0.0] == 0 and counts[0.3] >= 1


def test_unbreakable_event_run_is_the_elastic_answer(scene):
    ev = run_scene(scene(*BASE, "lattice.alpha=0.3", "solver.method=event"))
    lin = run_scene(scene(*BASE, "lattice.alpha=0.3", "solver.method=linear"))
    assert ev.attrs["converged"] == 1
    assert float(ev.young_modulus) == pytest.approx(float(lin.young_modulus), rel=1e-9)
    assert float(ev.failure_strain) == pytest.approx(0.002)


def test_tangent_matrix_is_the_hessian_of_the_exact_energy():
    """Central differences of the gradient (eq. 16) against the tangent stiffness, in a
    strained, disordered state where the geometric term k (l - l0)/l matters."""
    from lem.lattice import build_lattice
    from lem.model import SpringModel

    lat = build_lattice(5, 5, 1.0, 0.3, 0.0, (), 3)
    model = SpringModel(lat, np.full(lat.present.shape, 1.3), np.full(lat.present.shape, 1.0),
                        linear=False)
    rng = np.random.default_rng(0)
    u = 0.1 * rng.standard_normal(lat.positions.shape)
    free_index = np.arange(model.n_dofs)
    H = model.tangent_matrix(u, free_index).toarray()
    assert np.allclose(H, H.T)
    h = 1e-6
    fd = np.empty_like(H)
    g1, g2 = np.empty_like(u), np.empty_like(u)
    for dof in range(model.n_dofs):
        e = np.zeros(model.n_dofs)
        e[dof] = h
        model.energy_gradient(u + e.reshape(-1, 2), g1)
        model.energy_gradient(u - e.reshape(-1, 2), g2)
        fd[:, dof] = (g1 - g2).reshape(-1) / (2 * h)
    assert np.max(np.abs(H - fd)) < 1e-6 * np.abs(H).max()
    # the linear model's tangent is its small-displacement stiffness, whatever u
    lin = SpringModel(lat, model.stiffness, model.threshold, linear=True)
    K, _ = lin.stiffness_matrix(free_index, np.zeros(model.n_dofs))
    assert np.allclose(lin.tangent_matrix(u, free_index).toarray(), K.toarray())


COLUMN = ["lattice.nx=6", "lattice.ny=60", "loading.mode=compression", "loading.grips=clamped",
          "loading.max_strain=0.045", "loading.steps=45", "element.threshold=.inf"]


def test_compression_buckling_is_found_by_the_exact_model(scene):
    """A slender column (width b = 5a, height L = 59 sqrt(3)/2 a) in clamped compression.
    Euler, clamped-clamped: eps_c = pi^2 b^2 / (3 L^2) = 0.0315; with Timoshenko's shear
    correction 1 / (1 + eps_c E / (kappa G)), E/G = 8/3, kappa = 5/6: 0.0286. The exact model
    must leave the symmetric (saddle) branch there: the stress peaks near eps_c, falls below
    the linear continuation, the column bows sideways, and a note says so. The linear model
    cannot buckle, and says that too."""
    eps_c = np.pi**2 * 25 / (3 * (59 * np.sqrt(3) / 2) ** 2)
    eps_c /= 1 + eps_c * (8 / 3) / (5 / 6)
    cg = run_scene(scene(*COLUMN, "solver.method=cg"))
    assert cg.attrs["converged"] == 1, cg.attrs["status"]
    assert "buckling" in cg.attrs["notes"]
    strain, stress = -cg.strain.values[1:], -cg.stress.values[1:]
    E = float(cg.young_modulus)
    bent = strain[stress < 0.97 * E * strain]  # off the straight line: buckled
    assert bent.size and bent[0] == pytest.approx(eps_c, rel=0.15)
    before = stress[strain < bent[0]][-1]
    assert stress[-1] == pytest.approx(before, rel=0.1)  # post-buckling plateau
    assert stress[-1] < 0.7 * E * strain[-1]  # far below the unbuckled line
    mid = np.abs(cg.y.values - cg.y.values.max() / 2) < 1.0
    assert np.abs(cg.ux.values[mid]).max() > 1.0  # sideways bow of order the width
    lin = run_scene(scene(*COLUMN, "solver.method=linear"))
    assert float(lin.stress[-1]) == pytest.approx(float(lin.young_modulus) * -0.045, rel=1e-9)
    assert "cannot buckle" in lin.attrs["notes"]


def test_extreme_disorder_with_very_short_elements(scene):
    """alpha = 0.5 (the largest allowed) leaves elements far shorter than a; every method
    either agrees with the exact linear solve or says it did not converge."""
    from lem.lattice import build_lattice

    lat = build_lattice(16, 16, 1.0, 0.5, 0.0, (), 2)
    i, j = lat.element_nodes()
    assert np.hypot(*(lat.positions[j] - lat.positions[i]).T).min() < 0.1
    args = ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.5", "lattice.seed=2",
            "loading.steps=2", "loading.max_strain=1e-4", "element.threshold=.inf"]
    ref = run_scene(scene(*args, "solver.method=linear"))
    assert ref.attrs["converged"] == 1
    for method in ("event", "cg", "dynamic"):
        ds = run_scene(scene(*args, f"solver.method={method}", "solver.max_iter=200000"))
        if ds.attrs["converged"]:
            assert float(ds.young_modulus) == pytest.approx(float(ref.young_modulus),
                                                            rel=1e-3), method
        else:
            assert "not converged" in ds.attrs["status"] and np.isnan(float(ds.young_modulus))


def test_strain_steps_too_large_are_reported_with_the_exact_overshoot(scene):
    """Stepping finds the first element past its threshold by the factor eps_step / eps*
    (linear springs), eps* the exact break strain that the event method computes. Coarse steps
    get a note with that overshoot; fine steps do not, and converge to the event's sigma_Y."""
    args = ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", "loading.max_strain=0.03",
            "failure.rule=most-critical"]
    event = run_scene(scene(*args, "solver.method=event"))
    eps_first = float(event.strain[1])  # strain of the first break
    coarse = run_scene(scene(*args, "solver.method=linear", "loading.steps=4"))
    step = 0.03 / 4
    eps_check = step * np.ceil(eps_first / step)
    assert coarse.attrs["strain_step_overshoot"] >= eps_check / eps_first - 1 - 1e-9
    assert "strain steps too large" in coarse.attrs["notes"]
    fine = run_scene(scene(*args, "solver.method=linear", "loading.steps=3000"))
    assert fine.attrs["strain_step_overshoot"] < 0.01 and fine.attrs["notes"] == ""
    assert float(fine.failure_stress) == pytest.approx(float(event.failure_stress), rel=2e-3)


def test_stability_map_mode_classifies_every_cell():
    """One mode of the map, run for real: the dynamic time step beyond the stability limit.
    Below it the answer is right; beyond it the run stops with a status; never wrong."""
    from lem.stability import classify, run_mode

    ds = run_mode("time_step")
    outcome = dict(zip(ds.value.values, ds.outcome.values[0]))
    assert outcome[0.5] == "right" and outcome[20.0] == "failed"
    assert "wrong" not in ds.outcome.values
    assert "diverged" in str(ds.status.sel(solver="dynamic", value=20.0).values)
    # the classification itself: off the reference and silent is 'wrong'
    fake = ds.isel(solver=0, value=0)
    import xarray as xr

    run = xr.Dataset({"young_modulus": 2.0}, attrs={"converged": 1, "status": "completed",
                                                   "notes": ""})
    assert classify(run, 1.0, "young_modulus", 1e-2) == "wrong"
    run.attrs["notes"] = "strain steps too large"
    assert classify(run, 1.0, "young_modulus", 1e-2) == "noted"
    assert classify(run, 2.0 * (1 + 1e-3), "young_modulus", 1e-2) == "right"
    assert fake.outcome == "right"
