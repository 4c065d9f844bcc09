dataset:
  layout: auto
  camera_preset: auto
  intrinsics: ~
  distortion: ~
  depth_correction: ~
  depth_scale: ~
  max_time_difference: 0.02
  colour_registered: ~
pipeline:
  model_downscale: 2
  model_refresh:
    max_frames: 3
    max_translation: 0.05
    max_rotation_deg: 3
  submaps:
    max_translation: 1
    max_rotation_deg: 60
    handover_frames: 20
    handover_min_coverage: 0.7
  tsdf:
    voxel_size: 0.01
    truncation: 0.03
    max_weight: 64
    min_depth: 0.2
    max_depth: 4
    raycast_max_depth: 6
    raycast_step_factor: 0.8
    simd: true
    initial_blocks: 4096
  tracker:
    levels: 3
    iterations: [10, 5, 4]
    geometric_weight: 1
    photometric_weight: 2
    photometric_level_factor: 0.25
    huber_geometric: 0.01
    huber_photometric: 0.05
    inverse_depth_power: 3
    photometric_inverse_depth_power: 2
    max_correspondence_distance: 0.05
    coarse_distance_factor: 1.5
    max_normal_angle_deg: 20
    coarse_normal_angle_factor: 1.5
    widen_normal_gate: true
    normal_spread_factor: 2
    max_widened_normal_angle_deg: 60
    convergence_translation: 0.0003
    convergence_rotation: 0.0003
    min_inliers: 100
    min_inlier_fraction: 0.1
    max_geometric_rmse: 0.03
    max_photometric_rmse: 0.3
    max_condition_number: 100000
    max_translation_from_guess: 0.3
    max_rotation_from_guess_deg: 30
  use_backend: true
  synchronous_backend: false
  localise_only: false
  map_memory:
    compact: true
    budget_mb: 1024
    keep_recent: 2
    spill_folder: ""
  backend:
    local_window: 5
    final_global_ba: true
    odometry_sigma_translation: 0.005
    odometry_sigma_rotation: 0.002
    feature_sigma_scale: 10
    orb:
      num_features: 1000
      scale_factor: 1.2
      levels: 8
      fast_threshold: 20
      edge_threshold: 19
      max_depth_spread: 0.03
    association:
      coarse_radius_px: 15
      coarse_max_hamming: 50
      coarse_max_ratio: 0.8
      fine_radius_px: 4
      fine_max_hamming: 100
      fine_max_ratio: 0.9
      max_point_distance: 0.08
      max_neighbours: 8
      neighbour_radius: 4
      neighbour_max_angle_deg: 90
    culling:
      min_visible: 4
      min_found_ratio: 0.25
    refinement:
      rounds: 4
      iterations: 10
      chi2_mono: 5.991
      chi2_rgbd: 7.815
      min_inliers: 12
    loop_fusion:
      radius_px: 4
      max_hamming: 100
      max_ratio: 0.9
      max_point_distance: 0.03
      neighbours: 3
    ba:
      max_iterations: 20
      refine_iterations: 10
      depth_sigma_factor: 0.0029
      huber_mono: 2.4477
      huber_rgbd: 2.7955
      chi2_outlier_mono: 5.991
      chi2_outlier_rgbd: 7.815
      dense_schur_max_keyframes: 40
      num_threads: 1
  loops:
    enabled: true
    max_distance: 1.5
    max_angle_deg: 90
    sigma_translation: 0.005
    sigma_rotation: 0.002
    robust_scale: 10
    odometry_bound:
      translation: 0.1
      translation_per_metre: 0.05
      rotation_deg: 8
      rotation_deg_per_metre: 1
  recovery:
    enabled: true
    check_translation: 0.04
    check_rotation_deg: 5
    agree_translation: 0.03
    agree_rotation_deg: 2
    unconfirmed_min_fraction: 0.4
    informative_keypoints: 100
    min_inliers: 20
    inlier_threshold: 0.03
    max_hamming: 64
  place_recognition:
    enabled: true
    model: ""
    max_points: 4096
    candidates: 3
    skip_recent: 1
    min_inliers: 12
    inlier_threshold: 0.05
  relocalisation:
    enabled: true
    every_frames: 5
    min_inliers: 25
    verify_candidates: 2
    max_speed: 2
    max_turn_rate_deg: 360
    jump_translation: 0.2
    jump_rotation_deg: 15
  verification:
    min_inlier_fraction: 0.3
    agree_translation: 0.03
    agree_rotation_deg: 2
    second_look: true
    unlinked_factor: 0.5
    agree_distance: 0.02
    min_agreement: 0
    free_space_margin: 0.05
    free_space_margin_per_m2: 0.0043
    max_free_space_violation: 0.05
    max_volume_violation: 0.05
    max_sigma_translation: 0.02
    max_sigma_rotation_deg: 1
  experimental:
# EXPERIMENTAL: A/B switches measured and left at these values (docs/records/); not for production
    photometric_affine: false
    robust_term_scales: false
    residual_scale:
      huber_k: 1.345
      min_geometric: 0.001
      min_photometric: 0.004
      min_samples: 50
    depth_weight_power: 0
    depth_weight_near: 1
    recovery_use_features: true
    wide_search:
      enabled: false
      translation_step: 0.05
      rotation_step_deg: 4
      rings: 2
      gate_factor: 2
    inject_loops:
      every: 0
      translation: 0.5
      rotation_deg: 15
      skip_verification: false
synth:
  scene: default
  random:
    min_extent: 5
    max_extent: 8
    min_height: 2.5
    max_height: 3.2
    min_wall_objects: 4
    max_wall_objects: 10
    wall_band: 0.8
    clearance: 0.6
    repeated_row: true
    texturing: mixed
  building:
    rooms_per_side: 2
    room_width: 5
    room_depth: 4
    corridor_width: 2.4
    height: 2.8
    door_width: 1.4
    wall_thickness: 0.12
    revisit: true
    max_step: 0.03
    identical_rooms: false
  frames: 600
  first_frames: 0
  blackout_begin: 0
  blackout_end: 0
  width: 640
  height: 480
  distortion: ~
  camera_effects:
    exposure_amplitude: 0
    exposure_period: 3
    white_balance_amplitude: 0
    vignetting: 0
  noise: true
  seed: 1
  fps: 30
  start_time: 1
  depth_scale: 5000
  noise_model:
    lateral_sigma_px: 0.5
    disparity_constant: 120
    disparity_sigma_px: 0.166666666666667
    disparity_quantum_px: 0.125
    grazing_cos: 0.15
    dropout_ramp_cos: 0.3
    min_depth: 0.3
    max_depth: 6
    colour_sigma: 2
place:
  ransac:
    inlier_threshold: 0.05
    max_iterations: 20000
    confidence: 0.999
    edge_length_ratio: 0.9
    min_sample_spread: 0.02
    min_inliers: 3
    seed: 1
  match:
    max_hamming: 80
    against_every_point: true
  orb:
    num_features: 1000
    scale_factor: 1.2
    levels: 8
    fast_threshold: 20
    edge_threshold: 19
    max_depth_spread: 0.03
  fpfh:
    voxel: 0.05
    normal_radius: 0.1
    feature_radius: 0.25
    max_depth: 4
train:
  net:
    k_local: 16
    local_dim: 128
    keypoints: 512
    nms_radius: 0.1
    k_global: 16
    global_hidden: 256
    vlad_dim: 64
    clusters: 64
    global_dim: 256
    offset_scale: 0.1
    neighbourhood_local: true
    global_on_keypoints: true
  local:
    epochs: 20
    pairs_per_batch: 6
    steps_per_epoch: 0
    anchors: 256
    min_overlap: 0.3
    max_overlap: 0.95
    positive_radius: 0.06
    negative_radius: 0.2
    margin: 1
    negative_weight: 5
    saliency_weight: 0.2
    learning_rate: 0.0005
  global:
    epochs: 20
    steps_per_epoch: 0
    positives: 2
    negatives: 4
    same_sequence_negatives: 2
    positive_overlap: 0.4
    negative_overlap: 0.05
    margin1: 0.5
    margin2: 0.2
    learning_rate: 0.0005
  augment:
    yaw: 0.785
    tilt_sigma: 0.06
    tilt_clip: 0.18
    jitter_sigma: 0.004
    jitter_clip: 0.01
    colour_sigma: 0.03
  weight_decay: 1e-05
  seed: 1
fragments:
  frames_per_fragment: 50
  cloud:
    max_points: 4096
    min_points: 256
    min_leaf: 0.03
eval:
  ate:
    max_time_difference: 0.02
    offset: 0
    scale: 1
    estimate_scale: false
  rpe:
    delta: 1
    delta_unit: s
    offset: 0
    scale: 1
  recon:
    samples: 200000
    completeness_threshold: 0.02
    seed: 1
  reloc:
    min_rotation: 0.2
    min_translation: 0.2
    success_rotation: 0.2
    success_translation: 0.2
    max_pairs: 500
    seed: 1
    covisibility:
      alpha: 0.4
      depth_tolerance: 0.05
      cell: 4
