<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta; prismatic joint_i: T_i = Rz(theta_i) Tz(q_i) Tx(a_i) Rx(alpha_i), value = DH offset q_i = d_i [m], design q = d", "dh": {"a": [0.0, 1.1547005383792517, 0.0, 0.881917103688197], "alpha_deg": [144.73561031724535, 35.264389682754654, 144.73561031724535, 0.0], "d": [0.0, 0.0, 0.0, -0.47140452079103173], "joint_types": ["revolute", "prismatic", "revolute", "prismatic"], "theta_deg": [0.0, 0.0, 180.0, -49.106605350869096]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"columns": [1, 2, 3, 4], "convention": "away", "jacobian": "mixed_positioning_jacobian", "method": "dh_from_jacobian (Chapter 3, prismatic columns)", "reference": "beyond the reference (Section 8.2): eq 91 with unit positional columns, joints 2 and 4 prismatic", "residual": 0.0}} -->
<robot name="mixed_positioning_rprp">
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
      <origin xyz="0 0 -0.07937253933193772" rpy="0 0 0"/>
      <geometry><box size="0.3174901573277509 0.3174901573277509 0.052915026221291815"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.07937253933193772" rpy="0 0 0"/>
      <geometry><box size="0.3174901573277509 0.3174901573277509 0.052915026221291815"/></geometry>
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
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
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
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.5773502691896258 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03174901573277509" length="1.1547005383792517"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.5773502691896258 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03174901573277509" length="1.1547005383792517"/></geometry>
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
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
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
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.2886751345948129 -0.33333333333333337 0" rpy="0 1.5707963267948966 -0.857071947850131"/>
      <geometry><cylinder radius="0.03174901573277509" length="0.881917103688197"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052915026221291815" length="0.21166010488516726"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.2886751345948129 -0.33333333333333337 0" rpy="0 1.5707963267948966 -0.857071947850131"/>
      <geometry><cylinder radius="0.03174901573277509" length="0.881917103688197"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06349803146555018"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06349803146555018"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_2" type="prismatic">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0" rpy="2.5261129449194057 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-5.016044325716961" upper="5.016044325716961" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1.1547005383792517 0 0" rpy="0.6154797086703874 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="prismatic">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0" rpy="2.5261129449194057 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-5.016044325716961" upper="5.016044325716961" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_4"/>
    <child link="tool"/>
    <origin xyz="0.5773502691896258 -0.6666666666666667 0" rpy="0 0 -0.857071947850131"/>
  </joint>
</robot>
