# Design comparison (SPEC §5): every design below is one scene file config/designs/NAME.yaml,
# run with the selected preset, analysed over one shared window and compared with the
# baseline. Checked against workflow/schemas/config.schema.yaml before any job.
#
# Adding a design: copy a scene file to config/designs/NAME.yaml, change what differs and
# add one line here, e.g.  - {name: NAME, eurotop: {type: smooth_slope, tan_alpha: 0.5}}
# (the eurotop and reference entries are optional; the bare name works too).

designs:
  # EurOtop 2018 estimate (SPEC §3; irregular-wave formulas, used with H for Hm0):
  # rock armour in front of a crown wall, gamma_f = 0.40 (two layers, permeable core)
  - {name: porous, eurotop: {type: armoured_crown_wall, gamma_f: 0.40}}
  # reference: increase over the baseline in %, the paper's ISPH and Liu et al.'s RANS
  - {name: vertical, eurotop: {type: vertical_wall}, reference: {paper: 55, liu: 45}}
  # the 1:1.5 impermeable slope, tan(alpha) = 1/1.5 (a breakwater section's armour_slope
  # takes its place, e.g. in a sweep over the slope)
  - {name: sloping, eurotop: {type: smooth_slope, tan_alpha: 0.6667}, reference: {paper: 105, liu: 100}}

baseline: porous

# Presets override scene keys in every design. `paper` is the paper's resolution and
# duration; `quick` the same 13 s at twice the spacing (a quarter of the particles).
# `repeats` (a workflow key, not a scene key): runs of every design, r0 as drawn and
# repeat k with its fluid lattice perturbed by at most 0.01 dx (scene seed k); the
# summary's 95 % intervals pool the waves of all repeats (3 x 5 waves per design).
# time_step: 1.5 times the scenes' default CFL number, force factor and cap (0.002 s):
# steps land on the 10-ms gauge samples in equal parts, so a cap of 3 ms gives four steps of
# 2.5 ms a sample instead of five of 2 ms, 1.25 times fewer steps, with the paper preset's
# three-repeat answer unchanged within its intervals (docs/validation.md, "The time step
# at dx = 0.01 m, three repeats"). One paper run costs 1.2–2.5 CPU-minutes (2026-12-24).
presets:
  paper: {dx: 0.01, duration: 13.0, repeats: 3,
          time_step: {cfl: 0.375, force_factor: 0.375, dt_max: 0.003}}
  quick: {dx: 0.02, duration: 13.0, repeats: 3,
          time_step: {cfl: 0.375, force_factor: 0.375, dt_max: 0.003}}

# The preset `snakemake --cores 2` runs; `--config preset=quick` picks another. The default
# is the paper's resolution: its nine runs (three designs of about 16,000 particles, three
# repeats each) took 8–11 min on a 2-core machine with numba's cache warm (2026-12-24;
# 13 min 46 s from a fresh checkout on 2026-12-22), within the 20 that the default should
# need there.
preset: paper

# Threads per job. With --cores 2 and simulate: 1 two designs run side by side; with
# share_idle_cores a simulation that runs alone (the third design) takes both cores, and
# gives one back when another starts (same result on any number of threads; local runs
# only, a cluster job keeps its own threads).
threads: {simulate: 1, analyse: 2, share_idle_cores: true}

analysis:
  # start of the analysis window: half a period before the first overtopping among the
  # designs ("first_overtopping") or a time in s; the window ends after whole wave periods
  window_start: first_overtopping
  threshold_m2: 0.0          # a design has overtopped once its volume exceeds this (m3/m)

figures:
  window: {xmin: -1.0, xmax: 0.7, zmin: -0.3, zmax: 0.35}   # the field figures' view, m
  dpi: 150

dask:
  scheduler: threads         # or local, tcp://HOST:8786, a scheduler file *.json (distributed)

# The speed-accuracy study, its own target: `snakemake --cores 2 study` (not part of the
# default run). On top of the selected preset (duration etc. are the preset's): the designs
# below over the resolution series (dx, m; the three finest give the observed order, the
# Richardson-extrapolated value and the GCI), and at the coarsest dx the time-step factors
# (each multiplies time_step.cfl, force_factor and dt_max together; the scene schema caps cfl
# and force_factor at 0.5, so 4/3 is the most with the presets' 0.375: 1.333 gives steps of
# 3.33 ms, three a gauge sample) and the PPE tolerances
# (pressure_solver.tolerance). Factor 1 and the scene's own tolerance (1e-6) are the coarsest
# resolution case. A case whose scene is a preset's (dx 0.02 = quick, dx 0.01 = paper) takes
# that preset's run instead of running it again (reuse_runs).
# -> results/{preset}/study/speed_accuracy.csv, .md, convergence.csv, pareto.png, .pdf
study:
  designs: [porous, vertical]
  resolutions: [0.02, 0.015, 0.01]
  time_step_factors: [0.5, 1.0, 1.333]
  tolerances: [1.0e-4, 1.0e-6, 1.0e-8]
  reuse_runs: true

# Parametric design studies, their own target: `snakemake --cores 2 sweep` (not part of the
# default run; with the selected preset and its repeats, e.g. --config preset=quick). Each
# sweep runs `design` over the values of its parameters (dotted scene keys; `combine: grid`
# for every combination, the default, or `zip`), and compares each point with
# `compare_with` at the same values (or, where that design does not set the key, with it as
# it stands; without compare_with, with the design as it stands): the increase is
# 100 (V_point / V_compared - 1) %. The points are named DESIGN@KEY=VALUE, e.g.
# vertical@crest_level=0.04. -> results/{preset}/sweeps/{NAME}.csv, .png, .pdf
sweeps:
  # the freeboard Rc: the bare caisson's increase over the porous design at each crest level
  freeboard:
    design: vertical
    parameters:
      breakwater.crest_level: [0.0, 0.02, 0.04, 0.06]
    compare_with: porous
  # the armour's slope, 1:1.5 (the paper's) to 1:3, against the porous design as it stands
  armour_slope:
    design: porous
    parameters:
      breakwater.armour_slope: [1.5, 2.0, 2.5, 3.0]
  # the wave height: the bare caisson's increase over the porous design for each H
  wave_height:
    design: vertical
    parameters:
      paddle.height: [0.07, 0.09, 0.105, 0.12]
    compare_with: porous
