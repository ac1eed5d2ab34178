# tune.yaml with its constraints over the whole run, t ≥ 0 — the case that cannot be met:
# `sdre tune` this file to see the least-violating point and the binding constraint (TUNING.md).
# Otherwise identical to tune.yaml: Q/R tuning of the paper's SDRE controller (paper.yaml),
# return of the printed arm from q = [-45, 0] deg to q_o = [-45, 90] deg on the nonlinear,
# CVODE-integrated arm, baseline = the paper's Q = 0.001 I, R = 10 I. `sdre tune` this file;
# results and what they mean in TUNING.md.
experiment: paper.yaml
controller: SDRE                 # newton-kleinman, hold-last-gain, warm-started, as in the paper run
scenario: {duration: 0.4}        # the baseline settles at 0.291 s; 0.4 s shows it settle
plant: {max_steps: 5000}         # per 1 ms interval: a run that needs more has blown up anyway
aggregate: worst
# Q: one weight per state (angles and rates); R: one per motor, the first held at the paper's 10
# (scaling Q and R together does not change the gain, so that direction is not searched).
weights: {Q: per-state, R: per-input, Q_log10: [-6, 1], R_log10: [-1, 3]}
objective: {itae_weight: 1.0, penalty_weight: 10.0, divergence_factor: 3}
# Every tendon taut (≥ 0.5 N) and inside the NST's fitted range [0, 12 mm] at every sample.
constraints: {from_time_s: 0.0, min_tension_N: 0.5, peak_tension_N: 75, elongation_in_fit: true}
stages:
  - {algorithm: GN_ISRES, max_evaluations: 100, starts: 2, seed: 1}
  - {algorithm: LN_COBYLA, max_evaluations: 50, starts: 2, xtol_rel: 1.0e-4}
threads: 0
