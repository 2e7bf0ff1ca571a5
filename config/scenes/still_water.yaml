# Still water in a closed tank: the hydrostatic validation scene (and the benchmark's).
# 4 m long, 0.28 m deep (the paper's still-water depth), walls and bed 3 layers thick.
name: still_water
dx: 0.01
h_factor: 1.2
duration: 3.0
output_interval: 0.1
gauge_interval: 0.01
fluid: {rho0: 1000.0, nu: 1.0e-6}
gravity: -9.81
domain: {xmin: -0.05, xmax: 4.05, zmin: -0.05, zmax: 0.5}
fluid_regions:
  - box: [0.0, 0.0, 4.0, 0.28]
solids:
  - polygon: [[-0.05, -0.05], [4.05, -0.05], [4.05, 0.45], [4.0, 0.45], [4.0, 0.0], [0.0, 0.0], [0.0, 0.45], [-0.05, 0.45]]
gauges:
  - {name: centre, x: 2.0}
  - {name: quarter, x: 1.0}
probes:
  - {name: bed_centre, x: 2.0, z: 0.02}
  - {name: mid_depth, x: 2.0, z: 0.14}
