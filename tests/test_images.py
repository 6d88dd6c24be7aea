"""Phases from labelled images (``packing.image``): two grains bridged by cement drawn as an
image give the contact force of the same disks generated; non-disk grains are particles;
bad images are refused by name, with the pixel; the shipped example runs."""

from pathlib import Path

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene
from lem.drive.sample import build_network
from lem.geometry.images import phase_image
from lem.geometry.packing import Packing
from lem.geometry.phases import MATRIX, surface_distances

ROOT = Path(__file__).resolve().parents[1]
COMMON = ["lattice.nx=25", "lattice.ny=20", "loading.axis=x", "phases.particle.stiffness=10",
          "element.threshold=.inf", "loading.max_strain=0.001", "loading.steps=1",
          "solver.method=linear"]
PIXEL = 1 / 16  # lattice lengths


def two_disks(tmp_path):
    """Two disks 1.5 a apart at their surfaces, each cut by a grip's side (pulled along x),
    cement filling 5.5 % of the pore nodes: a bridge at their contact (lem's own rule,
    lem.geometry.phases). Placed so that no node of the regular lattice lies within 0.17 a of
    a disk's surface (the file's frame is the lattice's shifted by one spacing): a pixel of
    a/16 then resolves every node."""
    csv = tmp_path / "two.csv"
    csv.write_text("# box: 0 0 26 18.4\nx,y,r\n6.5,8.8,5.75\n19.5,8.8,5.75\n")
    return load_scene(None, [*COMMON, f"packing.file={csv}", "packing.diameter_nodes=11.5",
                             "matrix.fraction=0.055"])


def rasterised(network, width_px, height_px):
    """The disks scene's phases drawn on pixels by the same geometric rule: inside a disk is
    particle; cement where the gap width d1 + d2 is below the disks scene's cut (half-way
    between its widest matrix node and its narrowest pore node)."""
    centres = np.column_stack([network.particles["x"], network.particles["y"]])
    packing = Packing(centres, network.particles["radius"], {}, 0.0, "", 0.0)
    _, gaps = surface_distances(network.positions, packing)
    width = gaps[:, 0] + gaps[:, 1]
    phase = network.node_labels["phase"]
    widest = width[phase == MATRIX].max()
    narrowest = width[(phase != MATRIX) & (gaps[:, 0] >= 0)].min()
    # the fraction's cut falls between two node widths, not within a tie (a pixel of a/16
    # moves a node's width by up to 0.09)
    assert narrowest - widest > 0.2, (widest, narrowest)
    cut = 0.5 * (widest + narrowest)
    col, row = np.meshgrid(np.arange(width_px), np.arange(height_px))
    xy = np.column_stack([((col + 0.5) * PIXEL).ravel(), ((height_px - row - 0.5) * PIXEL).ravel()])
    _, g = surface_distances(xy, packing)
    labels = np.zeros(xy.shape[0], dtype=np.uint8)
    labels[g[:, 0] + g[:, 1] <= cut] = 1
    labels[g[:, 0] < 0] = 2
    return labels.reshape(height_px, width_px)


def test_an_image_of_two_bridged_grains_gives_the_disks_contact_force(tmp_path):
    disks = two_disks(tmp_path)
    net = build_network(disks)
    labels = rasterised(net, int(24 / PIXEL), int(np.floor(19 * np.sqrt(3) / 2 / PIXEL)))
    path = tmp_path / "two.npy"
    np.save(path, labels)
    image = load_scene(None, [*COMMON, f"packing.image={path}", f"packing.pixel_size={PIXEL}"])
    inet = build_network(image)
    # the image resolves every node's phase: the same network, element for element
    assert np.array_equal(inet.node_labels["phase"], net.node_labels["phase"])
    assert np.array_equal(inet.node_i, net.node_i) and np.array_equal(inet.labels["phase"],
                                                                      net.labels["phase"])
    a, b = run_scene(disks), run_scene(image)
    assert a.normal_force.size == b.normal_force.size == 1  # one contact: the bridge
    assert b.normal_force.item() == pytest.approx(a.normal_force.item(), rel=1e-9)
    assert b.normal_force.item() > 0  # pulled apart: the bridge in tension
    # the grains' centroids and equivalent radii are the disks', to the pixel
    assert np.abs(b.particle_x.values - a.particle_x.values).max() < PIXEL
    assert np.abs(b.particle_radius.values - a.particle_radius.values).max() < PIXEL


def test_non_disk_grains_are_particles():
    """An L-shaped grain and a bar: two particles, their centroids and areas exact."""
    labels = np.ones((40, 60), dtype=np.int64)
    labels[5:35, 5:15] = 2
    labels[25:35, 15:25] = 2  # the L's foot
    labels[10:20, 35:55] = 2  # a bar
    labels[0:3, :] = 0
    img = phase_image(labels, 0.5, 0, 1, 2)
    assert img.radii.size == 2
    area = np.pi * img.radii ** 2
    assert area == pytest.approx([0.25 * (300 + 100), 0.25 * 200])
    assert img.centres[1] == pytest.approx([0.5 * 45, 0.5 * (40 - 15)])
    assert (img.owner[labels == 1] >= 0).all() and (img.owner[labels == 0] == -1).all()


def test_the_shipped_image_runs_with_its_grains():
    ds = run_scene(load_scene(str(ROOT / "scenes" / "grains.yaml"),
                              [f"packing.image={ROOT / 'scenes' / 'grains.png'}"]))
    assert ds.attrs["particles"] == 7 and ds.attrs["converged"]
    assert float(ds.young_modulus) > 0.1 and int(ds.n_broken[-1]) > 0
    assert int(ds.contacts_tension) > 0


@pytest.mark.parametrize("content, match", [
    (lambda p: np.save(p, np.full((10, 10), 7)), "pixel .row 0, column 0. has label 7"),
    (lambda p: np.save(p, np.zeros((10, 10), dtype=np.int64)), "no pixel has the particle"),
    (lambda p: np.save(p, np.zeros((4, 4, 5))), "shape"),
    (lambda p: np.save(p, np.full((4, 4), 0.5)), "whole numbers"),
])
def test_bad_images_are_refused_by_name(tmp_path, content, match):
    path = tmp_path / "bad.npy"
    content(path)
    with pytest.raises(SceneError, match=f"packing.image.*{match}"):
        load_scene(None, [f"packing.image={path}", "packing.lattice=fit"])


def test_missing_and_unreadable_images_and_combinations(tmp_path):
    with pytest.raises(SceneError, match="does not exist"):
        load_scene(None, [f"packing.image={tmp_path / 'none.png'}"])
    (tmp_path / "x.bmp").write_bytes(b"0")
    with pytest.raises(SceneError, match="suffix"):
        load_scene(None, [f"packing.image={tmp_path / 'x.bmp'}"])
    path = tmp_path / "ok.npy"
    np.save(path, np.full((80, 80), 2))
    with pytest.raises(SceneError, match="lattice.nx"):  # 20 x 20 lengths on a 10^2 lattice
        load_scene(None, [f"packing.image={path}", "lattice.nx=10", "lattice.ny=10"])
    with pytest.raises(SceneError, match="packing.image.*alone"):
        load_scene(None, [f"packing.image={path}", "packing.particles=3",
                          "packing.lattice=fit"])
