# SLURM through snakemake-executor-plugin-slurm (pip install -e '.[cluster]').
#   snakemake --workflow-profile workflow/profiles/slurm --configfile workflow/presets/paper.yaml
# Per-rule threads, mem_mb and runtime are declared in the rules; only site settings live here.
executor: slurm
jobs: 200
latency-wait: 60
retries: 1
rerun-incomplete: true
default-resources:
  slurm_partition: "compute"    # your site's partition
  # slurm_account: "myproject"  # your site's account, if it needs one
