format_version: 1
kind: hmm
states: 3
dim: 2
components: 1
covariance_type: diagonal
initial: [0.5, 0.5, 0]
transition:
  - [0.8, 0.2, 0]
  - [0, 0.7, 0.3]
  - [0, 0, 1]
emissions:
  - weights: [1]
    means:
      - [0, 0]
    covariances:
      - [1, 2]
  - weights: [1]
    means:
      - [1, 0]
    covariances:
      - [0.5, 0.5]
  - weights: [1]
    means:
      - [2, 1]
    covariances:
      - [3, 1e-3]
