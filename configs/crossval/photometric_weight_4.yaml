pipeline:
  tracker:
    photometric_weight: 4
