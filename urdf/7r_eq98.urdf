<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [0.16550143138855852, 1.4192043739857603, 1.4191543733141558, 0.5640387308932356, 1.3230412457124752, 1.2684342105758162, 0.9999796147704392], "alpha_deg": [-98.4469278671161, -114.22583318539088, -66.40834456884963, 49.52406733324429, -91.56705123828475, -93.3948608180278, 0.0], "d": [0.0, 1.6661325728413123, -0.6866600783687505, -1.769594715654529, 2.4210186075205726, -0.38279451007599913, 0.9532396764181291], "theta_deg": [0.0, 62.182716232503736, 125.94339278670924, -27.844595101675907, -172.3092441245496, 88.41356370952667, 152.42460621238754]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"columns": [1, 2, 3, 4, 5, 6, 7], "convention": "away", "jacobian": "eq98", "method": "dh_from_jacobian (Chapter 3)", "reference": "eq 98, Table 11", "residual": 9.41472375247429e-05}} -->
<robot name="7r_eq98">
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
      <origin xyz="0 0 -0.11415907895182345" rpy="0 0 0"/>
      <geometry><box size="0.4566363158072938 0.4566363158072938 0.07610605263454896"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.11415907895182345" rpy="0 0 0"/>
      <geometry><box size="0.4566363158072938 0.4566363158072938 0.07610605263454896"/></geometry>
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
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.08275071569427926 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.16550143138855852"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.08275071569427926 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.16550143138855852"/></geometry>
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
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 0.8330662864206562" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.6661325728413123"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7096021869928801 0 1.6661325728413123" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.4192043739857603"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 0.8330662864206562" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.6661325728413123"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7096021869928801 0 1.6661325728413123" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.4192043739857603"/></geometry>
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
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 -0.34333003918437527" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.6866600783687505"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.7095771866570779 0 -0.6866600783687505" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.4191543733141558"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 -0.34333003918437527" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.6866600783687505"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.7095771866570779 0 -0.6866600783687505" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.4191543733141558"/></geometry>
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
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 -0.8847973578272645" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.769594715654529"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.2820193654466178 0 -1.769594715654529" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.5640387308932356"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 -0.8847973578272645" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.769594715654529"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.2820193654466178 0 -1.769594715654529" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.5640387308932356"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_5_offset">
      <origin xyz="0 0 1.2105093037602863" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="2.4210186075205726"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_5_normal">
      <origin xyz="0.6615206228562376 0 2.4210186075205726" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.3230412457124752"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_5_offset">
      <origin xyz="0 0 1.2105093037602863" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="2.4210186075205726"/></geometry>
    </collision>
    <collision name="link_5_normal">
      <origin xyz="0.6615206228562376 0 2.4210186075205726" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.3230412457124752"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_6_offset">
      <origin xyz="0 0 -0.19139725503799956" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.38279451007599913"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_6_normal">
      <origin xyz="0.6342171052879081 0 -0.38279451007599913" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.2684342105758162"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_6_offset">
      <origin xyz="0 0 -0.19139725503799956" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.38279451007599913"/></geometry>
    </collision>
    <collision name="link_6_normal">
      <origin xyz="0.6342171052879081 0 -0.38279451007599913" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="1.2684342105758162"/></geometry>
    </collision>
  </link>
  <link name="link_7">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_7_offset">
      <origin xyz="0 0 0.47661983820906456" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.9532396764181291"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_7_normal">
      <origin xyz="0.4999898073852196 0 0.9532396764181291" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.9999796147704392"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07610605263454896" length="0.30442421053819585"/></geometry>
    </collision>
    <collision name="link_7_offset">
      <origin xyz="0 0 0.47661983820906456" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.9532396764181291"/></geometry>
    </collision>
    <collision name="link_7_normal">
      <origin xyz="0.4999898073852196 0 0.9532396764181291" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04566363158072938" length="0.9999796147704392"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09132726316145875"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09132726316145875"/></geometry>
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
    <origin xyz="0.16550143138855852 0 0" rpy="-1.7182230297545347 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1.4192043739857603 0 1.6661325728413123" rpy="-1.9936168799188734 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="1.4191543733141558 0 -0.6866600783687505" rpy="-1.1590442635253202 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.5640387308932356 0 -1.769594715654529" rpy="0.8643580339444806 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="1.3230412457124752 0 2.4210186075205726" rpy="-1.5981465304504197 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="1.2684342105758162 0 -0.38279451007599913" rpy="-1.6300478257164297 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="0.9999796147704392 0 0.9532396764181291" rpy="0 0 0"/>
  </joint>
</robot>
