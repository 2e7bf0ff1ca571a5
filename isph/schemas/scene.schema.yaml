# JSON Schema (written as YAML) of a scene file. SPEC §4 lists the keys users rely on;
# the README documents every key, its unit and its default.
$schema: "https://json-schema.org/draft/2020-12/schema"
type: object
additionalProperties: false
required: [name, dx, duration, output_interval, domain, fluid_regions]
$defs:
  point:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  polygon:
    type: array
    items: {$ref: "#/$defs/point"}
    minItems: 3
properties:
  # letters, digits and _ . - (and @ = , + of a sweep's point, e.g. porous@crest_level=0.04)
  name: {type: string, pattern: "^[A-Za-z0-9_.@=,+-]+$"}
  dx: {type: number, exclusiveMinimum: 0}
  h_factor: {type: number, minimum: 1.0, maximum: 2.0, default: 1.2}
  duration: {type: number, exclusiveMinimum: 0}
  output_interval: {type: number, exclusiveMinimum: 0}
  gauge_interval: {type: number, exclusiveMinimum: 0, default: 0.01}
  checkpoint_interval: {type: number, exclusiveMinimum: 0}
  # a repeat's reproducible perturbation: the fluid lattice displaced by at most 0.01 dx,
  # drawn from this seed (absent: unperturbed); recorded in the datasets
  seed: {type: integer, minimum: 0}
  fluid:
    type: object
    additionalProperties: false
    default: {}
    properties:
      rho0: {type: number, exclusiveMinimum: 0, default: 1000.0}
      nu: {type: number, minimum: 0, default: 1.0e-6}
  gravity: {type: number, default: -9.81}
  domain:
    type: object
    additionalProperties: false
    required: [xmin, xmax, zmin, zmax]
    properties:
      xmin: {type: number}
      xmax: {type: number}
      zmin: {type: number}
      zmax: {type: number}
  fluid_regions:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [box]
      properties:
        box:
          type: array
          items: {type: number}
          minItems: 4
          maxItems: 4
  solids:
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [polygon]
      properties:
        polygon: {$ref: "#/$defs/polygon"}
        # set on what a breakwater section built (isph.geometry.breakwater_parts), which
        # is rebuilt from the section each time the scene is loaded
        source: {const: breakwater}
  # how the walls behind a face off the lattice's axes (a slope) are built: the lattice's
  # nodes inside the solid (a staircase), or rows along the face (isph.geometry)
  walls:
    type: object
    additionalProperties: false
    default: {}
    properties:
      sloped_faces: {enum: [lattice, fitted], default: lattice}
  porous:
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [polygon]
      properties:
        polygon: {$ref: "#/$defs/polygon"}
        # the drag law (isph/physics/porous.py): eq 5 with C_D and a physical length L
        # (the paper's DX at which C_D = 1.25 was set, not the particle spacing), or Van
        # Gent's Forchheimer resistance from the armour's porosity and stone diameter
        drag_model: {enum: [paper, forchheimer], default: paper}
        drag_coefficient: {type: number, minimum: 0, default: 1.25}
        drag_length: {type: number, exclusiveMinimum: 0, default: 0.01}
        porosity: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5}
        stone_diameter: {type: number, exclusiveMinimum: 0}
        forchheimer_alpha: {type: number, minimum: 0, default: 1000.0}
        forchheimer_beta: {type: number, minimum: 0, default: 1.1}
        # set on what a breakwater section built (isph.geometry.breakwater_parts), which
        # is rebuilt from the section each time the scene is loaded
        source: {const: breakwater}
  # a parametric structure (isph.geometry.breakwater_parts): on the bed, its caisson's
  # front wall at wall_x (or the armour's toe at toe_x), the crest crest_level above the
  # still water (z = 0); it adds the solids, the porous armour, the overtopping line at
  # the caisson's rear crest edge and, where the scene has none, three toe gauges
  breakwater:
    type: object
    additionalProperties: false
    required: [type, crest_level]
    properties:
      type: {enum: [caisson, armoured_caisson, sloping_wall]}
      crest_level: {type: number}                                # m above the still water
      caisson_width: {type: number, exclusiveMinimum: 0, default: 0.18}   # m
      wall_x: {type: number}          # x of the caisson's front wall, m [0, or from toe_x]
      toe_x: {type: number}           # x of the armour's or slope's toe, m
      bed_level: {type: number}       # z of the bed, m [-paddle.depth]
      armour_slope: {type: number, exclusiveMinimum: 0, default: 1.5}   # cot(alpha), 1:N
      berm_width: {type: number, minimum: 0, default: 0.05}     # at the crest, m
      porosity: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5}
      drag_coefficient: {type: number, minimum: 0, default: 1.25}
      drag_length: {type: number, exclusiveMinimum: 0, default: 0.01}   # m, eq 5's L
  paddle:
    type: object
    additionalProperties: false
    required: [x, height, period, depth]
    properties:
      x: {type: number}
      height: {type: number, exclusiveMinimum: 0}
      period: {type: number, exclusiveMinimum: 0}
      depth: {type: number, exclusiveMinimum: 0}
      stroke: {type: number, exclusiveMinimum: 0}
      ramp_periods: {type: number, minimum: 0, default: 2}
      absorbing: {type: boolean, default: false}
      # 1: Biesel's motion; 2: Madsen's second-order motion on top; stream_function: the
      # motion of Fenton's wave (isph.paddle.stream_function_motion). Without it: 2 where
      # the Ursell number exceeds isph.paddle.SECOND_ORDER_URSELL (and no stroke is given)
      order: {enum: [1, 2, stream_function]}
      # order 2 only: a measured factor on Madsen's A2 (isph.paddle), 1 without it
      second_order_gain: {type: number, exclusiveMinimum: 0, maximum: 4}
      # order 2 or stream_function: a factor on the mass transport's long wave in the
      # absorber's target (isph.paddle.mass_transport_level; 1 the theory's), 0 without it;
      # order 1 has none whatever the key
      mass_transport_gain: {type: number, minimum: 0, maximum: 2}
  gauges:
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [name, x]
      properties:
        name: {type: string}
        x: {type: number}
        # what the analysis uses the gauge for (isph/analysis/wave_report.py): toe (one
        # of three or more in front of the structure, for the incident and reflected
        # waves) or level (the mean water level, far from the structure)
        group: {enum: [toe, level]}
        # set on what a breakwater section built (isph.geometry.breakwater_parts), which
        # is rebuilt from the section each time the scene is loaded
        source: {const: breakwater}
  probes:
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [name, x, z]
      properties:
        name: {type: string}
        x: {type: number}
        z: {type: number}
  overtopping:
    type: object
    additionalProperties: false
    # x and z_min are required unless a breakwater section sets them (isph/scene.py)
    properties:
      x: {type: number}
      z_min: {type: number}
      # what becomes of water that has landed behind the structure: it leaves (none) or
      # is pumped back through the paddle face (recirculate; needs a paddle)
      return: {enum: [none, recirculate], default: none}
      # set on what a breakwater section built (isph.geometry.breakwater_parts), which
      # is rebuilt from the section each time the scene is loaded
      source: {const: breakwater}
  physics:
    type: object
    additionalProperties: false
    default: {}
    properties:
      turbulence: {enum: [none, sps], default: none}
      smagorinsky: {type: number, minimum: 0, default: 0.1}
  pressure_solver:
    type: object
    additionalProperties: false
    default: {}
    properties:
      method: {enum: [two_level, cg, amg], default: two_level}
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-6}
      max_iterations: {type: integer, minimum: 1, default: 1000}
      density_weight: {type: number, minimum: 0, maximum: 1, default: 0.05}
      gradient: {enum: [renormalised, symmetric], default: renormalised}
  free_surface:
    type: object
    additionalProperties: false
    default: {}
    properties:
      divergence_threshold: {type: number, minimum: 0, maximum: 2, default: 1.5}
      density_threshold: {type: number, minimum: 0, maximum: 1, default: 0.0}
      collision_distance: {type: number, minimum: 0, maximum: 1, default: 0.0}
      wall_collision_distance: {type: number, minimum: 0, maximum: 1, default: 0.0}
      clip_negative_pressure: {type: boolean, default: false}
  time_step:
    type: object
    additionalProperties: false
    default: {}
    properties:
      cfl: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.25}
      force_factor: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.25}
      dt_max: {type: number, exclusiveMinimum: 0, default: 0.002}
      dt_min: {type: number, exclusiveMinimum: 0, default: 1.0e-6}
  shifting:
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      coefficient: {type: number, minimum: 0, default: 2.0}
      max_fraction: {type: number, minimum: 0, maximum: 0.5, default: 0.1}
      surface: {enum: [none, tangential], default: none}
