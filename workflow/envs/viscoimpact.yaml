# Conda environment of every rule but the benchmark's (snakemake --sdm conda).
# Python and pip from conda-forge; every Python package pinned to requirements.lock (the versions
# `make venv` installs; tests/unit/test_conventions.py checks the pins and that the list covers
# the package's dependencies).  The viscoimpact package itself is not installed here: Snakemake's
# script directive puts the running Snakemake's sys.path (where the package is installed, or src/
# of a clone) after this environment's own packages, so jobs import viscoimpact from there and
# every other package from here.
name: viscoimpact
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - certifi==2026.10.19.post1
      - cftime==1.6.6.1
      - contourpy==1.3.3
      - cycler==0.12.1
      - fonttools==4.69.1
      - kiwisolver==1.5.1
      - llvmlite==0.50.0
      - matplotlib==3.11.2
      - mpmath==1.4.1
      - netCDF4==1.7.5.1.post1
      - numba==0.68.1
      - numpy==2.4.6
      - packaging==25.0
      - pandas==3.1.2
      - pillow==13.0.0
      - pyparsing==3.3.3
      - python-dateutil==4.0.0
      - PyYAML==6.0.4
      - scipy==1.17.1
      - tzdata==2026.6
      - xarray==2026.9.0
