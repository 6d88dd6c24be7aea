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
    assert np.isnan(fit["sigma0"]) and np.isnan(fit["d0"])  # this seed's intercept is < 0
    assert fit["slope"] == pytest.approx(-0.5, abs=3 * fit["slope_se"])
    assert fit["lefm_coefficient"] == pytest.approx(0.04, rel=0.03)


def test_a_tiny_positive_intercept_puts_d0_far_below_the_depths():
    """Near the LEFM asymptote the law is still determined when the intercept is positive:
    exact data of D0 = 0.5 (16 times below the smallest depth) give it back."""
    depth = np.array([8.0, 16.0, 32.0, 64.0])
    fit = fit_size_effect(depth, law(depth, 0.05, 0.5))
    assert fit["d0"] == pytest.approx(0.5, rel=1e-9) and fit["d0"] < 8.0 / 16 * 1.001
    assert fit["slope"] > -0.5


def test_the_figure_draws_one_seed_and_many(tmp_path, monkeypatch):
    """plot_size_effect on a dataset of one seed (a cluster test's tiny sweep) and of three:
    every seed's point, the means, the LEFM asymptote and no law (these data have none), and
    the law's curve where the dataset has one."""
    import xarray as xr

    from lem.studies import size_effect_plots

    figures = []
    saved = size_effect_plots.save_figure

    def keep(fig, *args, **kw):
        figures.append([(line.get_label(), len(line.get_xdata())) for line in
                        fig.axes[0].get_lines()])
        saved(fig, *args, **kw)

    monkeypatch.setattr(size_effect_plots, "save_figure", keep)
    depth = np.array([8.0, 16.0, 32.0])
    for seeds, law_sigma in (([1], None), ([1, 2, 3], None), ([1, 2], law(depth, 0.02, 20.0))):
        # no law: 1/sigma^2 = D / 0.04^2 - 500, a negative intercept (past LEFM)
        base = 1 / np.sqrt(depth / 0.04 ** 2 - 500) if law_sigma is None else law_sigma
        sigma = base[:, None] * (1 + 0.01 * np.arange(len(seeds)))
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
        size_effect_plots.plot_size_effect(ds, None, png, tmp_path / f"s{len(seeds)}.pdf",
                                           "t")
        lines = dict(figures[-1][len(seeds):])  # after one line of points per seed
        assert all(n == 3 for _, n in figures[-1][:len(seeds)])
        assert lines["mean over seeds"] == 3 and lines["LEFM asymptote: D^-1/2"] == 100
        assert any(label.startswith("Bazant") for label in lines) == (law_sigma is not None)
        assert png.is_file()