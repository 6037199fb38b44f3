# UR5e: the standard Denavit-Hartenberg parameters Universal Robots publishes, one row per
# joint (a and d in metres, alpha in degrees; theta is the joint variable).
dh:
  - {a: 0.0, d: 0.1625, alpha: !degrees 90}
  - {a: -0.425, d: 0.0, alpha: !degrees 0}
  - {a: -0.3922, d: 0.0, alpha: !degrees 0}
  - {a: 0.0, d: 0.1333, alpha: !degrees 90}
  - {a: 0.0, d: 0.0997, alpha: !degrees -90}
  - {a: 0.0, d: 0.0996, alpha: !degrees 0}
