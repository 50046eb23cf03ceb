subject: s01
fps: 10
handedness: left
height_m: 1.72
notes: walked in
list: [1, 2]
