<?xml version="1.0"?>
<package format="3">
  <name>ur_style_description</name>
  <version>0.1.0</version>
  <description>
    A UR-style arm description written for hatch-kinmodels (not Universal Robots' own files):
    laid out like ur_description, one xacro macro, per-type YAML configuration chosen by the
    ur_type argument, loaded with xacro.load_yaml (angles as !degrees). Kinematics are the
    standard DH parameters Universal Robots publishes for the UR5e and UR10e; masses and
    centres of mass are the published ones, inertias are solid-cylinder estimates.
  </description>
  <maintainer email="noreply@example.com">hatch-kinmodels developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>xacro</exec_depend>
</package>
