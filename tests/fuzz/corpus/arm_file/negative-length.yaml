name: a
links:
  - {length: -1, com: 0, mass: 1, inertia: 0}
