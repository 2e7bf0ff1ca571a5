# #16's report: the presets again, one change at a time against the design files as they
# stand (the stream-function paddle, the overtopped water returned). Each preset below is
# `paper` or `quick` with one change in every design (one scene key; for *_order_2_gain_2
# the paddle's order with its gain):
#
#   snakemake --cores 2 --configfile config/config.yaml config/changes/config.yaml --config preset=quick_order_1
#
# -> results/{preset}/summary/ (overtopping.md, per_wave.csv, waves.csv), as the preset's own
# run; docs/validation.md, "One change at a time", gives what each did.
# every preset takes the shipped presets' steps (config/config.yaml), written once here
presets:
  paper_order_1: {dx: 0.01, duration: 13.0, repeats: 3, paddle: {order: 1},
                  time_step: &steps {cfl: 0.375, force_factor: 0.375, dt_max: 0.003}}
  paper_order_2: {dx: 0.01, duration: 13.0, repeats: 3, paddle: {order: 2},
                  time_step: *steps}
  paper_no_return: {dx: 0.01, duration: 13.0, repeats: 3, overtopping: {return: none},
                    time_step: *steps}
  # Madsen's motion with the measured factor on it (isph.paddle, second_order_gain)
  paper_order_2_gain_2: {dx: 0.01, duration: 13.0, repeats: 3,
                         paddle: {order: 2, second_order_gain: 2.0}, time_step: *steps}
  quick_order_1: {dx: 0.02, duration: 13.0, repeats: 3, paddle: {order: 1},
                  time_step: *steps}
  quick_order_2: {dx: 0.02, duration: 13.0, repeats: 3, paddle: {order: 2},
                  time_step: *steps}
  quick_no_return: {dx: 0.02, duration: 13.0, repeats: 3, overtopping: {return: none},
                    time_step: *steps}
  quick_order_2_gain_2: {dx: 0.02, duration: 13.0, repeats: 3,
                         paddle: {order: 2, second_order_gain: 2.0}, time_step: *steps}
