<?xml version="1.0"?>
<!-- Helpers of ur_macro.xacro. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- A solid cylinder along z of DH frame i, its centre of mass `com` given in DH frame
       i, written in the link frame: DH frame i is the link frame moved by Tx(a) Rx(alpha). -->
  <xacro:macro name="cylinder_inertial" params="mass com radius length a alpha">
    <inertial>
      <origin xyz="${a + com[0]} ${cos(alpha) * com[1] - sin(alpha) * com[2]} ${sin(alpha) * com[1] + cos(alpha) * com[2]}"
          rpy="${alpha} 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${mass * (3 * radius**2 + length**2) / 12}" ixy="0" ixz="0"
          iyy="${mass * (3 * radius**2 + length**2) / 12}" iyz="0"
          izz="${mass * radius**2 / 2}"/>
    </inertial>
  </xacro:macro>

  <xacro:macro name="ur_link" params="name row body">
    <link name="${name}">
      <xacro:cylinder_inertial mass="${body['mass']}" com="${body['com']}"
          radius="${body['radius']}" length="${body['length']}" a="${row['a']}"
          alpha="${row['alpha']}"/>
    </link>
  </xacro:macro>

  <xacro:macro name="ur_joint" params="name parent child a alpha d limit">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${a} ${-sin(alpha) * d} ${cos(alpha) * d}" rpy="${alpha} 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="${limit['min_position']}" upper="${limit['max_position']}"
          effort="${limit['max_effort']}" velocity="${limit['max_velocity']}"/>
    </joint>
  </xacro:macro>
</robot>
