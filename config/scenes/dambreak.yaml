# Dam break: a 1 m wide, 2 m high water column released at t = 0 in a 4 m long tank.
name: dambreak
dx: 0.02
h_factor: 1.2
duration: 1.5
output_interval: 0.05
gauge_interval: 0.01
fluid: {rho0: 1000.0, nu: 1.0e-6}
gravity: -9.81
domain: {xmin: -0.1, xmax: 4.1, zmin: -0.1, zmax: 5.5}
fluid_regions:
  - box: [0.0, 0.0, 1.0, 2.0]
solids:
  - polygon: [[-0.1, -0.1], [4.1, -0.1], [4.1, 5.0], [4.0, 5.0], [4.0, 0.0], [0.0, 0.0], [0.0, 5.0], [-0.1, 5.0]]
gauges:
  - {name: x0.5, x: 0.5}
  - {name: x2.0, x: 2.0}
  - {name: x3.5, x: 3.5}
probes:
  - {name: right_wall, x: 3.99, z: 0.16}
