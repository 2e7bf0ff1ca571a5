# Caisson breakwater with a porous rock armour in front of its wall (SPEC §3), the paper's
# baseline design. The geometry is a reconstruction from the numbers the paper states (its
# sketch did not survive): origin where the still-water line meets the caisson's front wall,
# x landward, z up. Copy this file to make a new design; change only what differs.
name: porous
dx: 0.01                     # paper's spacing (m); the workflow's presets override it
h_factor: 1.2
duration: 13.0               # s, as in the paper
output_interval: 0.05        # particle snapshots (s)
gauge_interval: 0.01         # gauges, probes and overtopping (s)
fluid: {rho0: 1000.0, nu: 1.0e-6}
gravity: -9.81
domain: {xmin: -5.3, xmax: 0.7, zmin: -0.35, zmax: 0.8}
fluid_regions:
  - box: [-5.12, -0.28, 0.0, 0.0]          # still water, depth d = 0.28 m, paddle to wall
solids:
  - polygon: [[-5.3, -0.35], [0.7, -0.35], [0.7, -0.28], [-5.3, -0.28]]   # flume bed
# the structure, built on the bed (z = -0.28 m, the paddle's depth): a caisson 0.18 m wide
# with its front wall at x = 0 and its crest 0.02 m above the still water, and against the
# wall a porous armour, a 1:1.5 slope from its toe (x = -0.50 m) to a 0.05 m berm at crest
# level. It also sets the overtopping line (the caisson's rear crest edge, x = 0.18 m).
breakwater:
  type: armoured_caisson
  crest_level: 0.02          # m above the still water: the freeboard Rc
  caisson_width: 0.18
  wall_x: 0.0
  armour_slope: 1.5          # 1:1.5
  berm_width: 0.05
  drag_coefficient: 1.25     # C_D of eq 5, the paper's value
  drag_length: 0.01          # L of eq 5 (m): the paper's DX where C_D was set, fixed for every dx
  porosity: 0.5              # the experiment's; does not enter eq 5
# the paper's wave: regular, T = 1.4 s, H = 0.105 m (Ursell number 21), absorbing piston
# paddle moved as Fenton's stream-function wave (with the tangential surface below, the
# incident wave at the toe within 5 % of Fenton's at dx = 0.01 m; docs/validation.md); the
# absorber's target holds the long wave of the wave's mass transport as measured at the
# face, 0.65 of -M/sqrt(g d) (python -m tests.validation.face_level sloping 4)
paddle: {x: -5.12, height: 0.105, period: 1.4, depth: 0.28, ramp_periods: 2, absorbing: true,
         order: stream_function, mass_transport_gain: 0.65}
gauges:
  - {name: g-4.0, x: -4.0, group: level}   # the mean water level, far from the structure
  - {name: g-2.0, x: -2.0}
  - {name: g-1.0, x: -1.0}
  - {name: g-0.5, x: -0.5}
  # in front of the toe (x = -0.5 m): incident and reflected waves by least squares
  - {name: toe-1.4, x: -1.4, group: toe}
  - {name: toe-1.1, x: -1.1, group: toe}
  - {name: toe-0.8, x: -0.8, group: toe}
probes:                      # on the caisson's front wall, half a spacing in front of it
  - {name: wall_z-0.2, x: -0.005, z: -0.2}
  - {name: wall_z-0.1, x: -0.005, z: -0.1}
  - {name: wall_z0.0, x: -0.005, z: 0.0}
# water crossing the vertical through the caisson's rear crest edge above the crest overtops
# (the line comes from the breakwater section); once landed behind the caisson it is pumped
# back through the paddle face, so that the flume keeps its still-water level (and the
# design its freeboard)
overtopping: {return: recirculate}
physics: {turbulence: sps, smagorinsky: 0.1}
# surface particles closer than half a spacing stop approaching each other, and stop
# approaching a solid within half a spacing of its face (docs/method.md, free surface)
free_surface: {collision_distance: 0.5, wall_collision_distance: 0.5}
# surface particles shifted along the surface only (Lind et al. 2012), so that the wave
# is not lost along the flume (docs/method.md, free surface)
shifting: {surface: tangential}
