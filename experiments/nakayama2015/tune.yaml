# Q/R tuning of the paper's SDRE controller (section 5, experiments/nakayama2015/paper.yaml):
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
# Every tendon taut (at least 0.5 N) and inside the NST's fitted range [0, 12 mm] (hence at most
# the 75 N the fit gives at 12 mm), from t = 20 ms on. From t = 0 they cannot all hold: the
# initial state itself puts two tendons 12.9 mm below zero and two at 34 mm (697 N) before any
# control acts (u(0) = −K x(0) sees no velocity yet), and the study found no gain in the bounds
# that brings the first samples inside (tune-whole-run.yaml: the least-violating point and the
# binding constraint). The first 20 samples are the time the motors are given to take up the
# slack; from 10 ms on the study finds no feasible point either (TUNING.md).
constraints: {from_time_s: 0.02, min_tension_N: 0.5, peak_tension_N: 75, elongation_in_fit: true}
# A global stage with true NLopt constraints (ISRES), two seeded runs in parallel, then COBYLA
# polishing the two best distinct points in parallel.
stages:
  - {algorithm: GN_ISRES, max_evaluations: 100, starts: 2, seed: 1}
  - {algorithm: LN_COBYLA, max_evaluations: 50, starts: 2, xtol_rel: 1.0e-4}
threads: 0                       # all cores
