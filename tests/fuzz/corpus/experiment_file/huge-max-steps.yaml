arm: ../../data/arms/nakayama2015.yaml
scenario: {q_initial_deg: [0, 0], duration: 1, sample_time: 0.01}
plant: {max_steps: 1e300}
controllers:
  - {name: S, kind: sdre, Q: [[1, 2], [3, 4]], R: 1}
