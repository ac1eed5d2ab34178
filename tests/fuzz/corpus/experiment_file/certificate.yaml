# Nakayama (2015), section 5, with the stability certificate of Theorem 2.1: V̇ of the plant
# against the model's xᵀΔXx along both runs (the paper's figures 6-9), and ΔX(x) < 0 over a box
# of (Δq2, Δq2') that holds the motion of paper.yaml (there Δq2 runs over [-90, 18] deg and Δq2'
# over [-1700, 9400] deg/s). The λ_max map is exact, not a slice: X depends on Δq2 alone, so ΔX
# depends on (Δq2, Δq2') alone.
arm: ../../data/arms/nakayama2015-printed.yaml
scenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0, sample_time: 0.001}
plant: {model: nonlinear, coriolis: true, rtol: 1.0e-8, atol: 1.0e-10}
controllers:
  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}
  - {name: LQR,  kind: lqr,  backend: schur,           Q: 0.001, R: 10}
certificate:
  region: {dq_2_deg: [-90, 45], dqdot_2_deg_s: [-3000, 10000]}  # states not named are held at zero
  grid: [136, 131]                                              # 1 deg by 100 deg/s
  multistart: 8
