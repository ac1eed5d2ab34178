# Variant of paper.yaml: the arm at the bias tension the paper states (f_b = 5 N, stiffness
# 2.08 kN/m, 7.4 times softer than the printed matrices imply).
arm: ../../data/arms/nakayama2015.yaml
scenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0, sample_time: 0.001}
plant: {model: nonlinear, coriolis: true, rtol: 1.0e-8, atol: 1.0e-10}
controllers:
  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}
  - {name: LQR,  kind: lqr,  backend: schur,           Q: 0.001, R: 10}
