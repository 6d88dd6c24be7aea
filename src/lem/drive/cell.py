"""A periodic cell's run (``lattice.periodic``): its elastic response, no load path.

Wrapped along x and y, the cell takes three unit mean strains (xx, yy and the engineering
shear gamma_xy) and answers each with the mean stress ``sigma_ab = 1/A sum_n g_na X_nb`` (the
derivative of its energy by the mean strain, ``g`` the forces at the nodes and images, ``A =
L_x L_y``): the columns of its stiffness tensor (lem.post.cell). Wrapped along x only, it
is the loading's uniaxial test between the grips on the y sides with no free side: the rows'
stretch across the load is free under frictionless grips (the mean lateral stress is then
zero) and held by clamped ones. One sparse factor serves every load case (lem.solve.periodic).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..geometry.network import Network
from ..scene import Scene
from ..solve.periodic import cell_system
from .grips import make_grips
from .sample import build_model, build_network

# the unit mean strains of a cell wrapped both ways, Voigt order; gamma_xy = 2 eps_xy
UNIT_STRAINS = {"xx": ((1.0, 0.0), (0.0, 0.0)), "yy": ((0.0, 0.0), (0.0, 1.0)),
                "xy": ((0.0, 0.5), (0.5, 0.0))}


@dataclass(frozen=True)
class CellRecord:
    """A periodic cell's elastic response: plain data."""

    scene: Scene
    network: Network
    family: str
    dofs: int
    cases: tuple  # load case names: UNIT_STRAINS' keys, or ("y",) for the cell between grips
    u: np.ndarray  # (cases, N, dofs) displacement per unit load
    forces: np.ndarray  # (cases, N, dofs) the elements' forces on every node (K u)
    stress: np.ndarray  # (cases, 3): mean sigma_xx, sigma_yy, sigma_xy per unit load
    stretch: np.ndarray  # (cases,) the rows' stretch over one period (x only; 0 otherwise)
    wall_time: float
    notes: tuple


def mean_stress(forces: np.ndarray, positions: np.ndarray, area: float) -> np.ndarray:
    """``(sigma_xx, sigma_yy, sigma_xy)``: ``1/A sum_n g_na X_nb``, its shear symmetrised."""
    virial = forces[:, :2].T @ positions / area
    return np.array([virial[0, 0], virial[1, 1], 0.5 * (virial[0, 1] + virial[1, 0])])


def simulate_cell(scene: Scene) -> CellRecord:
    """The cell's displacements, forces and mean stresses per unit load."""
    start = time.perf_counter()
    network = build_network(scene)
    model = build_model(scene, network, linear=True)
    images, d, pos = network.images, model.dofs, network.positions
    stiffness = model.full_stiffness()
    shift_x = images.shift[:, 0] / images.period[0]
    if scene.lattice.periodic == "xy":
        held = np.zeros((network.n_nodes, d), dtype=bool)
        held[0, :2] = True  # the rigid translation; the mean strain holds the rest
        system = cell_system(stiffness, images.master, shift_x, d, held, stretch=False)
        templates = {}
        for name, strain in UNIT_STRAINS.items():
            t = np.zeros((network.n_nodes, d))
            t[:, :2] = pos @ np.asarray(strain).T
            templates[name] = t.reshape(-1)
        area = images.period[0] * images.period[1]
    else:
        grips = make_grips(model, "y", scene.loading.grips)
        held = grips.constraints.fixed
        system = cell_system(stiffness, images.master, shift_x, d, held,
                             stretch=scene.loading.grips == "frictionless")
        # an image of a held master moves with it (the grips know the masters only)
        templates = {"y": grips.constraints.template.reshape(-1, d)[images.master].reshape(-1)}
        area = None
    us, fs, stresses, stretches = [], [], [], []
    for name, template in templates.items():
        u, f, stretch = system.solve(template)
        u, f = u.reshape(-1, d), f.reshape(-1, d)
        if area is not None:
            stresses.append(mean_stress(f, pos, area))
        else:  # the loaded grip's reaction, its masters and their images, over the period
            on_grip = np.isin(images.master, grips.loaded_grip)
            stresses.append(np.array([np.nan, f[on_grip, 1].sum() / images.period[0], np.nan]))
        us.append(u)
        fs.append(f)
        stretches.append(stretch)
    return CellRecord(scene, network, scene.element.type, d, tuple(templates), np.array(us),
                      np.array(fs), np.array(stresses), np.array(stretches),
                      time.perf_counter() - start, tuple(network.notes))
