"""The numbers docs/findings.md and docs/families.md quote for the element-family sweeps, re-measured
on the same scenes and seeds as config.yaml's sweeps (run here in-process, not by Snakemake):
the burst exponent of the random fuse network, and springs against beams under threshold
disorder. `pytest -s tests/test_family_claims.py` prints them."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from lem import run_scene
from lem.post.bursts import fit_exponent
from lem.studies.sweep import point_scene, points

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TAU = 2.536  # docs/families.md and docs/findings.md: 2.54 +- 0.07 (1692 bursts)
SIGMA_RATIO = {0.0: 1.072, 0.3: 1.081, 0.6: 1.057, 0.9: 1.346}  # beam / spring sigma_Y


def e_ratio(ratio=0.3, poisson=0.2):
    """Eq. 10 (Timoshenko) over the spring lattice's 2k/sqrt(3) at equal k = E_b C_r^2: the
    factor mu_b (k + mu_s) / (mu_s (k + mu_b)) with mu_b / mu_s = 1 + C_r^2 / (1 + Phi)."""
    k_c = (10 + 10 * poisson) / (12 + 11 * poisson)
    r = ratio ** 2 / (1 + 2 * (1 + poisson) * ratio ** 2 / k_c)
    return (1 + r) * 1.5 / (1 + 0.5 * (1 + r))  # k = 1, mu_s = 1/2 in units of k_eff


def sweep_runs(name):
    sweep = CONFIG["sweeps"][name]
    return {p: run_scene(point_scene(CONFIG["defaults"], sweep, p)) for p in points(sweep)}


def test_burst_exponent_of_the_fuse_network():
    """All bursts of the `bursts` sweep (40^2 fuses, thresholds uniform in [0.1, 1.9] f_c,
    seeds 1-6): maximum-likelihood tau over s >= 2, as the figure fits it."""
    runs = sweep_runs("bursts")
    sizes = np.concatenate([ds.burst_size.values for ds in runs.values()])
    tau, se = fit_exponent(sizes, 2, None)
    print(f"\nbursts: {sizes.size} bursts, tau = {tau:.3f} +- {se:.3f} (SE)")
    assert tau == pytest.approx(TAU, abs=0.01)  # the quoted value, to its last digit
    assert abs(tau - 2.5) < 3 * se  # consistent with the fibre bundle's 5/2


def test_springs_against_beams_under_threshold_disorder():
    """`spring_vs_beam` (N = 30, same k = E_b C_r^2 and f_c, C_r = 0.3, seeds 1-2): E of the
    beam lattice over the spring lattice is the closed form of eq. 10 at every spread; sigma_Y
    differs by a few % at small spread and more at large spread (docs/families.md)."""
    runs = sweep_runs("spring_vs_beam")
    sweep = CONFIG["sweeps"]["spring_vs_beam"]
    spreads = sweep["vary"]["element.threshold_spread"]
    ratio_e, ratio_s = {}, {}
    for w in spreads:
        def mean(kind, name):
            return np.mean([float(ds[name]) for p, ds in runs.items()
                            if p[3] == kind and p[4] == w])
        ratio_e[w] = mean("beam", "young_modulus") / mean("spring", "young_modulus")
        ratio_s[w] = mean("beam", "failure_stress") / mean("spring", "failure_stress")
    print("\nspring_vs_beam: w, E beam/spring, sigma_Y beam/spring")
    for w in spreads:
        print(f"  {w:.1f} {ratio_e[w]:.4f} {ratio_s[w]:.3f}")
    for w in spreads:
        assert ratio_e[w] == pytest.approx(e_ratio(), rel=2e-3)
        assert ratio_s[w] == pytest.approx(SIGMA_RATIO[w], abs=0.005)
