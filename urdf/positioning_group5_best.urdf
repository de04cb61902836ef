<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [1.4142135623730951, 1.4142135623730956, 0.8164965809277258, 0.8660254037844387], "alpha_deg": [0.0, 89.99999999999999, 89.99999999999997, 0.0], "d": [0.0, -0.5000000000000003, 1.366025403784439, -0.2886751345948135], "theta_deg": [0.0, 180.0, 125.26438968275465, -89.99999999999997]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"beta_deg": [90.0, 90.0, 240.0, 330.0], "convention": "away", "method": "positioning_design: J(beta) of eqs 46, 52, 66, 73, 74 -> dh_from_jacobian", "reference": "Table 7, group 5", "residual": 2.4827148323676164e-16}} -->
<robot name="positioning_group5_best">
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
      <origin xyz="0 0 -0.07794228634059948" rpy="0 0 0"/>
      <geometry><box size="0.3117691453623979 0.3117691453623979 0.05196152422706632"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.07794228634059948" rpy="0 0 0"/>
      <geometry><box size="0.3117691453623979 0.3117691453623979 0.05196152422706632"/></geometry>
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
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.7071067811865476 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="1.4142135623730951"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.7071067811865476 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="1.4142135623730951"/></geometry>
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
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 -0.25000000000000017" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.5000000000000003"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7071067811865478 0 -0.5000000000000003" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="1.4142135623730956"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 -0.25000000000000017" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.5000000000000003"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7071067811865478 0 -0.5000000000000003" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="1.4142135623730956"/></geometry>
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
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 0.6830127018922195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="1.366025403784439"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.4082482904638629 0 1.366025403784439" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.8164965809277258"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 0.6830127018922195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="1.366025403784439"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.4082482904638629 0 1.366025403784439" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.8164965809277258"/></geometry>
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
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 -0.14433756729740674" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.2886751345948135"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.43301270189221935 0 -0.2886751345948135" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.8660254037844387"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05196152422706632" length="0.20784609690826528"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 -0.14433756729740674" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.2886751345948135"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.43301270189221935 0 -0.2886751345948135" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03117691453623979" length="0.8660254037844387"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06235382907247958"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06235382907247958"/></geometry>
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
    <origin xyz="0.8164965809277258 0 1.366025403784439" rpy="1.5707963267948961 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_4"/>
    <child link="tool"/>
    <origin xyz="0.8660254037844387 0 -0.2886751345948135" rpy="0 0 0"/>
  </joint>
</robot>
