pipeline:
  experimental:
    photometric_affine: true
