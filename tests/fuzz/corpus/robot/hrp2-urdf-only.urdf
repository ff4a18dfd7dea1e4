<?xml version="1.0"?>
<!--
  HRP-2 (30 DOF) model, written for this project from the numbers of shared/hrp2/FACTS.md
  (sources S1..S4 as that file names them: S1 = Klampt hrp2.rob, BSD-3-Clause numbers;
  S2 = jrl-walkgen HRP2Specificities.xml; S3 = sot-hrp2 robot.py.in; S4 = sot-torque-control base-estimator.cpp).
  Root link BODY (waist). The floating base (S1's 6 virtual BODY_* links) is left out.
  At q = 0 every link frame is parallel to the waist frame (x forward, y left, z up).
  Inertias are about the CoM in the link frame. Joint limits: S1 degrees converted to rad.
  effort = S1 torquemax and velocity = S1 velmax: Klampt simulation settings, not HRP-2 specifications.
  S1 asymmetries are kept as given (gripper origin z -0.08525 right / -0.095 left; LARM_LINK4 CoM x and inertia).
  No visual or collision geometry.
-->
<robot name="hrp2">
  <link name="BODY">
    <inertial>
      <origin xyz="-0.01435142 0.00000012 0.2200769" rpy="0 0 0"/>
      <mass value="15.02949"/>
      <inertia ixx="0.16102617" ixy="-0.00000026" ixz="0.00070696" iyy="0.09528" iyz="-0.00000019" izz="0.19191383"/>
    </inertial>
  </link>
  <joint name="RLEG_JOINT0" type="revolute">
    <!-- R hip yaw -->
    <parent link="BODY"/>
    <child link="RLEG_LINK0"/>
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398163" upper="0.523598776" effort="100" velocity="3.0"/>
  </joint>
  <link name="RLEG_LINK0">
    <inertial>
      <origin xyz="-0.01037928 0.00484329 0.06490147" rpy="0 0 0"/>
      <mass value="1.16852"/>
      <inertia ixx="0.00285998" ixy="-0.00001434" ixz="-0.00055582" iyy="0.00352974" iyz="0.00000884" izz="0.00145427"/>
    </inertial>
  </link>
  <joint name="RLEG_JOINT1" type="revolute">
    <!-- R hip roll -->
    <parent link="RLEG_LINK0"/>
    <child link="RLEG_LINK1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.610865238" upper="0.349065850" effort="100" velocity="3.0"/>
  </joint>
  <link name="RLEG_LINK1">
    <inertial>
      <origin xyz="-0.00039826 -0.02612872 -0.00292156" rpy="0 0 0"/>
      <mass value="0.80553"/>
      <inertia ixx="0.00126683" ixy="0.00001211" ixz="0.00000164" iyy="0.00050656" iyz="0.00006938" izz="0.00132021"/>
    </inertial>
  </link>
  <joint name="RLEG_JOINT2" type="revolute">
    <!-- R hip pitch -->
    <parent link="RLEG_LINK1"/>
    <child link="RLEG_LINK2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.181661565" upper="0.733038286" effort="100" velocity="3.0"/>
  </joint>
  <link name="RLEG_LINK2">
    <inertial>
      <origin xyz="0.00345946 -0.07794217 -0.151684" rpy="0 0 0"/>
      <mass value="2.07632"/>
      <inertia ixx="0.02619757" ixy="-0.00003954" ixz="0.00057351" iyy="0.0249235" iyz="0.00067007" izz="0.00376439"/>
    </inertial>
  </link>
  <joint name="RLEG_JOINT3" type="revolute">
    <!-- R knee pitch -->
    <parent link="RLEG_LINK2"/>
    <child link="RLEG_LINK3"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.034906585" upper="2.617993878" effort="100" velocity="3.0"/>
  </joint>
  <link name="RLEG_LINK3">
    <inertial>
      <origin xyz="0.01798781 -0.05791638 -0.13839018" rpy="0 0 0"/>
      <mass value="1.74762"/>
      <inertia ixx="0.02232685" ixy="-0.00009393" ixz="-0.00224776" iyy="0.02250598" iyz="-0.00074527" izz="0.00455443"/>
    </inertial>
  </link>
  <joint name="RLEG_JOINT4" type="revolute">
    <!-- R ankle pitch -->
    <parent link="RLEG_LINK3"/>
    <child link="RLEG_LINK4"/>
    <origin xyz="0 -0.035 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.308996939" upper="0.733038286" effort="100" velocity="3.0"/>
  </joint>
  <link name="RLEG_LINK4">
    <inertial>
      <origin xyz="0.00827083 -0.00133301 -0.002418" rpy="0 0 0"/>
      <mass value="0.65375"/>
      <inertia ixx="0.00027773" ixy="-0.00000526" ixz="0.00001354" iyy="0.00078966" iyz="-0.00000359" izz="0.00086039"/>
    </inertial>
  </link>
  <joint name="RLEG_JOINT5" type="revolute">
    <!-- R ankle roll -->
    <parent link="RLEG_LINK4"/>
    <child link="RLEG_LINK5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349065850" upper="0.610865238" effort="100" velocity="3.0"/>
  </joint>
  <link name="RLEG_LINK5">
    <inertial>
      <origin xyz="-0.00066419 -0.00468922 -0.0653813" rpy="0 0 0"/>
      <mass value="1.63877"/>
      <inertia ixx="0.00400076" ixy="0.00009983" ixz="0.00079295" iyy="0.00687611" iyz="-0.00018541" izz="0.00711516"/>
    </inertial>
  </link>
  <joint name="LLEG_JOINT0" type="revolute">
    <!-- L hip yaw -->
    <parent link="BODY"/>
    <child link="LLEG_LINK0"/>
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598776" upper="0.785398163" effort="100" velocity="3.0"/>
  </joint>
  <link name="LLEG_LINK0">
    <inertial>
      <origin xyz="-0.01037928 -0.00484329 0.06490147" rpy="0 0 0"/>
      <mass value="1.16852"/>
      <inertia ixx="0.00285998" ixy="0.00001434" ixz="-0.00055582" iyy="0.00352974" iyz="-0.00000884" izz="0.00145427"/>
    </inertial>
  </link>
  <joint name="LLEG_JOINT1" type="revolute">
    <!-- L hip roll -->
    <parent link="LLEG_LINK0"/>
    <child link="LLEG_LINK1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349065850" upper="0.610865238" effort="100" velocity="3.0"/>
  </joint>
  <link name="LLEG_LINK1">
    <inertial>
      <origin xyz="-0.00039826 0.02612872 -0.00292156" rpy="0 0 0"/>
      <mass value="0.80553"/>
      <inertia ixx="0.00126683" ixy="-0.00001211" ixz="0.00000164" iyy="0.00050656" iyz="-0.00006938" izz="0.00132021"/>
    </inertial>
  </link>
  <joint name="LLEG_JOINT2" type="revolute">
    <!-- L hip pitch -->
    <parent link="LLEG_LINK1"/>
    <child link="LLEG_LINK2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.181661565" upper="0.733038286" effort="100" velocity="3.0"/>
  </joint>
  <link name="LLEG_LINK2">
    <inertial>
      <origin xyz="0.00345946 0.07794217 -0.151684" rpy="0 0 0"/>
      <mass value="2.07632"/>
      <inertia ixx="0.02619757" ixy="0.00003954" ixz="0.00057351" iyy="0.0249235" iyz="-0.00067007" izz="0.00376439"/>
    </inertial>
  </link>
  <joint name="LLEG_JOINT3" type="revolute">
    <!-- L knee pitch -->
    <parent link="LLEG_LINK2"/>
    <child link="LLEG_LINK3"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.034906585" upper="2.617993878" effort="100" velocity="3.0"/>
  </joint>
  <link name="LLEG_LINK3">
    <inertial>
      <origin xyz="0.01798781 0.05791638 -0.13839018" rpy="0 0 0"/>
      <mass value="1.74762"/>
      <inertia ixx="0.02232685" ixy="0.00009393" ixz="-0.00224776" iyy="0.02250598" iyz="0.00074527" izz="0.00455443"/>
    </inertial>
  </link>
  <joint name="LLEG_JOINT4" type="revolute">
    <!-- L ankle pitch -->
    <parent link="LLEG_LINK3"/>
    <child link="LLEG_LINK4"/>
    <origin xyz="0 0.035 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.308996939" upper="0.733038286" effort="100" velocity="3.0"/>
  </joint>
  <link name="LLEG_LINK4">
    <inertial>
      <origin xyz="0.00827083 0.00133301 -0.002418" rpy="0 0 0"/>
      <mass value="0.65375"/>
      <inertia ixx="0.00027773" ixy="0.00000526" ixz="0.00001354" iyy="0.00078966" iyz="0.00000359" izz="0.00086039"/>
    </inertial>
  </link>
  <joint name="LLEG_JOINT5" type="revolute">
    <!-- L ankle roll -->
    <parent link="LLEG_LINK4"/>
    <child link="LLEG_LINK5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.610865238" upper="0.349065850" effort="100" velocity="3.0"/>
  </joint>
  <link name="LLEG_LINK5">
    <inertial>
      <origin xyz="-0.00066419 0.00468922 -0.0653813" rpy="0 0 0"/>
      <mass value="1.63877"/>
      <inertia ixx="0.00400076" ixy="-0.00009983" ixz="0.00079295" iyy="0.00687611" iyz="0.00018541" izz="0.00711516"/>
    </inertial>
  </link>
  <joint name="CHEST_JOINT0" type="revolute">
    <!-- chest yaw -->
    <parent link="BODY"/>
    <child link="CHEST_LINK0"/>
    <origin xyz="0.032 0 0.3477" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398163" upper="0.785398163" effort="40" velocity="3.0"/>
  </joint>
  <link name="CHEST_LINK0">
    <inertial>
      <origin xyz="-0.01580159 0.00529544 -0.02519634" rpy="0 0 0"/>
      <mass value="0.78636922"/>
      <inertia ixx="0.00181617" ixy="-0.00007322" ixz="-0.00027731" iyy="0.00185079" iyz="-0.00010749" izz="0.00233207"/>
    </inertial>
  </link>
  <joint name="CHEST_JOINT1" type="revolute">
    <!-- chest pitch -->
    <parent link="CHEST_LINK0"/>
    <child link="CHEST_LINK1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087266463" upper="1.047197551" effort="40" velocity="3.0"/>
  </joint>
  <link name="CHEST_LINK1">
    <inertial>
      <origin xyz="-0.02904963 0.00716411 0.12102458" rpy="0 0 0"/>
      <mass value="11.52457"/>
      <inertia ixx="0.16047572" ixy="-0.00135932" ixz="-0.00414493" iyy="0.13684576" iyz="0.00388035" izz="0.18166852"/>
    </inertial>
  </link>
  <joint name="HEAD_JOINT0" type="revolute">
    <!-- neck yaw -->
    <parent link="CHEST_LINK1"/>
    <child link="HEAD_LINK0"/>
    <origin xyz="-0.007 0 0.2973" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398163" upper="0.785398163" effort="10" velocity="3.0"/>
  </joint>
  <link name="HEAD_LINK0">
    <inertial>
      <origin xyz="-0.00087533 0.00426199 -0.00802747" rpy="0 0 0"/>
      <mass value="0.37476648"/>
      <inertia ixx="0.00039945" ixy="-0.00000099" ixz="0.00000226" iyy="0.00022558" iyz="-0.00001181" izz="0.00036246"/>
    </inertial>
  </link>
  <joint name="HEAD_JOINT1" type="revolute">
    <!-- neck pitch -->
    <parent link="HEAD_LINK0"/>
    <child link="HEAD_LINK1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523598776" upper="0.785398163" effort="10" velocity="3.0"/>
  </joint>
  <link name="HEAD_LINK1">
    <inertial>
      <origin xyz="0.01298846 0.00008605 0.07876058" rpy="0 0 0"/>
      <mass value="0.99335475"/>
      <inertia ixx="0.00539717" ixy="-0.00002165" ixz="0.0006933" iyy="0.00457493" iyz="-0.00006372" izz="0.00590682"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT0" type="revolute">
    <!-- R shoulder pitch -->
    <parent link="CHEST_LINK1"/>
    <child link="RARM_LINK0"/>
    <origin xyz="0.008 -0.25 0.181" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="1.047197551" effort="60" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK0">
    <inertial>
      <origin xyz="-0.00989448 0.0464526 -0.00015316" rpy="0 0 0"/>
      <mass value="0.81007573"/>
      <inertia ixx="0.00221115" ixy="-0.00030424" ixz="0.00000147" iyy="0.00184189" iyz="0.00004667" izz="0.00344772"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT1" type="revolute">
    <!-- R shoulder roll -->
    <parent link="RARM_LINK0"/>
    <child link="RARM_LINK1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.658062789" upper="0.174532925" effort="60" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK1">
    <inertial>
      <origin xyz="-0.01056459 -0.01204295 -0.00948156" rpy="0 0 0"/>
      <mass value="1.03448"/>
      <inertia ixx="0.00122098" ixy="0.00028119" ixz="0.00009407" iyy="0.00172216" iyz="0.00012041" izz="0.00161319"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT2" type="revolute">
    <!-- R shoulder yaw -->
    <parent link="RARM_LINK1"/>
    <child link="RARM_LINK2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.605702912" upper="1.605702912" effort="60" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK2">
    <inertial>
      <origin xyz="-0.00543072 -0.00479797 -0.16687163" rpy="0 0 0"/>
      <mass value="1.59929"/>
      <inertia ixx="0.00973049" ixy="-0.00005133" ixz="-0.00019919" iyy="0.00970372" iyz="0.00013747" izz="0.00135331"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT3" type="revolute">
    <!-- R elbow pitch -->
    <parent link="RARM_LINK2"/>
    <child link="RARM_LINK3"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.391101075" upper="0.034906585" effort="50" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK3">
    <inertial>
      <origin xyz="-0.00000927 -0.01616837 -0.06270155" rpy="0 0 0"/>
      <mass value="0.77724995"/>
      <inertia ixx="0.00232668" ixy="0.00000007" ixz="-0.00000031" iyy="0.00212476" iyz="0.00015097" izz="0.00056363"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT4" type="revolute">
    <!-- R wrist yaw -->
    <parent link="RARM_LINK3"/>
    <child link="RARM_LINK4"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.605702912" upper="1.605702912" effort="20" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK4">
    <inertial>
      <origin xyz="-0.00344863 -0.00361759 0.04149589" rpy="0 0 0"/>
      <mass value="0.55466858"/>
      <inertia ixx="0.00132104" ixy="0.00001646" ixz="0.0000466" iyy="0.0011992" iyz="-0.00011959" izz="0.00031715"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT5" type="revolute">
    <!-- R wrist pitch -->
    <parent link="RARM_LINK4"/>
    <child link="RARM_LINK5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.605702912" upper="1.605702912" effort="10" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK5">
    <inertial>
      <origin xyz="-0.00072395 0.00179195 -0.07318519" rpy="0 0 0"/>
      <mass value="0.71190207"/>
      <inertia ixx="0.00182453" ixy="0.00000457" ixz="-0.00013613" iyy="0.00175065" iyz="-0.00009446" izz="0.00044863"/>
    </inertial>
  </link>
  <joint name="RARM_JOINT6" type="revolute">
    <!-- R gripper -->
    <parent link="RARM_LINK5"/>
    <child link="RARM_LINK6"/>
    <origin xyz="0.0219 0 -0.08525" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047197551" upper="0.279252680" effort="1" velocity="3.0"/>
  </joint>
  <link name="RARM_LINK6">
    <inertial>
      <origin xyz="-0.00186922 -0.00409488 -0.03011865" rpy="0 0 0"/>
      <mass value="0.0861273"/>
      <inertia ixx="0.00009887" ixy="-0.00000075" ixz="-0.0000081" iyy="0.00009524" iyz="-0.00001281" izz="0.00001502"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT0" type="revolute">
    <!-- L shoulder pitch -->
    <parent link="CHEST_LINK1"/>
    <child link="LARM_LINK0"/>
    <origin xyz="0.008 0.25 0.181" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="1.047197551" effort="60" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK0">
    <inertial>
      <origin xyz="-0.00989448 -0.0464526 -0.00015316" rpy="0 0 0"/>
      <mass value="0.81007573"/>
      <inertia ixx="0.00221115" ixy="0.00030424" ixz="0.00000147" iyy="0.00184189" iyz="-0.00004667" izz="0.00344772"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT1" type="revolute">
    <!-- L shoulder roll -->
    <parent link="LARM_LINK0"/>
    <child link="LARM_LINK1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174532925" upper="1.658062789" effort="60" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK1">
    <inertial>
      <origin xyz="-0.01056459 0.01204295 -0.00948156" rpy="0 0 0"/>
      <mass value="1.03448"/>
      <inertia ixx="0.00122098" ixy="-0.00028119" ixz="0.00009407" iyy="0.00172216" iyz="-0.00012041" izz="0.00161319"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT2" type="revolute">
    <!-- L shoulder yaw -->
    <parent link="LARM_LINK1"/>
    <child link="LARM_LINK2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.605702912" upper="1.605702912" effort="60" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK2">
    <inertial>
      <origin xyz="-0.00543072 0.00479797 -0.16687163" rpy="0 0 0"/>
      <mass value="1.59929"/>
      <inertia ixx="0.00973049" ixy="0.00005133" ixz="-0.00019919" iyy="0.00970372" iyz="-0.00013747" izz="0.00135331"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT3" type="revolute">
    <!-- L elbow pitch -->
    <parent link="LARM_LINK2"/>
    <child link="LARM_LINK3"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.391101075" upper="0.034906585" effort="50" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK3">
    <inertial>
      <origin xyz="-0.00000927 0.01616837 -0.06270155" rpy="0 0 0"/>
      <mass value="0.77724995"/>
      <inertia ixx="0.00232668" ixy="-0.00000007" ixz="-0.00000031" iyy="0.00212476" iyz="-0.00015097" izz="0.00056363"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT4" type="revolute">
    <!-- L wrist yaw -->
    <parent link="LARM_LINK3"/>
    <child link="LARM_LINK4"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.605702912" upper="1.605702912" effort="20" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK4">
    <inertial>
      <origin xyz="0.00247694 0.00361759 0.04149589" rpy="0 0 0"/>
      <mass value="0.55466858"/>
      <inertia ixx="0.00132103" ixy="0.0000093" ixz="-0.00003617" iyy="0.00119868" iyz="0.00011959" izz="0.00031664"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT5" type="revolute">
    <!-- L wrist pitch -->
    <parent link="LARM_LINK4"/>
    <child link="LARM_LINK5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.605702912" upper="1.605702912" effort="10" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK5">
    <inertial>
      <origin xyz="-0.00072395 -0.00179195 -0.07318519" rpy="0 0 0"/>
      <mass value="0.71190207"/>
      <inertia ixx="0.00182453" ixy="-0.00000457" ixz="-0.00013613" iyy="0.00175065" iyz="0.00009446" izz="0.00044863"/>
    </inertial>
  </link>
  <joint name="LARM_JOINT6" type="revolute">
    <!-- L gripper -->
    <parent link="LARM_LINK5"/>
    <child link="LARM_LINK6"/>
    <origin xyz="0.0219 0 -0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047197551" upper="0.279252680" effort="1" velocity="3.0"/>
  </joint>
  <link name="LARM_LINK6">
    <inertial>
      <origin xyz="-0.00186922 0.00409488 -0.03011865" rpy="0 0 0"/>
      <mass value="0.0861273"/>
      <inertia ixx="0.00009887" ixy="0.00000075" ixz="-0.0000081" iyy="0.00009524" iyz="0.00001281" izz="0.00001502"/>
    </inertial>
  </link>
</robot>
