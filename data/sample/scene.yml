format_version: 1
floor: {point: [0, 1.3, 0], normal: [0, -1, 0]}
camera_pose: {height_m: 1.3, pitch_deg: 0}
objects:
  - {id: tv, kind: screen, center: [1.5, -0.05, 0.6], size: [0.9, 0.55, 0.05], normal: [0, 0, 1], up: [0, -1, 0]}
  - {id: picture_frame, kind: object, center: [-2.23, -0.45, 1.6], size: [0.03, 0.4, 0.5]}
  - {id: poster, kind: object, center: [2.23, -0.5, 2.4], size: [0.03, 0.6, 0.45]}
  - {id: clock, kind: object, center: [-0.9, -0.75, -0.98], size: [0.3, 0.3, 0.04]}
  - {id: bookshelf, kind: object, center: [2.05, 0.5, 1.2], size: [0.35, 1.6, 0.7]}
  - {id: cabinet, kind: object, center: [-0.4, 0.9, -0.75], size: [0.8, 0.8, 0.45]}
  - {id: plant, kind: object, center: [-1.7, 0.95, 0.5], size: [0.4, 0.7, 0.4]}
  - {id: basket, kind: object, center: [0.7, 1.15, 1.3], size: [0.4, 0.3, 0.3]}
