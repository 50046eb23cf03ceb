estimator: hmm
fallback_estimator: head_hand
estimators:
  arm_length_m: 0.7
  estimate_shoulder: true
  shoulder_offset_m: [0.19, 0.24, 0.08]
  min_ray_length_m: 0.1
task:
  angular_tolerance_deg: 10
  max_object_distance_m: 8
  max_floor_distance_m: 6
events:
  stable_s: 0.3
  stable_frames: 3
  cursor_in_move_to: true
tracker:
  seed: 3
  depth: {block_size: 7, match_left_border: true}
  person: {floor_point: [0, 1.2, 0.1]}
  face: {cascade_path: "", search_dirs: [/usr/share/opencv4/haarcascades]}
  torso: {enabled: true, band_height_m: 0.4}
