<?xml version="1.0"?>
<!-- A vertical 2R arm under gravity: both joints turn about y, the arm moves in the x-z
     plane. Full inertia tensors and centres of mass off the link axes. Test model. -->
<robot name="vertical_2r">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0.35 0.02 -0.03" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.012" ixy="0.0015" ixz="-0.002" iyy="0.21" iyz="0.001" izz="0.205"/>
    </inertial>
  </link>
  <link name="fore">
    <inertial>
      <origin xyz="0.3 -0.015 0.025" rpy="0.1 0 0.2"/>
      <mass value="1.7"/>
      <inertia ixx="0.006" ixy="-0.0008" ixz="0.0011" iyy="0.09" iyz="-0.0005" izz="0.088"/>
    </inertial>
  </link>
  <link name="hand"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.45" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="wrist_mount" type="fixed">
    <parent link="fore"/>
    <child link="hand"/>
    <origin xyz="0.7 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>
