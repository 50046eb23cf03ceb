estimator: head_hand
events: {stable_frames: 2}
