<?xml version="1.0"?>
<!-- A planar 3R arm with unit links and primitive visual geometry (viewer tests). -->
<robot name="planar3r_test">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.3 0.3 0.1"/></geometry><material name="grey"/></visual>
  </link>
  <link name="link1">
    <visual><origin xyz="0.5 0 0"/><geometry><box size="1.0 0.08 0.08"/></geometry><material name="grey"/></visual>
  </link>
  <link name="link2">
    <visual><origin xyz="0.5 0 0"/><geometry><box size="1.0 0.08 0.08"/></geometry><material name="grey"/></visual>
  </link>
  <link name="link3">
    <visual><origin xyz="0.5 0 0"/><geometry><box size="1.0 0.08 0.08"/></geometry><material name="grey"/></visual>
  </link>
  <link name="tool"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/><child link="tool"/><origin xyz="1 0 0"/>
  </joint>
</robot>
