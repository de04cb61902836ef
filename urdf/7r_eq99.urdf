<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [0.554235468685593, 1.4435747245932928, 1.2898007359459442, 0.0004909838515140488, 1.4538358871161103, 0.2883441198379738, 1.0000484030720251], "alpha_deg": [-107.80147161818394, -134.022860555081, -81.64130716076478, -119.83250293147923, -108.09055623897706, -58.830556578077115, 0.0], "d": [0.0, -0.07771671888620374, 2.228759345074918, 0.38223172143470296, 1.3380971749241954, 2.6599547509096517, -1.6840438411369116], "theta_deg": [0.0, 116.4503960021287, -147.80576109716333, -26.222144895981604, 79.51461447473157, -112.04031154732733, 84.81197155308487]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"columns": [1, 2, 3, 4, 5, 6, 7], "convention": "away", "jacobian": "eq99", "method": "dh_from_jacobian (Chapter 3)", "reference": "eq 99, Section 7.4.1", "residual": 0.00012357985353061518}} -->
<robot name="7r_eq99">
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
      <origin xyz="0 0 -0.11608206623513498" rpy="0 0 0"/>
      <geometry><box size="0.4643282649405399 0.4643282649405399 0.07738804415675665"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.11608206623513498" rpy="0 0 0"/>
      <geometry><box size="0.4643282649405399 0.4643282649405399 0.07738804415675665"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.2771177343427965 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.554235468685593"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.2771177343427965 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.554235468685593"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 -0.03885835944310187" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.07771671888620374"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7217873622966464 0 -0.07771671888620374" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.4435747245932928"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 -0.03885835944310187" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.07771671888620374"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7217873622966464 0 -0.07771671888620374" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.4435747245932928"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 1.114379672537459" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="2.228759345074918"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.6449003679729721 0 2.228759345074918" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.2898007359459442"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 1.114379672537459" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="2.228759345074918"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.6449003679729721 0 2.228759345074918" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.2898007359459442"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 0.19111586071735148" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.38223172143470296"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.0002454919257570244 0 0.38223172143470296" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.0004909838515140488"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 0.19111586071735148" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.38223172143470296"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.0002454919257570244 0 0.38223172143470296" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.0004909838515140488"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_5_offset">
      <origin xyz="0 0 0.6690485874620977" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.3380971749241954"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_5_normal">
      <origin xyz="0.7269179435580552 0 1.3380971749241954" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.4538358871161103"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_5_offset">
      <origin xyz="0 0 0.6690485874620977" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.3380971749241954"/></geometry>
    </collision>
    <collision name="link_5_normal">
      <origin xyz="0.7269179435580552 0 1.3380971749241954" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.4538358871161103"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_6_offset">
      <origin xyz="0 0 1.3299773754548259" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="2.6599547509096517"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_6_normal">
      <origin xyz="0.1441720599189869 0 2.6599547509096517" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.2883441198379738"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_6_offset">
      <origin xyz="0 0 1.3299773754548259" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="2.6599547509096517"/></geometry>
    </collision>
    <collision name="link_6_normal">
      <origin xyz="0.1441720599189869 0 2.6599547509096517" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="0.2883441198379738"/></geometry>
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
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_7_offset">
      <origin xyz="0 0 -0.8420219205684558" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.6840438411369116"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_7_normal">
      <origin xyz="0.5000242015360126 0 -1.6840438411369116" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.0000484030720251"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07738804415675665" length="0.3095521766270266"/></geometry>
    </collision>
    <collision name="link_7_offset">
      <origin xyz="0 0 -0.8420219205684558" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.6840438411369116"/></geometry>
    </collision>
    <collision name="link_7_normal">
      <origin xyz="0.5000242015360126 0 -1.6840438411369116" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04643282649405399" length="1.0000484030720251"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09286565298810798"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09286565298810798"/></geometry>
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
    <origin xyz="0.554235468685593 0 0" rpy="-1.881490618232529 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1.4435747245932928 0 -0.07771671888620374" rpy="-2.3391401896273987 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="1.2898007359459442 0 2.228759345074918" rpy="-1.4249096155873688 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.0004909838515140488 0 0.38223172143470296" rpy="-2.0914717270600693 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="1.4538358871161103 0 1.3380971749241954" rpy="-1.8865360966822484 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.2883441198379738 0 2.6599547509096517" rpy="-1.026786913068254 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="1.0000484030720251 0 -1.6840438411369116" rpy="0 0 0"/>
  </joint>
</robot>
