# JSON Schema (as YAML) of config/config.yaml, checked by snakemake.utils.validate before
# any job (workflow/rules/common.smk adds the checks a schema cannot make: that the design
# files exist, that the baseline is a design, that the preset is defined, and that every
# design's scene is valid with the preset applied).
$schema: "https://json-schema.org/draft/2020-12/schema"
type: object
additionalProperties: false
required: [designs, baseline, preset, presets]
$defs:
  name:
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    not: {enum: [summary, figures, scenes, study, sweeps]}
  percent: {type: number}
  positive_list:
    type: array
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
  coefficient: {type: number, exclusiveMinimum: 0}
  eurotop:
    description: structure type and coefficients of the EurOtop (2018) estimate (SPEC §3)
    type: object
    additionalProperties: false
    required: [type]
    properties:
      type: {enum: [vertical_wall, smooth_slope, armoured_crown_wall]}
      tan_alpha: {$ref: "#/$defs/coefficient"}
      gamma_b: {$ref: "#/$defs/coefficient"}
      gamma_f: {$ref: "#/$defs/coefficient"}
      gamma_beta: {$ref: "#/$defs/coefficient"}
      gamma_v: {$ref: "#/$defs/coefficient"}
  design:
    description: a design, config/designs/NAME.yaml; either the name alone or a mapping
    if: {type: string}
    then: {$ref: "#/$defs/name"}
    else:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {$ref: "#/$defs/name"}
        label: {type: string}
        eurotop: {$ref: "#/$defs/eurotop"}
        reference:
          description: published increases of overtopping over the baseline, %
          type: object
          additionalProperties: false
          properties:
            paper: {$ref: "#/$defs/percent"}
            liu: {$ref: "#/$defs/percent"}
properties:
  designs:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/design"}
  baseline: {$ref: "#/$defs/name"}
  preset: {type: string}
  presets:
    description: preset name -> scene keys it overrides in every design (SPEC §4 keys)
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      properties:
        # runs of every design: r0 as drawn, repeat k with its fluid lattice perturbed
        # (scene seed k); the intervals of the summary rest on them
        repeats: {type: integer, minimum: 1, maximum: 100, default: 1}
  threads:
    type: object
    additionalProperties: false
    default: {}
    properties:
      simulate: {type: integer, minimum: 1, default: 1}
      analyse: {type: integer, minimum: 1, default: 2}
      # run locally, a simulation takes the cores that the simulations beside it leave
      # idle (up to --cores), same result; never under a cluster executor
      share_idle_cores: {type: boolean, default: true}
  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      window_start:
        description: '"first_overtopping" or a fixed start time in s'
        anyOf:
          - {const: first_overtopping}
          - {type: number, minimum: 0}
        default: first_overtopping
      threshold_m2:
        description: cumulative volume (m3 per m) above which a design has overtopped
        type: number
        minimum: 0
        default: 0.0
  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      window:
        description: the part of the flume the field figures show, m
        type: object
        additionalProperties: false
        required: [xmin, xmax, zmin, zmax]
        default: {xmin: -1.0, xmax: 0.7, zmin: -0.3, zmax: 0.35}
        properties:
          xmin: {type: number}
          xmax: {type: number}
          zmin: {type: number}
          zmax: {type: number}
      dpi: {type: integer, minimum: 50, maximum: 600, default: 150}
  dask:
    type: object
    additionalProperties: false
    default: {}
    properties:
      scheduler:
        description: >-
          threads (dask's threaded scheduler, `threads` workers), synchronous, local (a
          distributed LocalCluster inside the job) or the address of a running distributed
          scheduler (tcp://host:8786) or its scheduler file (*.json)
        type: string
        default: threads
  study:
    description: >-
      the speed-accuracy study (`snakemake --cores 2 study`), run on top of the selected
      preset: a resolution series, time-step factors and PPE tolerances
    type: object
    additionalProperties: false
    default: {}
    properties:
      designs:
        description: the designs it runs (among `designs`, the baseline included)
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/name"}
        default: [porous, vertical]
      resolutions:
        description: particle spacings dx (m); the three finest give the order and GCI
        $ref: "#/$defs/positive_list"
        minItems: 3
        default: [0.02, 0.015, 0.01]
      time_step_factors:
        description: >-
          factors of time_step.cfl, force_factor and dt_max together, at the coarsest
          spacing (the scene schema caps cfl and force_factor at 0.5: 4/3 with the
          presets' 0.375, 2 with the scene's own 0.25)
        $ref: "#/$defs/positive_list"
        default: [0.5, 1.0, 1.333]
      tolerances:
        description: pressure_solver.tolerance values, at the coarsest spacing
        $ref: "#/$defs/positive_list"
        items: {maximum: 0.1}
        default: [1.0e-4, 1.0e-6, 1.0e-8]
      reuse_runs:
        description: >-
          a case whose scene is exactly a preset's scene of the design takes that preset's
          run (results/PRESET/DESIGN/r0/) instead of running it again
        type: boolean
        default: true
  sweeps:
    description: >-
      parametric design studies (`snakemake --cores 2 sweep`), run with the selected
      preset: a design over a grid or zipped lists of scene parameters, each point compared
      with another design at the same values (isph.analysis.sweep)
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [design, parameters]
      properties:
        design: {$ref: "#/$defs/name"}
        compare_with: {$ref: "#/$defs/name"}
        combine: {enum: [grid, zip], default: grid}
        parameters:
          description: dotted scene key -> list of values, e.g. breakwater.crest_level
          type: object
          minProperties: 1
          propertyNames:
            pattern: "^[A-Za-z_][A-Za-z0-9_]*(\\.([A-Za-z_][A-Za-z0-9_]*|[0-9]+))*$"
          additionalProperties:
            type: array
            minItems: 1
            items: {type: [number, string, boolean]}
