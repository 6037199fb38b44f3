# UR10e: the standard Denavit-Hartenberg parameters Universal Robots publishes, one row per
# joint (a and d in metres, alpha in degrees; theta is the joint variable).
dh:
  - {a: 0.0, d: 0.1807, alpha: !degrees 90}
  - {a: -0.6127, d: 0.0, alpha: !degrees 0}
  - {a: -0.57155, d: 0.0, alpha: !degrees 0}
  - {a: 0.0, d: 0.17415, alpha: !degrees 90}
  - {a: 0.0, d: 0.11985, alpha: !degrees -90}
  - {a: 0.0, d: 0.11655, alpha: !degrees 0}
