# Nakayama (2015), section 5: return of the 2-joint, 6-tendon arm from q = [-45, 0] deg to the
# operating point q_o = [-45, 90] deg, SDRE (extended quadratic Lyapunov function) against LQR,
# Q = 0.001 I, R = 10 I, 1 ms sampling, on the nonlinear arm. The arm is the one whose bilinear
# model reproduces the paper's printed A, E, F (see data/arms/README.md and README.md here).
arm: ../../data/arms/nakayama2015-printed.yaml
scenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0, sample_time: 0.001}
plant: {model: nonlinear, coriolis: true, rtol: 1.0e-8, atol: 1.0e-10}
controllers:
  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}
  - {name: LQR,  kind: lqr,  backend: schur,           Q: 0.001, R: 10}
