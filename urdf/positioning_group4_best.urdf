<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [1.4142135623730951, 1.4142135623730956, 1.4142135623730954, 0.8660254037844389], "alpha_deg": [0.0, 89.99999999999999, 0.0, 0.0], "d": [0.0, -0.5000000000000003, 2.845815964904929e-17, 0.4999999999999998], "theta_deg": [0.0, 180.0, 180.0, -144.73561031724537]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"beta_deg": [90.0, 90.0, 240.0, 240.0], "convention": "away", "method": "positioning_design: J(beta) of eqs 46, 52, 66, 73, 74 -> dh_from_jacobian", "reference": "Table 7, group 4", "residual": 2.220850037996563e-16}} -->
<robot name="positioning_group4_best">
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
      <origin xyz="0 0 -0.10261075347708903" rpy="0 0 0"/>
      <geometry><box size="0.41044301390835614 0.41044301390835614 0.06840716898472603"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.10261075347708903" rpy="0 0 0"/>
      <geometry><box size="0.41044301390835614 0.41044301390835614 0.06840716898472603"/></geometry>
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
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.7071067811865476 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="1.4142135623730951"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.7071067811865476 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="1.4142135623730951"/></geometry>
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
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 -0.25000000000000017" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="0.5000000000000003"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7071067811865478 0 -0.5000000000000003" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="1.4142135623730956"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 -0.25000000000000017" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="0.5000000000000003"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7071067811865478 0 -0.5000000000000003" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="1.4142135623730956"/></geometry>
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
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.7071067811865477 0 2.845815964904929e-17" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="1.4142135623730954"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.7071067811865477 0 2.845815964904929e-17" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="1.4142135623730954"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 0.2499999999999999" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="0.4999999999999998"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.43301270189221946 0 0.4999999999999998" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="0.8660254037844389"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06840716898472603" length="0.2736286759389041"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 0.2499999999999999" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="0.4999999999999998"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.43301270189221946 0 0.4999999999999998" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04104430139083561" length="0.8660254037844389"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08208860278167122"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08208860278167122"/></geometry>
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
    <origin xyz="1.4142135623730951 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1.4142135623730956 0 -0.5000000000000003" rpy="1.5707963267948963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="1.4142135623730954 0 2.845815964904929e-17" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_4"/>
    <child link="tool"/>
    <origin xyz="0.8660254037844389 0 0.4999999999999998" rpy="0 0 0"/>
  </joint>
</robot>
