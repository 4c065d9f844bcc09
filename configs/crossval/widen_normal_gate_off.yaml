# The tracker before session 16: the fixed 20 deg normal gate at every depth.
pipeline:
  tracker:
    widen_normal_gate: false
