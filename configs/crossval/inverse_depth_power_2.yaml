pipeline:
  tracker:
    inverse_depth_power: 2
