<mujoco model="quadruped">
  <!-- A 12-joint quadruped written for the hatch-kinmodels example (proportions of a
       small research quadruped; masses, centres of mass and inertias simplified). The
       trunk carries a free joint: built with floating = true, it is the floating base. -->
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="trunk" pos="0 0 0.3">
      <freejoint name="root"/>
      <inertial pos="0.01 0.0 0.005" mass="6.0" diaginertia="0.02 0.06 0.07"/>
      <body name="fl_hip" pos="0.19 0.05 0">
        <inertial pos="0 0.01 0" mass="0.7" diaginertia="0.0005 0.0007 0.0005"/>
        <joint name="fl_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <body name="fl_thigh" pos="0 0.08 0">
          <inertial pos="0 0 -0.03" mass="1.0" diaginertia="0.005 0.005 0.001"/>
          <joint name="fl_hip_pitch" axis="0 1 0" range="-1.0 3.0"/>
          <body name="fl_shank" pos="0 0 -0.21">
            <inertial pos="0 0 -0.1" mass="0.15" diaginertia="0.002 0.002 0.0001"/>
            <joint name="fl_knee" axis="0 1 0" range="-2.7 -0.9"/>
            <body name="fl_foot" pos="0 0 -0.21">
              <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
            </body>
          </body>
        </body>
      </body>
      <body name="fr_hip" pos="0.19 -0.05 0">
        <inertial pos="0 -0.01 0" mass="0.7" diaginertia="0.0005 0.0007 0.0005"/>
        <joint name="fr_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <body name="fr_thigh" pos="0 -0.08 0">
          <inertial pos="0 0 -0.03" mass="1.0" diaginertia="0.005 0.005 0.001"/>
          <joint name="fr_hip_pitch" axis="0 1 0" range="-1.0 3.0"/>
          <body name="fr_shank" pos="0 0 -0.21">
            <inertial pos="0 0 -0.1" mass="0.15" diaginertia="0.002 0.002 0.0001"/>
            <joint name="fr_knee" axis="0 1 0" range="-2.7 -0.9"/>
            <body name="fr_foot" pos="0 0 -0.21">
              <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
            </body>
          </body>
        </body>
      </body>
      <body name="hl_hip" pos="-0.19 0.05 0">
        <inertial pos="0 0.01 0" mass="0.7" diaginertia="0.0005 0.0007 0.0005"/>
        <joint name="hl_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <body name="hl_thigh" pos="0 0.08 0">
          <inertial pos="0 0 -0.03" mass="1.0" diaginertia="0.005 0.005 0.001"/>
          <joint name="hl_hip_pitch" axis="0 1 0" range="-1.0 3.0"/>
          <body name="hl_shank" pos="0 0 -0.21">
            <inertial pos="0 0 -0.1" mass="0.15" diaginertia="0.002 0.002 0.0001"/>
            <joint name="hl_knee" axis="0 1 0" range="-2.7 -0.9"/>
            <body name="hl_foot" pos="0 0 -0.21">
              <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
            </body>
          </body>
        </body>
      </body>
      <body name="hr_hip" pos="-0.19 -0.05 0">
        <inertial pos="0 -0.01 0" mass="0.7" diaginertia="0.0005 0.0007 0.0005"/>
        <joint name="hr_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <body name="hr_thigh" pos="0 -0.08 0">
          <inertial pos="0 0 -0.03" mass="1.0" diaginertia="0.005 0.005 0.001"/>
          <joint name="hr_hip_pitch" axis="0 1 0" range="-1.0 3.0"/>
          <body name="hr_shank" pos="0 0 -0.21">
            <inertial pos="0 0 -0.1" mass="0.15" diaginertia="0.002 0.002 0.0001"/>
            <joint name="hr_knee" axis="0 1 0" range="-2.7 -0.9"/>
            <body name="hr_foot" pos="0 0 -0.21">
              <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
