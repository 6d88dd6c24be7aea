"""Run one sweep point.

Inputs: ``packing``, the point's packing file (none without particles). Output: ``snakemake.output[0]``, the run's netCDF (lem.result contract).
Params: ``scene``, the resolved scene of the point (built in common.smk from ``defaults``,
the sweep's overrides and the point's nx, alpha, beta, seed). Log: status of the run.
"""

from lem import run_scene, scene_from_dict, write_atomic
from lem.geometry.packing import load_packing, packing_spec
from lem.joblog import job_log


def main(smk):
    scene = scene_from_dict(smk.params.scene)
    packing = None
    if smk.input.packing:
        packing = load_packing(smk.input.packing[0], packing_spec(scene))
    ds = run_scene(scene, packing=packing)
    write_atomic(ds, smk.output[0])
    print(f"{ds.attrs['status']}; converged={ds.attrs['converged']}; "
          f"wall_time={ds.attrs['wall_time_s']:.3f} s; notes: {ds.attrs['notes'] or 'none'}")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
