name: three-link
links:
  - {length: 0.3, com: 0.12, mass: 1.2, inertia: 0.01}
  - {length: 0.25, com: 0.1, mass: 0.8, inertia: 0.006}
  - {length: 0.15, com: 0.07, mass: 0.3, inertia: 0.002}
mass_matrix: planar-serial
damping: [[0.02, 0, 0], [0, 0.015, 0], [0, 0, 0.01]]
gravity: [0, 0]                # equal stiffnesses give equal tensions, which hold no gravity
tendons:
  jacobian_scale: 0.02
  jacobian: [[-1, 0, 0], [1, -1, 0], [0, 1, -1], [0, 0, 1]]
  motor_pulley_radius: [0.01, 0.012, 0.01, 0.011]
nst:
  coefficients: [0, -5.63e2, 1.27e6, -4.38e8, 8.03e10, -6.6e12, 2.12e14]
  fitted_range: [0, 0.012]
  out_of_range: end-slope
operating_point:
  q: [0.1, 0.2, -0.3]
  stiffness: [600, 600, 600, 600]
