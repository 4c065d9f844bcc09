pipeline:
  tsdf:
    max_depth: 6.0
