<?xml version="1.0"?>
<!-- A spatial 3R elbow arm: a continuous base yaw, shoulder and elbow pitch; the shoulder
     and the elbow are offset sideways. Test model. -->
<robot name="elbow_3r">
  <link name="base"/>
  <link name="turret">
    <inertial>
      <origin xyz="0.01 -0.02 0.12" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" ixy="0.001" ixz="0.002" iyy="0.06" iyz="-0.001" izz="0.04"/>
    </inertial>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0.3 0.01 0.02" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.01" ixy="0.002" ixz="0.001" iyy="0.16" iyz="0.0005" izz="0.15"/>
    </inertial>
  </link>
  <link name="fore">
    <inertial>
      <origin xyz="0.25 0 -0.01" rpy="0 0.2 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0003" iyy="0.06" iyz="0" izz="0.058"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="yaw" type="continuous">
    <parent link="base"/>
    <child link="turret"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="turret"/>
    <child link="upper"/>
    <origin xyz="0 0.12 0.25"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.65 -0.1 0.04"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="fore"/>
    <child link="tool"/>
    <origin xyz="0.55 0 0"/>
  </joint>
</robot>
