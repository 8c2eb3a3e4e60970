# The manual: `scripts/docs.sh` builds it into build/site with MathJax served from the site itself.
site_name: hydroservo manual
site_description: Simulate, identify, tune and verify electro-hydraulic servo presses
docs_dir: docs
site_dir: build/site
use_directory_urls: false
strict: true
theme:
  name: material
  font: false  # Material fetches Google Fonts otherwise: the site loads nothing from outside
  features:
    - navigation.sections
    - toc.follow
extra:
  generator: false  # no "Made with Material" link to the outside
markdown_extensions:
  - admonition
  - tables
  - attr_list
  - def_list
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.highlight:
      use_pygments: true
  - pymdownx.superfences
  - pymdownx.details
extra_javascript:
  - javascripts/mathjax-config.js
  - mathjax/MathJax.js?config=TeX-AMS_CHTML
nav:
  - Getting started: index.md
  - Tutorials:
      - The paper's loop: tutorials/paper-loop.md
      - Your own press: tutorials/own-press.md
      - Tune and check a controller: tutorials/tune.md
      - Identify from a rig's record: tutorials/identify.md
      - Sweeps and Monte Carlo: tutorials/sweeps.md
      - Firmware, SIL and PIL: tutorials/firmware.md
      - Python: tutorials/python.md
  - The model:
      - Overview and units: model/index.md
      - The paper's load-pressure plant: model/load-pressure.md
      - The two-chamber plant: model/two-chamber.md
      - Valve, orifice, friction, stops, workpiece: model/elements.md
      - The supply unit: model/supply.md
      - The energy balance: model/energy.md
      - The paper's inconsistencies: model/paper.md
  - Simulation:
      - Solvers: simulation/solvers.md
      - The simulator in depth: simulation/simulator.md
      - The microcontroller: simulation/microcontroller.md
      - Controllers and the firmware in depth: simulation/controllers.md
      - Firmware fixed-point formats: simulation/fixed-point.md
  - Reference:
      - The scenario file: reference/scenario.md
      - Plant, supply and controller keys: reference/keys.md
      - Commands: reference/cli.md
      - Commands in depth: reference/commands-in-depth.md
      - Python API: reference/python.md
      - Outputs (signals.csv, metrics.json): reference/outputs.md
      - Exit codes and errors: reference/exit-codes.md
      - Reliability: reference/reliability.md
  - Validation: validation.md
  - Development:
      - Layout of the source: development/layout.md
      - Random presses: development/random-presses.md
      - Fuzzing: development/fuzzing.md
      - Speed and benchmarks: development/benchmarks.md
