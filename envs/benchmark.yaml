# Conda environment for `snakemake --sdm conda`: the same pins as envs/requirements.txt
# (tests/test_environment_files.py checks that the two agree). torch comes from PyPI's CPU wheel.
# The last line installs this repository's package, drlbench (pip reads it relative to envs/).
name: drlbench
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - torch==2.13.0
      - stable-baselines3==2.9.2
      - sb3-contrib==2.9.2
      - gymnasium[mujoco]==1.4.0
      - mujoco==4.0.1
      - pybullet==3.2.7
      - pybullet-envs-gymnasium==0.6.0
      - dm-control==1.0.52
      - shimmy==2.0.1
      - snakemake==9.27.1
      - jsonschema==4.26.0
      - pyyaml==6.0.4
      - numpy==2.4.6
      - pandas==3.1.2
      - pyarrow==26.0.1
      - duckdb==2.0.1
      - scipy==1.17.1
      - matplotlib==3.11.2
      - seaborn==0.13.2
      - pillow==13.0.0
      - pygments==2.21.0
      - tensorboard==2.22.0
      - -e ..
