"""Published experiments shipped as data: each test's geometry, its material as the
authors published it, and the measured curves' scatter band (docs/experiments.md).

A prediction is a run of the test's geometry with the published material (nothing fitted to
the curve it is compared with). The measured band is the lowest and highest load of the tested
specimens at each crack-mouth opening, so every specimen's peak lies between the band's two
maxima; ``compare`` places a predicted curve's peak and its post-peak loads at a few openings
in or out of the band and gives their error against its middle.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

DATA = Path(__file__).parent / "data"
CLASSES = ("within", "above", "below")  # a prediction against the measured band


@dataclass(frozen=True)
class Experiment:
    """A notched beam in three-point bending (mm, N, MPa): the beam, its material as
    published, the measured band's file and the source; ``offset`` the notch's distance from
    mid-span (negative: towards x = 0; a mixed-mode test)."""

    name: str
    source: str
    file: str
    length: float
    depth: float
    span: float
    notch: float
    thickness: float
    youngs_modulus: float
    poissons_ratio: float
    tensile_strength: float
    fracture_energy: float  # N/mm
    material_source: str
    offset: float = 0.0

    def geometry(self) -> tuple:
        """(length, depth, span, notch, thickness): the beam as lem.reference.cohesive_beam
        takes it (its notch at mid-span; ``offset`` apart)."""
        return (self.length, self.depth, self.span, self.notch, self.thickness)

    def material(self) -> tuple:
        return (self.youngs_modulus, self.poissons_ratio, self.tensile_strength,
                self.fracture_energy)

    def band(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(cmod, load_min, load_max) of the measured curves, CMOD increasing."""
        return _read(self.file)

    def is_published(self, material: tuple) -> bool:
        """(E, nu, f_t, G_F) is the published material: a run of it is a prediction."""
        return bool(np.allclose(material, self.material(), rtol=1e-12, atol=0.0))

    def peak_band(self) -> tuple[float, float]:
        """The interval every specimen's peak lies in: the maxima of the band's two edges."""
        _, low, high = self.band()
        return float(low.max()), float(high.max())


EXPERIMENTS = {e.name: e for e in (
    Experiment(
        name="gregoire2013_d50_a05",
        source="Gregoire, Rojas-Solano & Pijaudier-Cabot (2013), Failure and size effect for "
               "notched and unnotched concrete beams, Int. J. Numer. Anal. Meth. Geomech. "
               "37(10), 1434-1452: the D = 50 mm beams notched to half their depth",
        file="gregoire2013_d50_a05.csv",
        length=175.0, depth=50.0, span=125.0, notch=25.0, thickness=50.0,
        youngs_modulus=37000.0, poissons_ratio=0.21, tensile_strength=3.9,
        fracture_energy=0.1432,
        material_source="E = 37 GPa, f_t = 3.9 MPa, G_F = 143.2 N/m as pypd's example of this "
                        "beam enters them (github.com/mark-hobbs/pypd, examples/"
                        "half_notched_beam.py, citing the paper); nu = 0.21 as reported for "
                        "this concrete; none checked against the paper here (no copy "
                        "offline); G_F is Model Code 2010's 73 f_cm^0.18 at 42.3 MPa"),
    Experiment(
        name="garcia2012_mixed_mode",
        source="Garcia-Alvarez, Gettu & Carol (2012), Analysis of mixed-mode fracture in "
               "concrete using interface elements and a cohesive crack model, Sadhana 37(1), "
               "187-205: beams notched to a quarter of their depth 0.625 D off mid-span",
        file="garcia2012_mixed_mode.csv",
        length=250.0, depth=80.0, span=200.0, notch=20.0, thickness=50.0,
        youngs_modulus=33800.0, poissons_ratio=0.2, tensile_strength=3.5,
        fracture_energy=0.1252, offset=-50.0,
        material_source="E = 33.8 GPa, nu = 0.2, f_t = 3.5 MPa, G_F = 125.2 N/m and the "
                        "geometry as pypd's example of these tests enters them (github.com/"
                        "mark-hobbs/pypd, examples/mixed_mode_fracture.py, citing the paper); "
                        "none checked against the paper here (no copy offline)"),
)}


@cache
def _read(file: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The file's rows below its comments and its column names, those whose CMOD increases;
    shared by every caller (cached): read only."""
    lines = [line for line in (DATA / file).read_text().splitlines()
             if line.strip() and not line.startswith("#")]
    table = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    keep = np.concatenate([[True], table[1:, 0] > np.maximum.accumulate(table[:-1, 0])])
    cmod, one, other = table[keep].T  # a digitised band's edges may cross: lowest, highest
    columns = tuple(np.ascontiguousarray(c) for c in (cmod, np.minimum(one, other),
                                                        np.maximum(one, other)))
    for column in columns:
        column.flags.writeable = False
    return columns


def experiment(name: str) -> Experiment:
    """The shipped experiment ``name``; one error naming the shipped ones otherwise."""
    if name not in EXPERIMENTS:
        raise ValueError(f"experiment {name!r}: no such experiment; shipped: "
                         f"{', '.join(EXPERIMENTS)}")
    return EXPERIMENTS[name]


def matching(geometry: tuple, offset: float = 0.0) -> Experiment | None:
    """The shipped experiment of this beam (length, depth, span, notch, thickness) with its
    notch ``offset`` from mid-span, if any."""
    for e in EXPERIMENTS.values():
        if (np.allclose(geometry, e.geometry(), rtol=1e-9, atol=0.0)
                and abs(offset - e.offset) <= 1e-9 * e.length):
            return e
    return None


def classify(value: float, low: float, high: float) -> str:
    """Where a predicted value lies against the measured interval [low, high]."""
    return "above" if value > high else "below" if value < low else "within"


def compare(exp: Experiment, cmod: np.ndarray, load: np.ndarray,
            openings: tuple = (0.05, 0.1, 0.15, 0.2)) -> dict:
    """A predicted load-CMOD curve against the measured band: the peak and the load at each
    opening past the predicted peak (when the mouth first opens that far; NaN and
    ``unreached`` where the curve or the band stops short), each with the band's interval, its
    error against the band's middle and its class (CLASSES)."""
    cmod, load = np.asarray(cmod, float), np.abs(np.asarray(load, float))
    low, high = exp.peak_band()
    peak = float(load.max())
    out = {"peak": peak, "peak_low": low, "peak_high": high,
           "peak_error": peak / (0.5 * (low + high)) - 1.0,
           "peak_class": classify(peak, low, high)}
    band_cmod, band_low, band_high = exp.band()
    top = int(np.argmax(load))
    rows = []
    for w in openings:
        # the load when the mouth first opens to w past the peak (between the two rows around)
        k = top + int(np.argmax(cmod[top:] >= w))
        if cmod[k] < w or k == 0 or band_cmod.max() < w:
            rows.append((w, np.nan, np.nan, np.nan, np.nan, "unreached"))
            continue
        f = (w - cmod[k - 1]) / (cmod[k] - cmod[k - 1])
        value = float(load[k - 1] + f * (load[k] - load[k - 1]))
        lo, hi = (float(np.interp(w, band_cmod, edge)) for edge in (band_low, band_high))
        rows.append((w, value, lo, hi, value / (0.5 * (lo + hi)) - 1.0, classify(value, lo, hi)))
    out["openings"] = rows
    return out
