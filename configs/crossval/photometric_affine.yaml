pipeline:
  tracker:
    photometric_affine: true
