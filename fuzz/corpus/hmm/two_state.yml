format_version: 1
kind: hmm
states: 2
dim: 2
components: 2
covariance_type: full
initial: [1, 0]
transition:
  - [0.9, 0.1]
  - [0, 1]
emissions:
  - weights: [0.5, 0.5]
    means:
      - [0, 0]
      - [1, 0]
    covariances:
      -
        - [1, 0.2]
        - [0.2, 1]
      -
        - [0.5, 0]
        - [0, 0.5]
  - weights: [0.25, 0.75]
    means:
      - [0, 1]
      - [1, 1]
    covariances:
      -
        - [1, 0]
        - [0, 1]
      -
        - [2, 0]
        - [0, 2]
