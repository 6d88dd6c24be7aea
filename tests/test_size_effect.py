"""Bazant's size-effect law fitted by his linear regression (lem.studies.size_effect)."""

import numpy as np
import pytest

from lem.studies.size_effect import fit_size_effect


def law(depth, sigma0, d0):
    return sigma0 / np.sqrt(1 + depth / d0)


def test_the_fit_recovers_the_law():
    depth = np.repeat([8.0, 16.0, 32.0, 64.0, 128.0], 6)
    fit = fit_size_effect(depth, law(depth, 0.02, 20.0))
    assert fit["sigma0"] == pytest.approx(0.02, rel=1e-12)
    assert fit["d0"] == pytest.approx(20.0, rel=1e-12) and fit["rms"] < 1e-12
    # with 3 % scatter the parameters come back within two standard errors
    rng = np.random.default_rng(7)
    noisy = law(depth, 0.02, 20.0) * (1 + 0.03 * rng.standard_normal(depth.size))
    fit = fit_size_effect(depth, noisy)
    assert abs(fit["sigma0"] - 0.02) < 2 * fit["sigma0_se"]
    assert abs(fit["d0"] - 20.0) < 2 * fit["d0_se"]
    assert -0.5 < fit["slope"] < 0


def test_beams_far_above_d0_give_the_lefm_slope_and_no_law():
    """On the LEFM asymptote the intercept is not positive: no sigma0 or D0, slope -1/2."""
    depth = np.repeat([8.0, 16.0, 32.0, 64.0], 4)
    rng = np.random.default_rng(3)
    sigma = 0.04 / np.sqrt(depth) * (1 + 0.02 * rng.standard_normal(depth.size))
    fit = fit_size_effect(depth, sigma)
    if np.isfinite(fit["sigma0"]):  # a tiny positive intercept: D0 far below the depths
        assert fit["d0"] < 8.0 / 5
    assert fit["slope"] == pytest.approx(-0.5, abs=3 * fit["slope_se"])
    assert fit["lefm_coefficient"] == pytest.approx(0.04, rel=0.03)


def test_the_figure_draws_one_seed_and_many(tmp_path):
    """plot_size_effect on a dataset of one seed (a cluster test's tiny sweep) and of three."""
    import xarray as xr

    from lem.studies.size_effect_plots import plot_size_effect

    for seeds in ([1], [1, 2, 3]):
        depth = np.array([8.0, 16.0, 32.0])
        sigma = 0.04 / np.sqrt(depth)[:, None] * (1 + 0.01 * np.arange(len(seeds)))
        fit = fit_size_effect(np.repeat(depth, len(seeds)), sigma.ravel())
        ds = xr.Dataset({"flexural_strength": (("nx", "alpha", "beta", "seed"),
                                               sigma[:, None, None, :]),
                         "depth": (("nx",), depth)},
                        coords={"nx": [35, 70, 139], "alpha": [0.3], "beta": [0.0],
                                "seed": seeds})
        for k, v in fit.items():
            name = {"lefm_coefficient": "lefm"}.get(k, k)
            ds[f"size_effect_{name}"] = v
        png = tmp_path / f"s{len(seeds)}.png"
        plot_size_effect(ds, None, png, tmp_path / f"s{len(seeds)}.pdf", "t")
        assert png.stat().st_size > 5000
