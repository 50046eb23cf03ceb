format_version: 1
floor: {point: [0.0, 1.3, 0.0], normal: [0.0, -1.0, 0.0]}
camera_pose: {height_m: 1.3, pitch_deg: 0.0}
objects:
  - {id: tv, kind: screen, center: [1.6, 0.0, 0.8], size: [0.9, 0.55, 0.05], normal: [0, 0, 1], up: [0, -1, 0]}
  - {id: picture_frame, kind: object, center: [-2.2, -0.5, 2.0], size: [0.03, 0.3, 0.4]}
