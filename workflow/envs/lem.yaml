# Software of every rule, for `snakemake --sdm conda` (the default run uses the venv that
# installed lem: `pip install -e '.[workflow]'`).
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - pip
  - pip:
      - -e ../..
