"""Phases from a labelled image (``packing.image``): a segmented micrograph or CT slice.

The image (PNG or TIFF through imageio, or a NumPy ``.npy`` array) holds one integer label per
pixel; ``packing.label_pore``, ``label_matrix`` and ``label_particle`` say which label is which
phase (any other label is refused, naming its first pixel). Its pixels are ``pixel_size``
lengths wide (the lattice's unit), its lower-left corner at the origin, row 0 at the top (as
images are stored): the lattice samples it at its nodes, whatever the image's resolution.

The particles are the connected components of the particle label (scipy.ndimage, 4-connected:
grains touching at a pixel corner stay two), numbered in the image's raster order, so grains of
any shape (elongated, angular) are particles as the packer's disks are: a node's phase and
particle are its pixel's, a matrix node's owner the particle with the nearest particle pixel
(Euclidean distance transform), and each particle's centre and radius (for contact normals and
the statistics) its centroid and area-equivalent radius.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .phases import MATRIX, PARTICLE, PORE

SUFFIXES = (".png", ".tif", ".tiff", ".npy")


class ImageError(ValueError):
    """An image that cannot be a sample: the message names the file and what is wrong."""


@dataclass(frozen=True)
class PhaseImage:
    """A labelled image's phases: per pixel the phase code, particle (-1 outside one) and
    owner (the nearest particle), and per particle its centroid and equivalent radius, in
    lengths (the image's lower-left corner at the origin)."""

    phase: np.ndarray  # (H, W) int8: lem.geometry.phases codes
    particle: np.ndarray  # (H, W) int64
    owner: np.ndarray  # (H, W) int64
    pixel_size: float
    centres: np.ndarray  # (P, 2)
    radii: np.ndarray  # (P,)

    @property
    def size(self) -> tuple[float, float]:
        return self.phase.shape[1] * self.pixel_size, self.phase.shape[0] * self.pixel_size

    def at(self, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phase, particle and owner at each position: its pixel's (clamped to the image:
        nodes on its border take the border's pixels)."""
        h, w = self.phase.shape
        col = np.clip(np.floor(positions[:, 0] / self.pixel_size).astype(np.int64), 0, w - 1)
        row = np.clip(h - 1 - np.floor(positions[:, 1] / self.pixel_size).astype(np.int64), 0,
                      h - 1)
        return self.phase[row, col], self.particle[row, col], self.owner[row, col]


def image_digest(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def read_labels(path: str | Path) -> np.ndarray:
    """The image's labels (H, W) as integers."""
    path = Path(path)
    if not path.is_file():
        raise ImageError(f"image '{path}' does not exist")
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise ImageError(f"image '{path}': suffix '{suffix}'; allowed: {', '.join(SUFFIXES)}")
    if suffix == ".npy":
        labels = np.load(path, allow_pickle=False)
    else:
        import imageio.v3 as iio

        labels = iio.imread(path)
    if labels.ndim == 3 and labels.shape[2] in (3, 4) and np.all(
            labels[..., :3] == labels[..., :1]):
        labels = labels[..., 0]  # a grey image stored as RGB(A)
    if labels.ndim != 2:
        raise ImageError(f"image '{path}': shape {labels.shape}; allowed: one label per pixel "
                         "(a 2D array, or an RGB image whose channels agree)")
    if not np.issubdtype(labels.dtype, np.integer):
        if not np.all(np.isfinite(labels)) or not np.all(labels == np.round(labels)):
            raise ImageError(f"image '{path}': labels of type {labels.dtype} that are not "
                             "whole numbers; allowed: integer labels")
        labels = labels.astype(np.int64)
    return labels.astype(np.int64)


def phase_image(labels: np.ndarray, pixel_size: float, pore: int, matrix: int, particle: int,
                name: str = "the image") -> PhaseImage:
    """The phases of a labelled image (see the module docstring)."""
    from scipy import ndimage

    codes = {pore: PORE, matrix: MATRIX, particle: PARTICLE}
    if len(codes) < 3:
        raise ImageError(f"{name}: label_pore {pore}, label_matrix {matrix} and "
                         f"label_particle {particle} must differ")
    known = np.isin(labels, list(codes))
    if not known.all():
        row, col = np.argwhere(~known)[0]
        raise ImageError(f"{name}: pixel (row {row}, column {col}) has label "
                         f"{labels[row, col]}; allowed: {pore} (pore), {matrix} (matrix), "
                         f"{particle} (particle)")
    phase = np.full(labels.shape, PORE, dtype=np.int8)
    for label, code in codes.items():
        phase[labels == label] = code
    grains, count = ndimage.label(phase == PARTICLE)
    if count == 0:
        raise ImageError(f"{name}: no pixel has the particle label {particle}")
    particle_id = grains.astype(np.int64) - 1
    _, (rows, cols) = ndimage.distance_transform_edt(grains == 0, return_indices=True)
    owner = np.where(phase == PORE, -1, particle_id[rows, cols])
    h = labels.shape[0]
    index = np.arange(1, count + 1)
    area = ndimage.sum_labels(np.ones(labels.shape), grains, index) * pixel_size ** 2
    r, c = np.array(ndimage.center_of_mass(np.ones(labels.shape), grains, index)).T
    centres = np.column_stack([(c + 0.5) * pixel_size, (h - r - 0.5) * pixel_size])
    return PhaseImage(phase, particle_id, owner, pixel_size, centres, np.sqrt(area / np.pi))


_CACHE: dict = {}


def image_cached(path: str | Path, pixel_size: float, pore: int, matrix: int,
                 particle: int) -> PhaseImage:
    """The image's phases, read and labelled once per file version and keys (a sweep's
    points and the run share them; the arrays read-only)."""
    key = (str(Path(path).resolve()) if Path(path).is_file() else str(path),
           image_digest(path) if Path(path).is_file() else None, pixel_size, pore, matrix,
           particle)
    if key not in _CACHE:
        image = phase_image(read_labels(path), pixel_size, pore, matrix, particle,
                            f"image '{path}'")
        for array in (image.phase, image.particle, image.owner, image.centres, image.radii):
            array.flags.writeable = False
        _CACHE.clear()  # one image at a time: a sweep varies a key, not the image
        _CACHE[key] = image
    return _CACHE[key]


def mesh_image(network, image: PhaseImage, path: str):
    """The network of a sample from an image: its nodes labelled by their pixels, its
    elements by phase (lem.geometry.phases.phased_network)."""
    from .phases import phased_network

    phase, particle, owner = image.at(network.positions)
    h, w = image.phase.shape
    return phased_network(network, phase, particle, owner, image.centres, image.radii,
                          {"particles": int(image.radii.size), "image": str(path),
                           "image_pixels": f"{w} x {h}", "pixel_size": image.pixel_size})
