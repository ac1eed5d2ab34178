# The arm of Nakayama (2015), section 5, at the operating point that reproduces the paper's
# printed A, E and F. Everything but the operating point is identical to nakayama2015.yaml.
# The printed matrices are not what f_b = 5 N gives (l_o = 4.15 mm, f_t' = 2.08 kN/m there):
# all their entries imply one common tendon stiffness of 15.32 kN/m (least squares over every
# printed entry of magnitude > 1; each entry agrees to 0.25 %), reached at l_o = 10.67 mm where
# the tension is 47.4 N. See data/arms/README.md.
name: nakayama2015-printed
links:                                  # from the base outwards
  - {length: 0.08,  com: 0.0182, mass: 0.252, inertia: 3.323e-4}   # L1, L1g, m1, I1
  - {length: 0.122, com: 0.051,  mass: 0.143, inertia: 6.049e-4}   # L2, L2g, m2, I2
# a1 = m1 L1g² + m1 L1² + I1 as printed (reproduces the printed damping entries, NOTES point 2);
# M12 = a2 + a3 cos q2 (the printed "2 a3" is a misprint: only this reproduces the printed F).
mass_matrix: nakayama2015-as-printed
damping: [0.005, 0.005]                 # diagonal of D [N m s/rad]
gravity: [0, 0]                         # horizontal arm: g(q) = 0
tendons:
  jacobian_scale: 0.015                 # joint pulley radius R [m]
  jacobian:                             # J_t / R, one row per tendon (columns: joint 1, joint 2)
    - [-1,  0]
    - [ 1,  0]
    - [-1,  1]
    - [ 1, -1]
    - [-1, -1]
    - [ 1,  1]
  motor_pulley_radius: 0.01             # R_a [m], every motor
nst:
  # f_t(l) = 2.12e14 l⁶ − 6.6e12 l⁵ + 8.03e10 l⁴ − 4.38e8 l³ + 1.27e6 l² − 5.63e2 l  [N, l in m],
  # as ascending coefficients c0..c6.
  coefficients: [0, -5.63e2, 1.27e6, -4.38e8, 8.03e10, -6.6e12, 2.12e14]
  # The fitted range is not printed. Chosen from the curve's shape: the fit dips below zero on
  # (0, 0.53 mm) (an artefact, clipped to 0), then rises convexly; past 12 mm the l⁶ term takes
  # over and the tension explodes (75 N at 12 mm, 267 N at 15 mm, 29 kN at 28 mm), far beyond the
  # few-to-tens of newtons a small NST works at. 12 mm covers both operating points in use here
  # (4.15 mm for 5 N, 10.7 mm for the printed matrices) with margin. See data/arms/README.md.
  fitted_range: [0, 0.012]
  out_of_range: end-slope               # beyond 12 mm continue with the slope at 12 mm
operating_point:
  q_deg: [-45, 90]                      # q_o
  stiffness: 1.532e4                    # f_t'(l_o) [N/m] on every tendon (tension there: 47.4 N)
