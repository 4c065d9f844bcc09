pipeline:
  experimental:
    depth_weight_power: 2
    depth_weight_near: 1.0
