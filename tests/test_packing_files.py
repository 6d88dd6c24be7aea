"""Packings from one's own files (``packing.file``): CSV, netCDF, LAMMPS data and dump files
give the run of the same disks packed by lem, in any length unit; bad files are refused by
name, with the row."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene
from lem.geometry.packing import pack, packing_spec

LATTICE = ["lattice.nx=40", "lattice.ny=46"]


@pytest.fixture(scope="module")
def generated():
    """A packing of lem's packer and its run."""
    scene = load_scene(None, [*LATTICE, "packing.particles=12"])
    packing = pack(packing_spec(scene))
    box = [-1.0, -1.0, packing.spec["box_x"] - 1.0, packing.spec["box_y"] - 1.0]
    return packing, box, run_scene(scene)


def write(path, kind, centres, radii, box, unit=1.0):
    c, r, b = centres * unit, radii * unit, [float(v) * unit for v in box]
    if kind == "csv":
        rows = "".join(f"{i},{x!r},{y!r},{q!r}\n" for i, ((x, y), q) in
                       enumerate(zip(c.tolist(), r.tolist())))
        path.write_text(f"# box: {b[0]!r} {b[1]!r} {b[2]!r} {b[3]!r}\nid,x,y,r\n" + rows)
    elif kind == "data":
        atoms = "".join(f"{i + 1} 1 {2 * q!r} 1.0 {x!r} {y!r} 0.0\n" for i, ((x, y), q) in
                        enumerate(zip(c.tolist(), r.tolist())))
        path.write_text(f"LAMMPS data\n\n{r.size} atoms\n1 atom types\n\n{b[0]!r} {b[2]!r} xlo "
                        f"xhi\n{b[1]!r} {b[3]!r} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n"
                        + atoms)
    elif kind == "dump":
        atoms = "".join(f"{i + 1} 1 {x!r} {y!r} 0.0 {q!r}\n" for i, ((x, y), q) in
                        enumerate(zip(c.tolist(), r.tolist())))
        path.write_text(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{r.size}\nITEM: BOX BOUNDS "
                        f"ff ff pp\n{b[0]!r} {b[2]!r}\n{b[1]!r} {b[3]!r}\n-0.5 0.5\nITEM: ATOMS "
                        "id type x y z radius\n" + atoms)
    elif kind == "nc":
        import netCDF4

        with netCDF4.Dataset(path, "w") as ds:
            ds.createDimension("particle", r.size)
            for name, values in (("x", c[:, 0]), ("y", c[:, 1]), ("radius", r)):
                ds.createVariable(name, "f8", ("particle",))[:] = values
            ds.box = b
    return path


@pytest.mark.parametrize("kind, unit", [("csv", 1.0), ("data", 1.0), ("dump", 1.0),
                                        ("nc", 1.0), ("csv", 1e-3)])
def test_a_file_of_the_same_disks_gives_the_same_run(generated, tmp_path, kind, unit):
    packing, box, reference = generated
    path = write(tmp_path / f"disks.{kind}", kind, packing.centres, packing.radii, box, unit)
    scene = load_scene(None, [*LATTICE, f"packing.file={path}",
                              f"packing.diameter_nodes={2 * float(packing.radii.mean())!r}"])
    assert scene.packing.particles == 12
    ds = run_scene(scene)
    assert f"1 file unit = {1 / unit:.6g} lattice spacings" in ds.attrs["packing_status"]
    for name in ("particle_x", "particle_radius", "normal_force"):
        assert np.allclose(ds[name].values, reference[name].values, rtol=1e-9,
                           atol=1e-12 * float(np.abs(reference[name]).max())), name
    assert float(ds.young_modulus) == pytest.approx(float(reference.young_modulus), rel=1e-9)


def bad_csv(tmp_path, rows, box="0 0 10 10"):
    path = tmp_path / "bad.csv"
    path.write_text(f"# box: {box}\nx,y,r\n" + "".join(f"{row}\n" for row in rows))
    return str(path)


@pytest.mark.parametrize("rows, message", [
    (["2,2,1", "6,6,-1"], "line 4: radius -1"),
    (["2,2,1", "9.5,5,1"], "line 4: the disk at (9.5, 5) of radius 1 reaches outside"),
    (["2,2,1", "5,5,1", "3.5,2,1"], "line 3 and line 5: the disks overlap by 50.00%"),
    (["2,2,one"], "line 3: '2,2,one' is not numbers"),
])
def test_bad_rows_are_named(tmp_path, rows, message):
    with pytest.raises(SceneError, match="packing.file") as err:
        load_scene(None, [*LATTICE, f"packing.file={bad_csv(tmp_path, rows)}"])
    assert message in str(err.value)


def test_bad_files_and_combinations_are_refused(tmp_path):
    with pytest.raises(SceneError, match="does not exist"):
        load_scene(None, ["packing.file=nosuch.csv"])
    other = tmp_path / "disks.txt"
    other.write_text("x y r\n")
    with pytest.raises(SceneError, match="allowed: .csv, .nc"):
        load_scene(None, [f"packing.file={other}"])
    no_radius = tmp_path / "nor.csv"
    no_radius.write_text("x,y\n1,2\n")
    with pytest.raises(SceneError, match="allowed: columns x, y and r"):
        load_scene(None, [f"packing.file={no_radius}"])
    good = bad_csv(tmp_path, ["2,2,1", "6,6,1"])
    with pytest.raises(SceneError, match="packing.particles.*unset"):
        load_scene(None, [*LATTICE, f"packing.file={good}", "packing.particles=5"])
    with pytest.raises(SceneError, match=r"allowed: nx = 19 and ny = 22"):
        load_scene(None, ["lattice.nx=10", "lattice.ny=10", f"packing.file={good}",
                          "packing.diameter_nodes=4"])


def test_the_lattice_fits_the_packing_at_any_resolution():
    """packing.lattice fit: the smallest lattice that holds the shipped packing's box, which
    grows with packing.diameter_nodes (a resolution sweep varies that key alone)."""
    sizes = []
    for d in (4, 8, 16):
        scene = load_scene(None, ["packing.file=scenes/packing_40.csv", "packing.lattice=fit",
                                  f"packing.diameter_nodes={d}"])
        sizes.append((scene.lattice.nx, scene.lattice.ny))
        assert scene.packing.particles == 40
        # one node fewer on either side and the box would not fit; one more and the lattice
        # beyond the box would be pore, its grip row holding nothing
        for nx, ny in ((-1, 0), (0, -1), (1, 0), (0, 1)):
            with pytest.raises(SceneError, match=f"allowed: nx = {sizes[-1][0]} and ny = "
                                                 f"{sizes[-1][1]}"):
                load_scene(None, ["packing.file=scenes/packing_40.csv",
                                  f"packing.diameter_nodes={d}",
                                  f"lattice.nx={sizes[-1][0] + nx}",
                                  f"lattice.ny={sizes[-1][1] + ny}"])
    assert sizes == [(25, 29), (51, 59), (102, 118)]


def test_a_packing_file_keeps_its_size_in_a_scene_with_units():
    """With units.length the file's coordinates are in that unit: the shipped packing (mean
    diameter 1 mm, box 6.40 x 6.44 mm) meshed at d/a = 4, 8, 16 has the spacing 1/d_a mm and
    the same sample (node span within a spacing of the box less one spacing a side); in
    lattice units the same files grow with d_a. A lattice.spacing given too must be that
    one (a resolved scene read again), another is refused."""
    box = (6.271965504447273 + 0.12543931008894546, 6.317556172791508 + 0.12543931008894546)
    for d in (4, 8, 16):
        scene = load_scene(None, ["units.length=mm", "packing.file=scenes/packing_40.csv",
                                  "packing.lattice=fit", f"packing.diameter_nodes={d}"])
        a = scene.lattice.spacing
        assert a == pytest.approx(1.0 / d, rel=1e-12)
        span_x = (scene.lattice.nx - 1) * a
        span_y = (scene.lattice.ny - 1) * np.sqrt(3) / 2 * a
        assert box[0] - 2 * a <= span_x < box[0] - a + 1e-9
        assert box[1] - 2 * a <= span_y < box[1] - 2 * a + np.sqrt(3) / 2 * a + 1e-9
    again = load_scene(None, ["units.length=mm", "packing.file=scenes/packing_40.csv",
                              "packing.lattice=fit", "packing.diameter_nodes=16",
                              f"lattice.spacing={scene.lattice.spacing!r}"])
    assert again.lattice == scene.lattice
    with pytest.raises(SceneError, match="lattice.spacing.*allowed: unset or 0.125 "):
        load_scene(None, ["units.length=mm", "packing.file=scenes/packing_40.csv",
                          "packing.lattice=fit", "lattice.spacing=0.5"])


@pytest.mark.slow
def test_resolution_table_of_the_docs():
    """docs/granular.md's table: the config's resolution sweep, each d/a against the finest
    (24) in E, contact forces, the crack's place and sigma_Y, and E at d/a = 32 (outside the
    sweep)."""
    from pathlib import Path

    import yaml

    from lem.studies.granular import pair_forces, pearson
    from lem.studies.resolution import crack_distance_diameters
    from lem.studies.sweep import anchor_files, point_scene, points

    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config.yaml").read_text())
    sweep = config["sweeps"]["resolution"]
    anchor_files(sweep, str(root))
    runs = {p[3]: run_scene(point_scene(config.get("defaults"), sweep, p)) for p in points(sweep)}
    finest = runs[24]
    # d/a: E gap, Pearson, crack distance (mean, Hausdorff; diameters), sigma_Y gap
    quoted = {4: (-0.435, 0.941, 1.62, 3.67, 2.71), 6: (-0.293, 0.968, 1.49, 5.35, 1.71),
              8: (-0.207, 0.979, 0.30, 1.23, 1.07), 12: (-0.085, 0.976, 4.65, 6.40, 1.47),
              16: (-0.018, 0.974, 0.14, 0.94, 1.09)}
    for d, (e_gap, r, mean, far, s_gap) in quoted.items():
        gap = float(runs[d].young_modulus) / float(finest.young_modulus) - 1
        assert abs(gap - e_gap) <= 5e-4, (d, gap)
        assert abs(pearson(pair_forces(runs[d]), pair_forces(finest))[0] - r) <= 5e-4, d
        crack = crack_distance_diameters(runs[d], finest, d, 24)
        assert crack == pytest.approx((mean, far), abs=5e-3), (d, crack)
        strength = float(runs[d].failure_stress) / float(finest.failure_stress) - 1
        assert abs(strength - s_gap) <= 5e-3, (d, strength)
    point = (2, 0.0, 0.0, 32.0, 1)
    e32 = float(run_scene(point_scene(config.get("defaults"), sweep, point)).young_modulus)
    assert abs(e32 - 3.778) <= 5e-4 and abs(float(finest.young_modulus) - 3.568) <= 5e-4



@pytest.mark.slow  # two facet meshes of the preset (15 s); in CI
def test_the_material_resolution_presets_coarse_strengths_the_docs_quote():
    """docs/granular.md's material resolution study (workflow/presets/resolution_material.yaml:
    projected areas, stretched teeth): sigma_Y 1.051 and 1.047 MPa at d/a 4 and 6, E 0.582 and
    0.721 of d/a 16's 30574.5 MPa (its -0.418, -0.279); the finer meshes run in the preset."""
    from pathlib import Path

    import yaml

    from lem.studies.sweep import anchor_files, merge_nested, point_scene, points

    root = Path(__file__).resolve().parents[1]
    config = merge_nested(yaml.safe_load((root / "config.yaml").read_text()), yaml.safe_load(
        (root / "workflow" / "presets" / "resolution_material.yaml").read_text()))
    sweep = config["sweeps"]["resolution_material"]
    assert sweep["element"]["fracture_area"] == "projected"
    anchor_files(sweep, str(root))
    quoted = {4: (1.051, -0.418), 6: (1.047, -0.279)}
    for point in points(sweep):
        if point[3] in quoted:
            ds = run_scene(point_scene(config.get("defaults"), sweep, point))
            strength, e_gap = quoted[point[3]]
            assert float(ds.failure_stress) == pytest.approx(strength, abs=5e-4), point
            assert float(ds.young_modulus) / 30574.5371 - 1 == pytest.approx(e_gap, abs=5e-4)

def test_a_coarse_granular_scene_says_what_it_would_need():
    """The resolution note: below d/a = 16 (E) and 6 (contact forces), with the cost at 16."""
    def notes(d):
        return run_scene(load_scene(None, ["packing.file=scenes/packing_40.csv",
                                           "packing.lattice=fit", f"packing.diameter_nodes={d}",
                                           "element.threshold=.inf", "loading.steps=1",
                                           "solver.method=linear"])).attrs["notes"]

    coarse, middle, fine = notes(4), notes(8), notes(16)
    assert "4 lattice spacings per mean particle diameter" in coarse
    assert "below Pearson 0.95" in coarse and "at d/a = 16 this scene would have about" in coarse
    assert "contact forces are at Pearson >= 0.95" in middle
    assert "coarse granular mesh" not in fine
