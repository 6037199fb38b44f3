# UR5e: link masses (kg) and centres of mass (m, in DH frame i) as Universal Robots
# publishes them; radius and length (m) of the solid cylinder whose inertia stands in for
# the link's (an estimate: the published data has no inertia tensors).
base: {mass: 4.0, com: [0.0, 0.0, 0.025], radius: 0.075, length: 0.05}
links:
  - {mass: 3.761, com: [0.0, -0.02561, 0.00193], radius: 0.06, length: 0.15}
  - {mass: 8.058, com: [0.2125, 0.0, 0.11336], radius: 0.06, length: 0.425}
  - {mass: 2.846, com: [0.15, 0.0, 0.0265], radius: 0.05, length: 0.3922}
  - {mass: 1.37, com: [0.0, -0.0018, 0.01634], radius: 0.045, length: 0.12}
  - {mass: 1.3, com: [0.0, 0.0018, 0.01634], radius: 0.045, length: 0.12}
  - {mass: 0.365, com: [0.0, 0.0, -0.001159], radius: 0.045, length: 0.035}
