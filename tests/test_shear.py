"""Simple shear between clamped grips (``loading.mode: shear``): the shear modulus of the
regular lattices against their closed forms, the result's shear names, and the refusals.

Derivation (docs/running.md, "Simple shear"): the affine field u_x = gamma y meets both
clamped grips, so only the free sides perturb it, over a depth ~ H: G_measured = G (1 - c/N_x)
+ O(N_x^-2) at a fixed height, and Richardson's 2 G(2N) - G(N) removes the first order. The
grip moves by gamma H with H = (sqrt 3 / 2)(N_y - 1) a, the grips' rows apart: the shear
strain the sample sees."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene
from lem.post.theory import beam_lattice_moduli

ELASTIC = ["element.threshold=.inf", "loading.mode=shear", "loading.max_strain=0.001",
           "loading.steps=1", "solver.method=linear"]


def shear_modulus(nx: int, ny: int, *extra: str) -> float:
    ds = run_scene(load_scene(None, [f"lattice.nx={nx}", f"lattice.ny={ny}", *ELASTIC, *extra]))
    return float(ds.shear_modulus)


def test_spring_lattice_shear_modulus_is_sqrt3_k_over_4():
    """docs/running.md: G = 0.41519 and 0.42410 k at N_x = 160 and 320 (N_y = 20), as
    printed."""
    g1, g2 = shear_modulus(160, 20), shear_modulus(320, 20)
    assert (g1, g2) == pytest.approx((0.41519, 0.42410), abs=5e-6)
    assert g1 < g2 < np.sqrt(3) / 4  # the free sides soften it, less on a wider sample
    assert 2 * g2 - g1 == pytest.approx(np.sqrt(3) / 4, rel=1e-9)  # measured: 2e-13


def test_beam_lattice_shear_modulus_is_isotropic():
    """G = E / (2 (1 + nu)) with eq. 10's E and the corrected eq. 11's nu (C_r = 0.3): within
    the 1 % the lattice's E and nu keep to those closed forms (docs/families.md)."""
    beam = ("element.type=beam", "element.ratio=0.3")
    g = 2 * shear_modulus(320, 20, *beam) - shear_modulus(160, 20, *beam)
    young, poisson = beam_lattice_moduli(0.3)
    assert g == pytest.approx(float(young) / (2 * (1 + float(poisson))), rel=0.01)


@pytest.mark.parametrize("method, rule", [("event", "most-critical"), ("linear", "all-above")])
def test_shear_fracture_has_the_shear_names(method, rule):
    ds = run_scene(load_scene(None, ["lattice.nx=24", "lattice.ny=24", "lattice.alpha=0.3",
                                     "loading.mode=shear", "loading.max_strain=0.05",
                                     f"solver.method={method}", f"failure.rule={rule}"]))
    for name in ("shear_modulus", "shear_strength", "failure_shear_strain", "shear_strain",
                 "shear_stress", "elastic_shear_stress", "break_shear_stress"):
        assert name in ds and ds[name].attrs["units"]
    for name in ("young_modulus", "failure_stress", "strain", "stress", "poisson_ratio"):
        assert name not in ds
    assert float(ds.shear_strength) > 0 and int(ds.n_broken[-1]) > 0
    assert ds.attrs["scene"].count('"grips": "clamped"') == 1


def test_shear_refuses_fuses_and_frictionless_grips():
    with pytest.raises(SceneError, match="loading.mode.*fuse"):
        load_scene(None, ["element.type=fuse", "loading.mode=shear"])
    with pytest.raises(SceneError, match="loading.grips.*allowed: clamped"):
        load_scene(None, ["loading.mode=shear", "loading.grips=frictionless"])
    assert load_scene(None, ["loading.mode=shear"]).loading.grips == "clamped"
