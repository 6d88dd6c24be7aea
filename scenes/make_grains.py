"""Make scenes/grains.png: a small labelled image of non-disk grains in a cement (the shipped
example of packing.image; scenes/grains.yaml runs it).

Labels: 0 pore, 1 matrix, 2 particle (the scene keys' defaults). Seven grains, 160 x 120
pixels (40 x 30 lengths at pixel_size 0.25): two ellipses (elongated), a square and a
rotated rectangle (angular), a triangle and two disks. The cement fills the space between
them but where the distances to the two nearest grains sum to more than 9 lengths: those wide
gaps are the pores (cement sits at contacts and narrow gaps first, as lem.geometry.phases
places it; here most of it is filled), with 1.5 lengths of cement along the top and bottom
where the grips hold the sample.

    python scenes/make_grains.py      # rewrites scenes/grains.png
"""

from pathlib import Path

import numpy as np
from scipy import ndimage

W, H, PIXEL = 160, 120, 0.25
POROUS = 9.0  # lengths
CAP = 1.5  # lengths of cement along the top and bottom


def grains(x, y):
    """A boolean mask per grain on the pixel centres (x, y in lengths)."""
    def ellipse(cx, cy, a, b, angle):
        c, s = np.cos(angle), np.sin(angle)
        u, v = (x - cx) * c + (y - cy) * s, -(x - cx) * s + (y - cy) * c
        return (u / a) ** 2 + (v / b) ** 2 <= 1

    def box(cx, cy, a, b, angle):
        c, s = np.cos(angle), np.sin(angle)
        u, v = (x - cx) * c + (y - cy) * s, -(x - cx) * s + (y - cy) * c
        return (np.abs(u) <= a) & (np.abs(v) <= b)

    def triangle(corners):
        inside = np.ones_like(x, dtype=bool)
        for k in range(3):
            (x0, y0), (x1, y1) = corners[k], corners[(k + 1) % 3]
            inside &= (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0) >= 0
        return inside

    return [ellipse(9.0, 8.0, 7.0, 3.2, 0.3), ellipse(30.0, 21.0, 6.5, 3.0, -0.9),
            box(24.0, 7.5, 4.0, 4.0, 0.0), box(10.5, 21.5, 5.0, 2.6, 0.6),
            triangle(((17.0, 13.0), (25.0, 15.5), (18.5, 21.5))),
            ellipse(35.0, 8.0, 3.6, 3.6, 0.0), ellipse(20.0, 26.5, 2.8, 2.8, 0.0)]


def labels() -> np.ndarray:
    col, row = np.meshgrid(np.arange(W), np.arange(H))
    x, y = (col + 0.5) * PIXEL, (H - row - 0.5) * PIXEL  # row 0 at the top
    masks = grains(x, y)
    distance = np.sort(np.stack([ndimage.distance_transform_edt(~m) * PIXEL for m in masks]),
                       axis=0)
    out = np.zeros((H, W), dtype=np.uint8)
    out[distance[0] + distance[1] <= POROUS] = 1
    out[(y < CAP) | (y > H * PIXEL - CAP)] = 1  # cement caps where the grips hold it
    out[np.any(masks, axis=0)] = 2
    return out


if __name__ == "__main__":
    import imageio.v3 as iio

    iio.imwrite(Path(__file__).with_name("grains.png"), labels())
