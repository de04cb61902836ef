<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [0.816496580927726, 1.4142135623730951, 0.816496580927726], "alpha_deg": [0.0, 0.0, 0.0], "d": [0.0, 0.0, 0.0], "theta_deg": [150.0, -150.0, 150.0]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"columns": [1, -2, -3], "jacobian": "eq32", "label": "J1(-2)(-3)", "method": "planar.planar_designs (eqs 12-17)", "reference": "Table 2"}} -->
<robot name="planar3r_3">
  <material name="ftd_base">
    <color rgba="0.35 0.35 0.38 1"/>
  </material>
  <material name="ftd_joint">
    <color rgba="0.90 0.45 0.10 1"/>
  </material>
  <material name="ftd_link">
    <color rgba="0.20 0.45 0.80 1"/>
  </material>
  <material name="ftd_offset">
    <color rgba="0.30 0.65 0.35 1"/>
  </material>
  <material name="ftd_tool">
    <color rgba="0.85 0.15 0.15 1"/>
  </material>
  <link name="base_link">
    <visual name="base_link_base">
      <origin xyz="0 0 -0.07348469228349533" rpy="0 0 0"/>
      <geometry><box size="0.2939387691339813 0.2939387691339813 0.04898979485566356"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.07348469228349533" rpy="0 0 0"/>
      <geometry><box size="0.2939387691339813 0.2939387691339813 0.04898979485566356"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04898979485566356" length="0.19595917942265423"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.408248290463863 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029393876913398134" length="0.816496580927726"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04898979485566356" length="0.19595917942265423"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.408248290463863 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029393876913398134" length="0.816496580927726"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04898979485566356" length="0.19595917942265423"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7071067811865476 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029393876913398134" length="1.4142135623730951"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04898979485566356" length="0.19595917942265423"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7071067811865476 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029393876913398134" length="1.4142135623730951"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04898979485566356" length="0.19595917942265423"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.408248290463863 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029393876913398134" length="0.816496580927726"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04898979485566356" length="0.19595917942265423"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.408248290463863 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029393876913398134" length="0.816496580927726"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05878775382679627"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05878775382679627"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.816496580927726 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1.4142135623730951 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_3"/>
    <child link="tool"/>
    <origin xyz="0.816496580927726 0 0" rpy="0 0 0"/>
  </joint>
</robot>
