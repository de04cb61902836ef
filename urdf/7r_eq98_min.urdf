<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [0.16550143138855852, 1.5727424046941483, 0.49802426217997764, 0.6045177401311053, 1.4191543733141558, 4.2837385893240915e-05, 1.000012309887512], "alpha_deg": [-98.4469278671161, -85.57667679063208, 91.4902415498452, -82.53662757896409, -66.40834456884963, -75.35738917422782, 0.0], "d": [0.0, -0.031245599568880116, -1.0724771266541184, -0.38689127062096657, 0.715014049025314, 0.9047498663342176, -0.0004893138534545874], "theta_deg": [0.0, 65.35211324199271, -147.50841032685514, -48.82930692122335, 109.4336369563423, -10.26109815541035, -179.9813927788174]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"R_max": 6.036122391256368, "columns": [1, 2, 5, 7, 4, 3, 6], "convention": "away", "jacobian": "eq98", "method": "column-order sweep (all 7! orders, max reach) + dh_from_jacobian", "reference": "eq 98, Section 7.4.1 min reach, Table 13", "residual": 9.414723752474288e-05, "sweep": {"candidates": 6, "choice": "min", "cloud": 2048, "n_designs": 5040, "printed_columns": [1, 2, 5, 7, 4, 3, 6], "printed_columns_R_max": 6.036122391256368, "seed": 20260101, "tie_tolerance": 1e-06, "ties": [{"R_max": 6.036122391256368, "order": [1, 2, 5, 7, 4, 3, 6]}, {"R_max": 6.0361227353925315, "order": [1, 2, 5, 7, 4, 6, 3]}]}}} -->
<robot name="7r_eq98_min">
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
      <origin xyz="0 0 -0.054406596611799474" rpy="0 0 0"/>
      <geometry><box size="0.2176263864471979 0.2176263864471979 0.036271064407866316"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.054406596611799474" rpy="0 0 0"/>
      <geometry><box size="0.2176263864471979 0.2176263864471979 0.036271064407866316"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.08275071569427926 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.16550143138855852"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.08275071569427926 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.16550143138855852"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 -0.015622799784440058" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.031245599568880116"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7863712023470741 0 -0.031245599568880116" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.5727424046941483"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 -0.015622799784440058" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.031245599568880116"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7863712023470741 0 -0.031245599568880116" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.5727424046941483"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 -0.5362385633270592" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.0724771266541184"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.24901213108998882 0 -1.0724771266541184" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.49802426217997764"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 -0.5362385633270592" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.0724771266541184"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.24901213108998882 0 -1.0724771266541184" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.49802426217997764"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 -0.19344563531048328" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.38689127062096657"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.30225887006555263 0 -0.38689127062096657" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.6045177401311053"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 -0.19344563531048328" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.38689127062096657"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.30225887006555263 0 -0.38689127062096657" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.6045177401311053"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_5_offset">
      <origin xyz="0 0 0.357507024512657" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.715014049025314"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_5_normal">
      <origin xyz="0.7095771866570779 0 0.715014049025314" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.4191543733141558"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_5_offset">
      <origin xyz="0 0 0.357507024512657" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.715014049025314"/></geometry>
    </collision>
    <collision name="link_5_normal">
      <origin xyz="0.7095771866570779 0 0.715014049025314" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.4191543733141558"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_6_offset">
      <origin xyz="0 0 0.4523749331671088" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.9047498663342176"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_6_normal">
      <origin xyz="2.1418692946620458e-05 0 0.9047498663342176" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="4.2837385893240915e-05"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_6_offset">
      <origin xyz="0 0 0.4523749331671088" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.9047498663342176"/></geometry>
    </collision>
    <collision name="link_6_normal">
      <origin xyz="2.1418692946620458e-05 0 0.9047498663342176" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="4.2837385893240915e-05"/></geometry>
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
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_7_offset">
      <origin xyz="0 0 -0.0002446569267272937" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.0004893138534545874"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_7_normal">
      <origin xyz="0.500006154943756 0 -0.0004893138534545874" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.000012309887512"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.036271064407866316" length="0.14508425763146526"/></geometry>
    </collision>
    <collision name="link_7_offset">
      <origin xyz="0 0 -0.0002446569267272937" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="0.0004893138534545874"/></geometry>
    </collision>
    <collision name="link_7_normal">
      <origin xyz="0.500006154943756 0 -0.0004893138534545874" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02176263864471979" length="1.000012309887512"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04352527728943958"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04352527728943958"/></geometry>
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
    <origin xyz="1.5727424046941483 0 -0.031245599568880116" rpy="-1.4935947729115437 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.49802426217997764 0 -1.0724771266541184" rpy="1.5968059484897184 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.6045177401311053 0 -0.38689127062096657" rpy="-1.4405359047452793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="1.4191543733141558 0 0.715014049025314" rpy="-1.1590442635253202 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="4.2837385893240915e-05 0 0.9047498663342176" rpy="-1.3152345567970063 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="1.000012309887512 0 -0.0004893138534545874" rpy="0 0 0"/>
  </joint>
</robot>
