# SLURM through snakemake-executor-plugin-slurm (pip install -e '.[cluster]'):
#   snakemake --workflow-profile workflow/profiles/slurm --configfile workflow/presets/paper.yaml
# Per-rule threads, mem_mb and runtime are declared in the rules (workflow/rules/common.smk);
# this file holds site settings only. tests/test_slurm.py runs it on a real one-node cluster.
executor: slurm
jobs: 100
latency-wait: 30
retries: 1                      # a failed or pre-empted job is resubmitted once
rerun-incomplete: true          # resubmit what a killed run left half-done
slurm-no-account: true          # sites with accounting: delete this line, set slurm_account
slurm-status-command: squeue    # sacct needs accounting; squeue works on every cluster
slurm-init-seconds-before-status-checks: 5
# Each chunk (the points of a sweep on one network) is a cluster job; small chunks share one:
# 4 chunks of ~1-60 s each make a job of minutes, so the ~5-20 s a scheduler takes to start a
# job stays a small part of its run time. The link rules run on the submitting host.
groups:
  run_chunk: chunks
group-components:
  chunks: 4
cores: 2                        # a group job asks for 2 cores and runs its chunks 2 at a time
default-resources:
  # slurm_partition: "compute"  # your site's partition (default: the cluster's default)
  # slurm_account: "myproject"  # with accounting enabled
  mem_mb: 1000
  runtime: 30
