"""Pack the disks of one packing spec (lem.geometry.packing) and write the packing file.

Params: ``spec`` (lem.geometry.packing.packing_spec of a point's scene). Output: the file.
"""

from lem.geometry.packing import pack, save_packing
from lem.joblog import job_log


def main(smk):
    packing = pack(dict(smk.params.spec))
    save_packing(packing, smk.output[0])
    print(f"{packing.n_particles} disks, fraction {packing.fraction:.4f} ({packing.status}), "
          f"{packing.wall_time:.2f} s")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
