# UR10e joint limits: positions and velocities in degrees (per second), efforts in N m.
joint_limits:
  shoulder_pan: {min_position: !degrees -360.0, max_position: !degrees 360.0, max_effort: 330.0, max_velocity: !degrees 120.0}
  shoulder_lift: {min_position: !degrees -360.0, max_position: !degrees 360.0, max_effort: 330.0, max_velocity: !degrees 120.0}
  elbow: {min_position: !degrees -180.0, max_position: !degrees 180.0, max_effort: 150.0, max_velocity: !degrees 180.0}
  wrist_1: {min_position: !degrees -360.0, max_position: !degrees 360.0, max_effort: 56.0, max_velocity: !degrees 180.0}
  wrist_2: {min_position: !degrees -360.0, max_position: !degrees 360.0, max_effort: 56.0, max_velocity: !degrees 180.0}
  wrist_3: {min_position: !degrees -360.0, max_position: !degrees 360.0, max_effort: 56.0, max_velocity: !degrees 180.0}
