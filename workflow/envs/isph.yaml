# Conda environment of every workflow job that runs a script or a shell command
# (`snakemake --software-deployment-method conda`): the pins of environment.txt, the
# mainstream packages from conda-forge, Snakemake and its executor plugins (bioconda
# packages, not on conda-forge) from PyPI. tests/workflow/test_conda_env.py checks that the
# two lists agree; change both together.
#
# The isph package itself is installed by isph.post-deploy.sh beside this file, which
# Snakemake runs once in the new environment from the workflow's working directory (the
# repository root), so that it works wherever --conda-prefix puts the environments. By
# hand:  conda env create -f workflow/envs/isph.yaml -n isph && conda activate isph
#        && pip install --no-deps --no-build-isolation -e .
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - setuptools>=64
  - numpy=2.4.6
  - numba=0.68.1
  - llvmlite=0.50.0
  - scipy=1.17.1
  - pyamg=5.4.1
  - xarray=2026.9.0
  - cftime=1.6.6.1
  - dask-core=2026.11.0
  - distributed=2026.11.0
  - pandas=3.1.2
  - matplotlib-base=3.11.2
  - pyyaml=6.0.4
  - jsonschema=4.26.0
  - tqdm=4.70.1
  - psutil=7.2.2
  - compliance-checker=6.1.0
  - cf-units=3.3.1
  - pytest=9.2.0
  - pytest-xdist=3.9.0
  - execnet=2.1.2
  - hypothesis=6.173.2
  - pip:
      # a PyPI post-release (the wheel bundles netCDF-C and HDF5)
      - netCDF4==1.7.5.1.post1
      - raschii==2.0.0
      - snakemake==9.27.1
      - snakemake-executor-plugin-cluster-generic==1.0.9
      - snakemake-executor-plugin-slurm==2.8.0
      - snakemake-executor-plugin-slurm-jobstep==0.6.1
