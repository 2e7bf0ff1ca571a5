# Tiny configuration of the workflow's end-to-end test (tests/workflow/): the designs of
# config/config.yaml on a very coarse lattice for two simulated seconds (the waves have not
# reached the structures yet; the test checks the plumbing, not the physics), two repeats
# of each. Used on top
# of config/config.yaml:  snakemake --cores 2 --configfile config/test/config.yaml
preset: test
presets:
  test: {dx: 0.04, duration: 2.0, output_interval: 0.1, gauge_interval: 0.02, repeats: 2}
# The study (`snakemake --cores 2 --configfile config/test/config.yaml study`) on the same
# coarse lattices: three spacings, one time-step factor and one tolerance besides the
# defaults (the dx0.04 case is the test preset's own run).
study:
  resolutions: [0.05, 0.045, 0.04]
  time_step_factors: [2.0]
  tolerances: [1.0e-4]
# A sweep on the test preset (`snakemake --cores 2 --configfile config/test/config.yaml
# results/test/sweeps/crest.csv`): two crest levels of the bare caisson against the porous
# design at the same levels.
sweeps:
  crest:
    design: vertical
    parameters:
      breakwater.crest_level: [0.02, 0.04]
    compare_with: porous
