# UR10e: link masses (kg) and centres of mass (m, in DH frame i) as Universal Robots
# publishes them; radius and length (m) of the solid cylinder whose inertia stands in for
# the link's (an estimate: the published data has no inertia tensors).
base: {mass: 6.0, com: [0.0, 0.0, 0.03], radius: 0.095, length: 0.06}
links:
  - {mass: 7.369, com: [0.021, -0.027, 0.0], radius: 0.075, length: 0.18}
  - {mass: 13.051, com: [0.38, 0.0, 0.158], radius: 0.075, length: 0.6127}
  - {mass: 3.989, com: [0.24, 0.0, 0.068], radius: 0.06, length: 0.57155}
  - {mass: 2.1, com: [0.0, 0.007, 0.018], radius: 0.05, length: 0.14}
  - {mass: 1.98, com: [0.0, 0.007, 0.018], radius: 0.05, length: 0.14}
  - {mass: 0.615, com: [0.0, 0.0, -0.026], radius: 0.05, length: 0.05}
