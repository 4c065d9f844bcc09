pipeline:
  tracker:
    robust_term_scales: true
    photometric_weight: 1
