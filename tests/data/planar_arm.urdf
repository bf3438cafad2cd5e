<?xml version="1.0"?>
<!-- Tiny URDF robot (planar base + 4-DOF arm) proving that another robot works with a new YAML only. -->
<robot name="planar_arm">
  <link name="world_link"/>
  <link name="base_x_link"><inertial><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="base_y_link"><inertial><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.2"/><mass value="30"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="col_base"><origin xyz="0 0 0.2"/><geometry><box size="0.5 0.5 0.3"/></geometry></collision>
  </link>
  <link name="link1">
    <inertial><origin xyz="0 0 0.15"/><mass value="3"/><inertia ixx="0.03" iyy="0.03" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="col_link1"><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision>
  </link>
  <link name="link2">
    <inertial><origin xyz="0 0 0.15"/><mass value="2"/><inertia ixx="0.02" iyy="0.02" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="col_link2"><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <link name="link3">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.5"/><inertia ixx="0.01" iyy="0.01" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="link4">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.8"/><inertia ixx="0.005" iyy="0.005" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="col_hand"><origin xyz="0 0 0.08"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="base_x" type="prismatic"><parent link="world_link"/><child link="base_x_link"/><axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="100" velocity="1"/></joint>
  <joint name="base_y" type="prismatic"><parent link="base_x_link"/><child link="base_y_link"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="100" velocity="1"/></joint>
  <joint name="base_yaw" type="revolute"><parent link="base_y_link"/><child link="base_link"/><axis xyz="0 0 1"/><limit lower="-6.28" upper="6.28" effort="100" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="100" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2.0" upper="2.0" effort="100" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="100" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/><limit lower="-2.5" upper="2.5" effort="100" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="link4"/><child link="tool"/><origin xyz="0 0 0.15"/></joint>
</robot>
