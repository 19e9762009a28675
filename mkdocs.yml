# The documentation site: the pages of docs/ and the API reference generated from the
# docstrings (numpydoc form).  Build: pip install -e .[docs] && mkdocs build --strict
site_name: flightdyn
site_description: Flight dynamics of light airplanes and small morphing UAVs
docs_dir: docs
strict: true
validation:                 # with strict, each of these is an error
  omitted_files: warn       # a page of docs/ left out of the nav
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
theme:
  name: readthedocs
  navigation_depth: 3
  collapse_navigation: true
hooks:
  - docs/hooks/api_links.py
exclude_docs: |
  hooks/
plugins:
  - search
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: false
            show_root_toc_entry: false
            show_symbol_type_heading: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_signature_annotations: false
            separate_signature: true
            show_if_no_docstring: false
nav:
  - Home: index.md
  - Guide:
      - Architecture: architecture.md
      - Conventions: conventions.md
      - Aircraft and scenario files: aircraft-files.md
      - Trim, linearisation, modes: analysis.md
      - The derivative model: derivative-model.md
      - The rotary-balance model: rotary-model.md
      - Vortex lattice: vlm.md
      - Spin: spin.md
      - Morphing MAV: morphing.md
      - Morphing maps: morphing-maps.md
      - Missions: missions.md
      - Scale: scale.md
      - Real time and JSBSim export: realtime.md
      - Turbulence: turbulence.md
      - References: references.md
  - Validation:
      - Core engine: validation/core.md
      - JSBSim: validation/jsbsim.md
      - Navion modes: validation/navion_modes.md
      - Navion performance: validation/navion_performance.md
      - Vortex lattice: validation/vlm.md
      - Spin aerodynamics (TM-4009): validation/tm4009.md
  - API reference:
      - Overview: api/index.md
      - flightdyn: api/flightdyn.md
      - Aircraft and running it:
          - aircraft: api/aircraft.md
          - simulation: api/simulation.md
          - scenario: api/scenario.md
          - inputs: api/inputs.md
          - controllers: api/controllers.md
          - results: api/results.md
      - Many runs:
          - batch: api/batch.md
          - montecarlo: api/montecarlo.md
          - distributed: api/distributed.md
      - Models:
          - mass: api/mass.md
          - propulsion: api/propulsion.md
          - atmosphere: api/atmosphere.md
          - frames: api/frames.md
          - turbulence: api/turbulence.md
          - units: api/units.md
      - Aerodynamics:
          - aero.base: api/aero_base.md
          - aero.derivatives: api/aero_derivatives.md
          - aero.rotary: api/aero_rotary.md
          - aero.vlm: api/aero_vlm.md
      - Analysis:
          - analysis.trim: api/trim.md
          - analysis.linearize: api/linearize.md
          - analysis.modes: api/modes.md
          - analysis.control_design: api/control_design.md
          - analysis.identify: api/identify.md
          - analysis.spin: api/spin.md
      - Morphing MAV:
          - morphing: api/morphing.md
          - morphing.vehicle: api/morphing_vehicle.md
          - morphing.planform: api/morphing_planform.md
          - morphing.lattice: api/morphing_lattice.md
          - morphing.mass: api/morphing_mass.md
          - morphing.aero: api/morphing_aero.md
          - morphing.aircraft: api/morphing_aircraft.md
          - morphing.sweep: api/morphing_sweep.md
          - morphing.performance: api/morphing_performance.md
          - morphing.mission: api/morphing_mission.md
          - morphing.control: api/morphing_control.md
          - morphing.lpv: api/morphing_lpv.md
          - morphing.plot: api/morphing_plot.md
          - morphing.data: api/morphing_data.md
      - Real time and export:
          - realtime.fly: api/realtime_fly.md
          - io.jsbsim: api/io_jsbsim.md
