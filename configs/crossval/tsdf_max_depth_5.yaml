pipeline:
  tsdf:
    max_depth: 5.0
