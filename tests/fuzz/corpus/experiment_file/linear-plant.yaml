# Variant of paper.yaml: the same controllers on the linear model A x + E u.
arm: ../../data/arms/nakayama2015-printed.yaml
scenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0, sample_time: 0.001}
plant: {model: linear, rtol: 1.0e-8, atol: 1.0e-10}
controllers:
  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}
  - {name: LQR,  kind: lqr,  backend: schur,           Q: 0.001, R: 10}
