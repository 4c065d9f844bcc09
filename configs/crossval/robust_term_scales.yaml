pipeline:
  tracker:
    photometric_weight: 1
  experimental:
    robust_term_scales: true
