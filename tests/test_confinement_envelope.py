"""The strength envelope's least-squares fit (lem.studies.confinement)."""

import numpy as np
import pytest

from lem.studies.confinement import envelope


def test_envelope_recovers_a_line_and_its_errors():
    p = np.repeat([0.0, 0.001, 0.002, 0.004], 3)
    exact = -(0.015 + 1.5 * p)  # compressive peaks
    slope, slope_se, q0, q0_se = envelope(p, exact)
    assert slope == pytest.approx(1.5, rel=1e-9) and q0 == pytest.approx(0.015, rel=1e-9)
    assert slope_se < 1e-9 and q0_se < 1e-9
    rng = np.random.default_rng(5)
    noisy = exact * (1 + 0.02 * rng.standard_normal(p.size))
    slope, slope_se, q0, q0_se = envelope(p, noisy)
    assert abs(slope - 1.5) < 3 * slope_se and abs(q0 - 0.015) < 3 * q0_se
    assert np.isnan(envelope(np.array([0.0, 0.0]), np.array([-1.0, -1.0]))[0])
