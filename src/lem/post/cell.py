"""A periodic cell's moduli from its mean stresses per unit load (lem.drive.cell).

Wrapped both ways, the three unit strains give the stiffness tensor ``C`` (Voigt: xx, yy,
xy with the engineering shear); its compliance ``S = C^-1`` gives, along the load axis ``a``
(``b`` across), ``E = 1/S_aa`` and ``nu = -S_ab/S_aa`` (uniaxial stress), ``G = 1/S_33``,
and the 2D bulk modulus ``K = 1/(S_11 + S_22 + 2 S_12)`` (mean stress over areal strain under
an equal biaxial stress). For an isotropic cell these are ``C_12 + C_33``, ``C_12 / C_11``,
``C_33`` and ``(C_11 + C_12)/2``; the regular spring lattice's are ``2k/sqrt3``, 1/3,
``sqrt3 k/4`` and ``sqrt3 k/2`` (docs/derivations.md). Wrapped along x only, E is the loaded
grip's stress per unit strain and nu the rows' stretch over the period per unit strain.
"""

from __future__ import annotations

import numpy as np

from ..drive.cell import CellRecord

VOIGT = ("xx", "yy", "xy")


def cell_moduli(run: CellRecord) -> dict:
    """young_modulus, poisson_ratio, shear_modulus, bulk_modulus and (wrapped both ways) the
    stiffness tensor; NaN where the cell cannot tell."""
    a = 1 if run.scene.loading.axis == "y" else 0
    if run.cases == ("y",):
        return {"young_modulus": float(run.stress[0, 1]),
                "poisson_ratio": -float(run.stretch[0]) / run.network.images.period[0],
                "shear_modulus": np.nan, "bulk_modulus": np.nan,
                "stiffness": np.full((3, 3), np.nan)}
    stiffness = run.stress.T.copy()  # column J: the mean stress of unit strain J
    compliance = np.linalg.inv(stiffness)
    return {"young_modulus": 1.0 / compliance[a, a],
            "poisson_ratio": -compliance[a, 1 - a] / compliance[a, a],
            "shear_modulus": 1.0 / compliance[2, 2],
            "bulk_modulus": 1.0 / (compliance[0, 0] + compliance[1, 1] + 2 * compliance[0, 1]),
            "stiffness": stiffness}
