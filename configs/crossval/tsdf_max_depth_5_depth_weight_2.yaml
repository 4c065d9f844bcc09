pipeline:
  tsdf:
    max_depth: 5.0
  experimental:
    depth_weight_power: 2
    depth_weight_near: 1.0
