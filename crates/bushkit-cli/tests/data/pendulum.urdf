<?xml version="1.0"?>
<!--
  A pendulum for the `simulate` tests: a 1 kg link on a revolute joint about y at the origin of
  `world`, its centre of mass 0.5 m away along +x, so that it starts horizontal, at rest, and
  swings down under gravity (0, 0, -9.81) m/s² (bushkit's default for URDF). The inertia about
  the centre of mass is 1e-6 kg·m² on every axis (almost a point mass). Round numbers, not from a
  source.
-->
<robot name="pendulum">
  <link name="world"/>
  <link name="bob">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <joint name="pivot" type="continuous">
    <parent link="world"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
