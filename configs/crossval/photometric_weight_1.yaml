pipeline:
  tracker:
    photometric_weight: 1
