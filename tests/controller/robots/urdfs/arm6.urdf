<?xml version="1.0"?>
<!-- A 6-joint arm (shoulder, elbow, a three-joint wrist); the tests lock the wrist. Test
     model with UR-like offsets. -->
<robot name="arm6">
  <link name="base"/>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0.01 -0.02"/>
      <mass value="3.7"/>
      <inertia ixx="0.0103" ixy="0.0002" ixz="0.0001" iyy="0.0102" iyz="0.0003" izz="0.0067"/>
    </inertial>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="-0.2125 0 0.138"/>
      <mass value="8.4"/>
      <inertia ixx="0.0151" ixy="0.001" ixz="-0.002" iyy="0.133" iyz="0.0004" izz="0.133"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="-0.1961 0 0.007"/>
      <mass value="2.33"/>
      <inertia ixx="0.0041" ixy="0.0002" ixz="0.0005" iyy="0.0311" iyz="0.0001" izz="0.0311"/>
    </inertial>
  </link>
  <link name="wrist1">
    <inertial>
      <origin xyz="0 0.012 -0.01"/>
      <mass value="1.22"/>
      <inertia ixx="0.0025" ixy="0.0001" ixz="0" iyy="0.0025" iyz="0.0002" izz="0.0021"/>
    </inertial>
  </link>
  <link name="wrist2">
    <inertial>
      <origin xyz="0 -0.01 0.011"/>
      <mass value="1.22"/>
      <inertia ixx="0.0025" ixy="0" ixz="0.0001" iyy="0.0025" iyz="0" izz="0.0021"/>
    </inertial>
  </link>
  <link name="wrist3">
    <inertial>
      <origin xyz="0 0 -0.02"/>
      <mass value="0.35"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="tool0"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.1625"/><axis xyz="0 0 1"/>
    <limit lower="-6" upper="6" effort="150" velocity="3"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm"/>
    <origin xyz="0 0.138 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/>
    <limit lower="-6" upper="6" effort="150" velocity="3"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 -0.131 0.425"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="150" velocity="3"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="forearm"/><child link="wrist1"/>
    <origin xyz="0 0 0.3922" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/>
    <limit lower="-6" upper="6" effort="28" velocity="3"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="wrist1"/><child link="wrist2"/>
    <origin xyz="0 0.127 0"/><axis xyz="0 0 1"/>
    <limit lower="-6" upper="6" effort="28" velocity="3"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="wrist2"/><child link="wrist3"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-6" upper="6" effort="28" velocity="3"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="wrist3"/><child link="tool0"/>
    <origin xyz="0 0.1 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
</robot>
