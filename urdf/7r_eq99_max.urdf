<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [1.1761131582577848, 0.9862486225419174, 0.9877834015987305, 1.1740028521527466, 1.4373297635904823, 0.0016645925464153742, 0.999973129629896], "alpha_deg": [147.37939463290013, -59.89979230667335, 59.93273167571563, -147.33211341204859, -95.25434246405163, -144.3720323051589, 0.0], "d": [0.0, 3.7468113816146755, -2.5437038086380688, 3.740852601507076, 1.734425763132915, 3.6081007910276726, 2.785639913236202], "theta_deg": [0.0, -125.75892302211295, 179.9471337149098, 125.90925478687407, 43.710664977114234, 139.81203929356028, 63.581286001778295]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"R_max": 11.745577025662534, "columns": [3, 5, 2, 4, 7, 1, 6], "convention": "away", "jacobian": "eq99", "method": "column-order sweep (all 7! orders, max reach) + dh_from_jacobian", "reference": "eq 99, Section 7.4.1 max reach", "residual": 0.00012357985353061518, "sweep": {"candidates": 6, "choice": "max", "cloud": 2048, "n_designs": 5040, "printed_columns": [3, 5, 2, 4, 7, 1, 6], "printed_columns_R_max": 11.745577025662534, "seed": 20260101, "tie_tolerance": 1e-06, "ties": [{"R_max": 11.745577025662534, "order": [3, 5, 2, 4, 7, 1, 6]}]}}} -->
<robot name="7r_eq99_max">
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
      <origin xyz="0 0 -0.1293596787231434" rpy="0 0 0"/>
      <geometry><box size="0.5174387148925736 0.5174387148925736 0.08623978581542893"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.1293596787231434" rpy="0 0 0"/>
      <geometry><box size="0.5174387148925736 0.5174387148925736 0.08623978581542893"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.5880565791288924 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.1761131582577848"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.5880565791288924 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.1761131582577848"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 1.8734056908073378" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="3.7468113816146755"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.4931243112709587 0 3.7468113816146755" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.9862486225419174"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 1.8734056908073378" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="3.7468113816146755"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.4931243112709587 0 3.7468113816146755" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.9862486225419174"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 -1.2718519043190344" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="2.5437038086380688"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.49389170079936523 0 -2.5437038086380688" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.9877834015987305"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 -1.2718519043190344" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="2.5437038086380688"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.49389170079936523 0 -2.5437038086380688" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.9877834015987305"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 1.870426300753538" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="3.740852601507076"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.5870014260763733 0 3.740852601507076" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.1740028521527466"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 1.870426300753538" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="3.740852601507076"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.5870014260763733 0 3.740852601507076" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.1740028521527466"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_5_offset">
      <origin xyz="0 0 0.8672128815664575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.734425763132915"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_5_normal">
      <origin xyz="0.7186648817952411 0 1.734425763132915" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.4373297635904823"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_5_offset">
      <origin xyz="0 0 0.8672128815664575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.734425763132915"/></geometry>
    </collision>
    <collision name="link_5_normal">
      <origin xyz="0.7186648817952411 0 1.734425763132915" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="1.4373297635904823"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_6_offset">
      <origin xyz="0 0 1.8040503955138363" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="3.6081007910276726"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_6_normal">
      <origin xyz="0.0008322962732076871 0 3.6081007910276726" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.0016645925464153742"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_6_offset">
      <origin xyz="0 0 1.8040503955138363" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="3.6081007910276726"/></geometry>
    </collision>
    <collision name="link_6_normal">
      <origin xyz="0.0008322962732076871 0 3.6081007910276726" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.0016645925464153742"/></geometry>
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
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_7_offset">
      <origin xyz="0 0 1.392819956618101" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="2.785639913236202"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_7_normal">
      <origin xyz="0.499986564814948 0 2.785639913236202" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.999973129629896"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08623978581542893" length="0.34495914326171573"/></geometry>
    </collision>
    <collision name="link_7_offset">
      <origin xyz="0 0 1.392819956618101" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="2.785639913236202"/></geometry>
    </collision>
    <collision name="link_7_normal">
      <origin xyz="0.499986564814948 0 2.785639913236202" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05174387148925736" length="0.999973129629896"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.10348774297851472"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.10348774297851472"/></geometry>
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
    <origin xyz="1.1761131582577848 0 0" rpy="2.5722556859401666 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.9862486225419174 0 3.7468113816146755" rpy="-1.045448597012219 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.9877834015987305 0 -2.5437038086380688" rpy="1.0460234974555362 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="1.1740028521527466 0 3.740852601507076" rpy="-2.571430472961945 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="1.4373297635904823 0 1.734425763132915" rpy="-1.6625019028199493 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.0016645925464153742 0 3.6081007910276726" rpy="-2.5197673115206416 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="0.999973129629896 0 2.785639913236202" rpy="0 0 0"/>
  </joint>
</robot>
