pipeline:
  tracker:
    photometric_weight: 8
  experimental:
    robust_term_scales: true
