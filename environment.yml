# conda users: conda env create -f environment.yml && conda activate labkit
# The same packages and lower bounds as pyproject.toml (tests/project/test_environment.py checks it).
# VTK comes as conda-forge's OSMesa build, which renders headless with no system GL at all.
name: labkit
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python >=3.10
  - numpy >=1.24
  - vtk-base >=9.4 *osmesa*
  - pyvista >=0.44
  - ipywidgets >=8,<9
  - anywidget >=0.11
  - scikit-image >=0.22
  - pillow >=10
  - nbformat >=5.9
  - nbclient >=0.8
  - ipykernel >=6.25
  - matplotlib-base >=3.7
  # [dev]
  - pytest >=8
  - nbmake >=1.5
  - ruff >=0.4
  - mypy >=1.10
  - jupyterlab >=4
  - ipyevents >=2
  - playwright >=1.40
  - voila >=0.5
  - nbgrader >=0.9.6
  - pip
  - pip:
      # not on conda-forge: ctypes over the system's libseccomp.so.2 (the grader's sandbox)
      - pyseccomp >=0.1.2
      - --no-deps -e .
