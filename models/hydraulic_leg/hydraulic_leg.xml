<!--
  Planar hydraulic quadruped leg (HyQReal2 class) on a vertical rail.

  Frames: x forward, z up, every hinge about +y. Angles are measured from the
  straight-down leg (q = 0); a positive angle swings the link's far end towards -x.
  Standing ("home"): hip_joint = 0.9 rad (thigh down and back), knee_joint = -1.8 rad
  (shank down and forward, knee behind the hip), foot 13 mm ahead of the hip axis.

  The rail joint value is the world height of the hip axis [m] (ref = body height).

  Each cylinder is a spatial tendon between two pins (sites). Its length is the true
  pin-to-pin length; piston position x_p = tendon length - retracted length, in
  [0, stroke]. Sources of every number: README.md in this folder.
-->
<mujoco model="hydraulic_leg">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="1e-4" integrator="implicitfast"/>

  <custom>
    <!-- Retracted pin-to-pin length L_min [m] (piston at 0) and stroke [m]. -->
    <numeric name="hip_cylinder_retracted_length" data="0.2004"/>
    <numeric name="hip_cylinder_stroke" data="0.08"/>
    <numeric name="knee_cylinder_retracted_length" data="0.2006"/>
    <numeric name="knee_cylinder_stroke" data="0.08"/>
    <!-- Piston area [m^2] and supply pressure [Pa] the pins were sized for. -->
    <numeric name="cylinder_piston_area" data="3.78e-4"/>
    <numeric name="cylinder_supply_pressure" data="21e6"/>
  </custom>

  <default>
    <default class="hydraulic_leg">
      <joint damping="0" armature="0" frictionloss="0" solreflimit="0.004 1"/>
      <site group="4" rgba="0.9 0.9 0.1 1"/>
      <default class="hip">
        <joint type="hinge" axis="0 1 0" range="0.25 1.65"/>
      </default>
      <default class="knee">
        <joint type="hinge" axis="0 1 0" range="-2.6 -0.95"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <!-- Rubber foot: see README "Foot contact" for the choice of solref/solimp. -->
        <geom contype="1" conaffinity="1" group="3" condim="3" priority="1"
              friction="0.9 0.005 0.0001" solref="0.016 1" solimp="0.9 0.9 0.001 0.5 2"
              density="0"/>
      </default>
      <default class="pin">
        <site type="sphere" size="0.009" group="2" rgba="0.85 0.85 0.85 1"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="trunk" rgba="0.3 0.3 0.32 1"/>
    <material name="link" rgba="0.95 0.55 0.1 1"/>
    <material name="shank" rgba="0.25 0.25 0.25 1"/>
    <material name="rubber" rgba="0.08 0.08 0.08 1"/>
  </asset>

  <worldbody>
    <body name="carriage" pos="0 0 1" childclass="hydraulic_leg">
      <joint name="rail" type="slide" axis="0 0 1" ref="1"/>
      <!-- A quarter of the HyQReal2 trunk (83.07 kg / 4) plus its 5.07 kg hip link. -->
      <inertial pos="0 0 0.05" mass="25.8375" diaginertia="0.13457 0.39295 0.43063"/>
      <geom name="carriage" class="visual" type="box" pos="0 0 0.05" size="0.2 0.1 0.075"
            material="trunk"/>
      <geom name="hip_cyl_bracket" class="visual" type="box" pos="0.24 0 -0.0175"
            size="0.015 0.03 0.0375" material="trunk"/>
      <site name="hip_cyl_base" class="pin" pos="0.24 0 -0.055"/>

      <body name="thigh">
        <joint name="hip_joint" class="hip"/>
        <inertial pos="0 0 -0.0659" mass="4.627" diaginertia="0.054664 0.054664 0.0077117"/>
        <geom name="thigh" class="visual" type="capsule" fromto="0 0 0 0 0 -0.363" size="0.035"
              material="link"/>
        <geom name="hip_lever" class="visual" type="capsule" fromto="0 0 0 0.0447 0 -0.032"
              size="0.015" material="link"/>
        <site name="hip_cyl_rod" class="pin" pos="0.0447 0 -0.032"/>
        <site name="knee_cyl_base" class="pin" pos="0.051 0 -0.123"/>

        <body name="shank" pos="0 0 -0.363">
          <joint name="knee_joint" class="knee"/>
          <inertial pos="0 0 -0.2736" mass="1.2089" diaginertia="0.014638 0.014708 0.00025185"/>
          <geom name="shank" class="visual" type="capsule" fromto="0 0 0 0 0 -0.348" size="0.02"
                material="shank"/>
          <geom name="knee_lever" class="visual" type="capsule" fromto="0 0 0 -0.0103 0 -0.0499"
                size="0.014" material="shank"/>
          <site name="knee_cyl_rod" class="pin" pos="-0.0103 0 -0.0499"/>
          <geom name="foot" class="collision" type="sphere" pos="0 0 -0.38" size="0.032"
                material="rubber"/>
          <geom name="foot_visual" class="visual" type="sphere" pos="0 0 -0.38" size="0.032"
                material="rubber"/>
          <!-- Foot centre; the sphere is a little larger than the foot so touch sees it. -->
          <site name="foot" type="sphere" pos="0 0 -0.38" size="0.036"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="hip_cylinder" width="0.012" rgba="0.6 0.65 0.7 1">
      <site site="hip_cyl_base"/>
      <site site="hip_cyl_rod"/>
    </spatial>
    <spatial name="knee_cylinder" width="0.012" rgba="0.6 0.65 0.7 1">
      <site site="knee_cyl_base"/>
      <site site="knee_cyl_rod"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- ctrl = cylinder force [N]; positive pushes (extends the tendon). -->
    <general name="hip_cylinder" tendon="hip_cylinder" gaintype="fixed" gainprm="1"
             biastype="none" ctrllimited="false"/>
    <general name="knee_cylinder" tendon="knee_cylinder" gaintype="fixed" gainprm="1"
             biastype="none" ctrllimited="false"/>
  </actuator>

  <equality>
    <!-- Test-rig clamp of the carriage: rail - ref = polycoef[0] (MuJoCo measures joint
         equalities from qpos0). Off by default; the leg rig sets polycoef[0] to the
         current height and switches it on when the trapdoor opens. -->
    <joint name="carriage_hold" joint1="rail" polycoef="0 0 0 0 0" active="false"
           solref="0.002 1"/>
  </equality>

  <sensor>
    <touch name="foot_touch" site="foot"/>
    <!-- the foot's load cell: net force of the foot's contacts, world frame, from mj_step2
         (MuJoCo gives the force the foot exerts; the ground's on the foot is its negative) -->
    <contact name="foot_force" geom1="foot" data="force" reduce="netforce"/>
    <framepos name="foot_pos" objtype="site" objname="foot"/>
    <tendonpos name="hip_cylinder_length" tendon="hip_cylinder"/>
    <tendonpos name="knee_cylinder_length" tendon="knee_cylinder"/>
    <tendonvel name="hip_cylinder_velocity" tendon="hip_cylinder"/>
    <tendonvel name="knee_cylinder_velocity" tendon="knee_cylinder"/>
  </sensor>

  <keyframe>
    <!-- Standing; rail = hip height at which the foot sphere rests on z = 0. -->
    <key name="home" qpos="0.4938562 0.9 -1.8"/>
  </keyframe>
</mujoco>
