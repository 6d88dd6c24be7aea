"""Command line: ``lem run SCENE.yaml -o OUT.nc [--set section.key=value ...]``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ._version import __version__
from .drive.checkpoint import DEFAULT_EVERY, checkpoint_path
from .errors import SceneError
from .loading import LOADINGS
from .result import contract_text
from .scene import load_scene, spec_text

def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="lem", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Lattice element method: fracture of 2D lattices of fuses, springs or "
                    "beams, homogeneous or meshing the particles and matrix of a cemented "
                    "granular sample, under the tests of loading.mode (" + ", ".join(LOADINGS)
                    + ") or as periodic cells (Topin, Delenne & Radjai).",
        epilog="scene keys (YAML; any key may be omitted):\n" + spec_text() + "\n\n"
        + contract_text())
    p.add_argument("--version", action="version", version=f"lem {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run one scene and write its netCDF result",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       epilog=contract_text())
    r.add_argument("scene", help="scene YAML file ('-': read it from standard input; a scene "
                   "of all defaults is the mapping {})")
    r.add_argument("-o", "--output", required=True, help="netCDF result to write")
    r.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="SECTION.KEY=VALUE", help="override one scene key (repeatable)")
    r.add_argument("--progress", choices=("auto", "on", "off"), default="auto",
                   help="progress bar on stderr (auto: only on a terminal)")
    r.add_argument("--packing", metavar="FILE", help="packing file of the scene (lem pack); "
                   "without it a scene with particles is packed in this run")
    r.add_argument("--checkpoint-every", type=float, default=DEFAULT_EVERY, metavar="SECONDS",
                   help="write the run's state to OUTPUT.checkpoint.npz every SECONDS between "
                   f"steps or events (default {DEFAULT_EVERY:g}: a shorter run writes none; 0: "
                   "never); removed once the result is written")
    r.add_argument("--resume", action="store_true", help="go on from OUTPUT.checkpoint.npz "
                   "(same scene, same lem): the result is bit for bit the uninterrupted run's")
    k = sub.add_parser("pack", help="pack the disks of a scene and write the packing file")
    k.add_argument("scene", help="scene YAML file")
    k.add_argument("-o", "--output", required=True, help="packing netCDF to write")
    k.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="SECTION.KEY=VALUE", help="override one scene key (repeatable)")
    sub.add_parser("contract", help="print the result contract (every variable with its "
                   "dims, units and the runs that have it) as markdown: docs/results.md")
    g = sub.add_parser("plot", help="draw a run: its load curve with the breaks, the crack, "
                       "the damage map and, for granular samples, the force network and "
                       "densities")
    g.add_argument("result", help="netCDF result of lem run")
    g.add_argument("-o", "--output", help="PNG to write (default: the result's name with .png)")
    g.add_argument("--show", action="store_true", help="also open the PNG in the system's "
                   "viewer")
    e = sub.add_parser("export", help="write a result as VTK files for ParaView")
    e.add_argument("result", help="netCDF result of lem run")
    e.add_argument("--vtu", required=True, metavar="DIR", help="directory of the .vtu files")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "export":
        return _export(args)
    if args.command == "plot":
        return _plot(args)
    if args.command == "contract":
        from .result import contract_document

        sys.stdout.write(contract_document())
        return 0
    try:
        scene = load_scene(args.scene, args.overrides)
        _note_square(args.overrides, scene)
        _check_output(args.output, [args.scene, getattr(args, "packing", None),
                                    scene.packing.file, scene.packing.image])
        if args.command == "pack":
            return _pack(scene, args.output)
        packing = None
        if args.packing:
            from .geometry.packing import load_packing, packing_spec

            packing = load_packing(args.packing, packing_spec(scene))
        from . import simulate

        show = args.progress == "on" or (args.progress == "auto" and sys.stderr.isatty())
        progress = ProgressLine() if show else None
        saved = checkpoint_path(args.output)
        if args.resume and saved.is_file():
            print(f"lem: resuming from '{saved}'", file=sys.stderr)
        try:
            run = simulate(scene, progress=progress, packing=packing, checkpoint=saved,
                           checkpoint_every=args.checkpoint_every, resume=args.resume)
        finally:
            if progress is not None:
                progress.close()
    except SceneError as exc:
        print(f"lem: error: {exc}", file=sys.stderr)
        return 2
    from .drive.cell import CellRecord
    from .result import write_result

    try:
        variables, attrs = write_result(run, args.output)
    except OSError as exc:
        print(f"lem: error: cannot write '{args.output}': {exc.strerror}", file=sys.stderr)
        return 2
    saved.unlink(missing_ok=True)  # the result is whole: the checkpoint has done its work
    for note in filter(None, attrs["notes"].split(" | ")):
        print(f"lem: note: {note}", file=sys.stderr)
    quantities = None if isinstance(run, CellRecord) else run.quantities
    shown = [f"{SHORT.get(n, n)} = {float(variables[n][1]):.6g}"
             for n in run.scene.mode.headline(quantities) if n in variables]
    partial = attrs.get("partial_history", "").split(":")[0]  # where it stopped (the rest: attrs)
    partial = f"; {partial}" if partial else ""
    print(f"lem: {args.output}: {', '.join(shown)} ({attrs['status']}{partial}, "
          f"{attrs['wall_time_s']:.2f} s)")
    if not attrs["converged"]:
        print(f"lem: warning: {attrs['status']}", file=sys.stderr)
        return 3
    return 0


SHORT = {"poisson_ratio": "nu"}  # the summary line's short names


def _check_output(output: str, inputs: list) -> None:
    """The result is a netCDF file (``.nc``) and none of the run's inputs (the scene, its
    packing, its packing file or image): writing it must not overwrite what made it."""
    if not output.endswith(".nc"):
        raise SceneError(f"-o {output!r}: allowed: a file name ending in .nc (the result is "
                         "netCDF)")
    out = Path(output).resolve()
    for given in inputs:
        if given and given != "-" and Path(given).resolve() == out:
            raise SceneError(f"-o {output!r} is an input of this run ({given}); allowed: "
                             "another file, ending in .nc")


def _note_square(overrides: list[str], scene) -> None:
    """Sweeps set ny = nx; a scene does not. Say so when --set changes one side only."""
    given = {item.partition("=")[0].strip() for item in overrides}
    if ("lattice.nx" in given) != ("lattice.ny" in given):
        nx, ny = scene.lattice.nx, scene.lattice.ny
        if nx != ny:
            print(f"lem: note: the lattice is {nx} x {ny} (nx x ny): --set changes only the key "
                  "it names (sweeps set ny = nx; set both for a square sample)", file=sys.stderr)


def _pack(scene, output: str) -> int:
    from .geometry.packing import pack, packing_spec, save_packing

    if scene.packing.particles == 0:
        raise SceneError("scene key 'packing.particles': 0 (no particles); allowed: an integer "
                         ">= 1 to pack")
    packing = pack(packing_spec(scene))
    save_packing(packing, output)
    print(f"lem: {output}: {packing.n_particles} disks, fraction {packing.fraction:.4f} "
          f"({packing.status}, {packing.wall_time:.2f} s)")
    return 0


def _plot(args) -> int:
    import xarray as xr

    from .studies.run_plot import plot_run

    output = args.output or str(Path(args.result).with_suffix(".png"))
    if not output.endswith(".png") or Path(output).resolve() == Path(args.result).resolve():
        print(f"lem: error: -o {output!r}: allowed: a file name ending in .png, not the "
              "result", file=sys.stderr)
        return 2
    try:
        with xr.open_dataset(args.result) as ds:
            ds.load()
    except (OSError, ValueError) as exc:
        print(f"lem: error: cannot read '{args.result}' as a lem result: {exc}",
              file=sys.stderr)
        return 2
    if "scene" not in ds.attrs:
        print(f"lem: error: '{args.result}' is not a lem run result (no scene attribute)",
              file=sys.stderr)
        return 2
    panels = plot_run(ds, output)
    print(f"lem: wrote {output}: {'; '.join(panels)}")
    if args.show:
        import webbrowser

        webbrowser.open(Path(output).resolve().as_uri())
    return 0


def _export(args) -> int:
    from .export import export_vtu

    try:
        files = export_vtu(args.result, args.vtu)
    except (OSError, ValueError) as exc:
        print(f"lem: error: {exc}", file=sys.stderr)
        return 2
    print(f"lem: wrote {len(files)} VTK files to {args.vtu}")
    return 0


class ProgressLine:
    """One line on stderr, rewritten after each step or event: the bar (steps) or the strain
    reached (events), stress, broken elements, elapsed time and, for steps, the ETA."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.perf_counter()
        self.open = False

    def __call__(self, p) -> None:
        elapsed = time.perf_counter() - self.start
        stats = f"strain {p.strain:.4g}  stress {p.stress:.4g}  broken {p.broken}"
        if p.total:
            width = 30
            done = int(width * p.done / p.total)
            eta = elapsed / p.done * (p.total - p.done) if p.done else float("nan")
            line = (f"[{'#' * done}{'.' * (width - done)}] step {p.done}/{p.total}  {stats}  "
                    f"{_clock(elapsed)} elapsed, ETA {_clock(eta)}")
        else:
            line = (f"event {p.done}  {stats} (max_strain {p.max_strain:.4g})  "
                    f"{_clock(elapsed)} elapsed")
        self.stream.write("\r" + line + "\033[K")
        self.stream.flush()
        self.open = True

    def close(self) -> None:
        """End the line, so that what follows starts on its own."""
        if self.open:
            self.stream.write("\n")
            self.stream.flush()
            self.open = False


def _clock(seconds: float) -> str:
    if not seconds == seconds:  # NaN: not known yet
        return "--:--"
    m, s = divmod(int(round(seconds)), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


if __name__ == "__main__":
    sys.exit(main())
