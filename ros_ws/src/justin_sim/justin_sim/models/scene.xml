<!-- Household scene for the Justin-like robot: floor, window, table with mug, loose objects
     to sweep, and the three tools of Table 7.1 (sponge, window wiper, broom).
     The robot is included first so that it is the first top-level body (Pinocchio trap, DESIGN.md §6);
     the controller loads justin.xml itself, never this file.
     Contact bits: robot collision geoms contype=2 conaffinity=0 (no self contact, no floor contact);
     floor contype=1 conaffinity=1; objects and tools contype=1 conaffinity=3 (touch floor, objects, robot). -->
<mujoco model="justin_scene">
  <include file="justin.xml"/>

  <!-- elliptic friction cones: with the pyramidal default a sliding tool was pushed off its surface (see the
       tool-surface pairs below); impratio 10 makes friction stiffer than the normal direction (less creep when
       sticking; elliptic cones only) -->
  <option cone="elliptic" impratio="10"/>
  <statistic center="0.6 0 0.9" extent="2.5"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="150" elevation="-20" offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
    <material name="wood" rgba="0.55 0.38 0.22 1"/>
    <material name="glass" rgba="0.7 0.85 1 0.35"/>
    <material name="ceramic" rgba="0.92 0.92 0.95 1"/>
  </asset>

  <default>
    <default class="static">
      <geom contype="1" conaffinity="3" condim="3" friction="0.8 0.01 0.001" group="0"/>
    </default>
    <default class="object">
      <geom contype="1" conaffinity="3" condim="3" friction="0.8 0.01 0.001" group="0" solref="0.005 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" contype="1" conaffinity="1"
          condim="3" friction="0.8 0.01 0.001"/>

    <!-- window: glass pane in a wooden frame, 1.3 m in front of the robot, pane from z = 0.8 to 1.8 m -->
    <body name="window" pos="1.30 0 0" childclass="static">
      <geom name="window_pane" type="box" size="0.01 0.55 0.5" pos="0 0 1.3" material="glass"/>
      <geom name="window_frame_bottom" type="box" size="0.06 0.65 0.05" pos="0.03 0 0.75" material="wood"/>
      <geom name="window_frame_top" type="box" size="0.06 0.65 0.05" pos="0.03 0 1.85" material="wood"/>
      <geom name="window_frame_left" type="box" size="0.06 0.05 0.6" pos="0.03 0.6 1.3" material="wood"/>
      <geom name="window_frame_right" type="box" size="0.06 0.05 0.6" pos="0.03 -0.6 1.3" material="wood"/>
      <geom name="wall_below" type="box" size="0.06 0.65 0.35" pos="0.03 0 0.35" rgba="0.85 0.85 0.8 1"/>
      <site name="window_center" pos="-0.01 0 1.3" size="0.01"/>
    </body>

    <!-- table (top surface at z = 0.72 m) to the robot's right, with a mug -->
    <body name="table" pos="0.35 -1.05 0" childclass="static">
      <geom name="table_top" type="box" size="0.4 0.3 0.02" pos="0 0 0.70" material="wood"/>
      <geom name="table_leg_1" type="box" size="0.025 0.025 0.34" pos="0.36 0.26 0.34" material="wood"/>
      <geom name="table_leg_2" type="box" size="0.025 0.025 0.34" pos="-0.36 0.26 0.34" material="wood"/>
      <geom name="table_leg_3" type="box" size="0.025 0.025 0.34" pos="0.36 -0.26 0.34" material="wood"/>
      <geom name="table_leg_4" type="box" size="0.025 0.025 0.34" pos="-0.36 -0.26 0.34" material="wood"/>
    </body>

    <!-- the mug: a hollow cup (inner radius 4.5 cm, 11 cm high, 1 cm bottom) of 16 wall boxes, graspable like
         the tools. Its body origin is its grasp frame (mug_grasp, on the side of the cup facing the hand, 1.5 cm
         below the rim: at mid-height the hand's wrist volume came down on the table before it got there); the cup
         sits in the frame "cup" (origin = cup centre, z up), turned so that the cup stands upright when the left
         hand grasps it in the home pose. mug_tcp = rim centre, x axis down into the cup (the surface to clean).
         The walls stand on the bottom plate, so only the plate touches the table: with their lower edges on
         the table too, the standing mug made 68 of the scene's 93 contacts and cost a third of mj_step. -->
    <body name="mug" pos="0.3175963 -0.9625804 0.8155" quat="0.7573868 -0.2177236 0.5805374 -0.2047875" childclass="object">
      <freejoint name="mug_free"/>
      <site name="mug_grasp" size="0.01"/>
      <frame name="cup" pos="0.05657740 0.04063730 0.12015248" quat="0.7573868 0.2177236 -0.5805374 0.2047875">
        <geom name="mug_bottom" type="cylinder" size="0.053 0.005" pos="0 0 -0.05" mass="0.07" material="ceramic"/>
        <geom name="mug_wall_0" type="box" size="0.004 0.0105 0.05" pos="0.04900 0.00000 0.005" euler="0 0 0.000000" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_1" type="box" size="0.004 0.0105 0.05" pos="0.04527 0.01875 0.005" euler="0 0 0.392699" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_2" type="box" size="0.004 0.0105 0.05" pos="0.03465 0.03465 0.005" euler="0 0 0.785398" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_3" type="box" size="0.004 0.0105 0.05" pos="0.01875 0.04527 0.005" euler="0 0 1.178097" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_4" type="box" size="0.004 0.0105 0.05" pos="0.00000 0.04900 0.005" euler="0 0 1.570796" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_5" type="box" size="0.004 0.0105 0.05" pos="-0.01875 0.04527 0.005" euler="0 0 1.963495" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_6" type="box" size="0.004 0.0105 0.05" pos="-0.03465 0.03465 0.005" euler="0 0 2.356194" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_7" type="box" size="0.004 0.0105 0.05" pos="-0.04527 0.01875 0.005" euler="0 0 2.748894" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_8" type="box" size="0.004 0.0105 0.05" pos="-0.04900 0.00000 0.005" euler="0 0 3.141593" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_9" type="box" size="0.004 0.0105 0.05" pos="-0.04527 -0.01875 0.005" euler="0 0 3.534292" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_10" type="box" size="0.004 0.0105 0.05" pos="-0.03465 -0.03465 0.005" euler="0 0 3.926991" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_11" type="box" size="0.004 0.0105 0.05" pos="-0.01875 -0.04527 0.005" euler="0 0 4.319690" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_12" type="box" size="0.004 0.0105 0.05" pos="-0.00000 -0.04900 0.005" euler="0 0 4.712389" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_13" type="box" size="0.004 0.0105 0.05" pos="0.01875 -0.04527 0.005" euler="0 0 5.105088" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_14" type="box" size="0.004 0.0105 0.05" pos="0.03465 -0.03465 0.005" euler="0 0 5.497787" mass="0.014" material="ceramic"/>
        <geom name="mug_wall_15" type="box" size="0.004 0.0105 0.05" pos="0.04527 -0.01875 0.005" euler="0 0 5.890486" mass="0.014" material="ceramic"/>
        <geom name="mug_handle" type="box" size="0.008 0.012 0.03" pos="0 0.063 0.005" mass="0.02" material="ceramic"/>
        <site name="mug_rim" pos="0 0 0.055" size="0.01"/>
        <site name="mug_tcp" pos="0 0 0.055" quat="0.7071068 0 0.7071068 0" size="0.01"/>
      </frame>
    </body>

    <!-- tools. Each tool body's origin IS its grasp frame ({tool}_grasp); the hand's {side}_grasp site is
         welded onto it. {tool}_tcp is the tool frame of Table 7.1, x axis = pressing direction. -->
    <!-- the sponge lies off the mug's grasp side (against it, it held the reaching wrist up) -->
    <body name="sponge" pos="0.00 -1.25 0.765" quat="0.7071068 0 0.7071068 0" childclass="object">
      <freejoint name="sponge_free"/>
      <site name="sponge_grasp" size="0.01"/>
      <geom name="sponge_holder" type="capsule" size="0.015 0.04" pos="0 0 0.04" mass="0.05" rgba="0.2 0.2 0.8 1"/>
      <geom name="sponge_pad" type="box" size="0.018 0.018 0.02" pos="0 0 0.11" mass="0.02" rgba="1 0.9 0.2 1"/>
      <site name="sponge_tcp" pos="0 0 0.13" quat="0.7071068 0 -0.7071068 0" size="0.01"/>
    </body>

    <body name="wiper" pos="0.45 -1.20 0.735" quat="0.7071068 0 0.7071068 0" childclass="object">
      <freejoint name="wiper_free"/>
      <site name="wiper_grasp" size="0.01"/>
      <geom name="wiper_handle" type="capsule" size="0.015 0.15" pos="0 0 0.10" mass="0.15" rgba="0.2 0.6 0.2 1"/>
      <!-- rubber lip: a line contact (a capsule: a box face on the flat pane rocked between its corners) with a
           compliant contact (time constant 40 ms instead of the objects' 5 ms; a rigid blade chattered on the
           pane, 0..46 N for a commanded 10 N); its friction with the pane is the wiper-pane pair below -->
      <geom name="wiper_blade" type="capsule" size="0.01" fromto="0 -0.15 0.26 0 0.15 0.26" mass="0.08" rgba="0.1 0.1 0.1 1" solref="0.04 1"/>
      <site name="wiper_tcp" pos="0 0 0.27" quat="0.7071068 0 -0.7071068 0" size="0.01"/>
    </body>

    <body name="broom" pos="-0.30 0.90 0.03" quat="0.7071068 0 0.7071068 0" childclass="object">
      <freejoint name="broom_free"/>
      <site name="broom_grasp" size="0.01"/>
      <geom name="broom_stick" type="capsule" size="0.015 0.5" pos="0 0 0.45" mass="0.4" rgba="0.6 0.4 0.2 1"/>
      <!-- bristles: a soft contact (time constant 80 ms); with the objects' 5 ms the head chattered on the
           floor while sweeping (head on the floor in 64 % of the stroke samples, floor force p95 23 N for a
           commanded 10 N; 83 % and 12.7 N with this; 99.9 % and 11.4 N with the broom-floor pair below) -->
      <geom name="broom_head" type="box" size="0.03 0.18 0.025" pos="0 0 0.975" mass="0.3" rgba="0.3 0.2 0.1 1" solref="0.08 1"/>
      <site name="broom_tcp" pos="0 0 1.0" quat="0.7071068 0 -0.7071068 0" size="0.01"/>
    </body>

    <!-- loose objects on the floor to sweep -->
    <body name="debris_1" pos="0.90 0.80 0.015" childclass="object"><freejoint/><geom type="box" size="0.015 0.015 0.015" mass="0.02" rgba="0.8 0.3 0.3 1"/></body>
    <body name="debris_2" pos="1.00 0.95 0.015" childclass="object"><freejoint/><geom type="box" size="0.015 0.015 0.015" mass="0.02" rgba="0.8 0.3 0.3 1"/></body>
    <body name="debris_3" pos="0.85 1.05 0.015" childclass="object"><freejoint/><geom type="box" size="0.015 0.015 0.015" mass="0.02" rgba="0.8 0.3 0.3 1"/></body>
    <body name="debris_4" pos="1.10 0.85 0.012" childclass="object"><freejoint/><geom type="sphere" size="0.012" mass="0.01" rgba="0.3 0.8 0.3 1"/></body>
    <body name="debris_5" pos="0.95 1.15 0.012" childclass="object"><freejoint/><geom type="sphere" size="0.012" mass="0.01" rgba="0.3 0.8 0.3 1"/></body>
    <body name="debris_6" pos="1.15 1.05 0.012" childclass="object"><freejoint/><geom type="sphere" size="0.012" mass="0.01" rgba="0.3 0.8 0.3 1"/></body>
  </worldbody>

  <contact>
    <!-- Tools that slide on a surface while pressed. MuJoCo's convex contact model lets a sliding contact push
         the bodies apart: the friction rows' reference (-b v_t, b = 2 / (d_max * time constant)) asks
         for more deceleration than mu F_n gives, and the solver raises the normal force to allow it. A wiper
         pressed with 10 N and sliding at 0.2 m/s felt no force in 45 % of the steps and up to 22 N in between
         (tests/test_sim_tools.py).
         A soft friction reference (solreffriction, 0.5 s: b v_t < mu F_n / m while wiping; elliptic cones
         only) keeps such contacts closed, and Coulomb friction still holds: mu = 0.3 for the rubber lip on
         the wet pane (with the objects' dry 0.8 the blade stick-slipped in the vertical connectors, 4..13 N),
         0.8 for the bristles on the floor, 0.5 for the wet sponge on the mug's glazed bottom (a soft pad,
         40 ms like the wiper's lip). -->
    <pair geom1="wiper_blade" geom2="window_pane" condim="3" friction="0.3 0.3 0.01 0.001 0.001" solref="0.04 1" solreffriction="0.5 1"/>
    <pair geom1="broom_head" geom2="floor" condim="3" friction="0.8 0.8 0.01 0.001 0.001" solref="0.08 1" solreffriction="0.5 1"/>
    <pair geom1="sponge_pad" geom2="mug_bottom" condim="3" friction="0.5 0.5 0.01 0.001 0.001" solref="0.04 1" solreffriction="0.5 1"/>
    <exclude body1="left_hand" body2="sponge"/>
    <exclude body1="left_hand" body2="wiper"/>
    <exclude body1="left_hand" body2="broom"/>
    <exclude body1="left_hand" body2="mug"/>
    <exclude body1="right_hand" body2="sponge"/>
    <exclude body1="right_hand" body2="wiper"/>
    <exclude body1="right_hand" body2="broom"/>
    <exclude body1="right_hand" body2="mug"/>
  </contact>

  <!-- rigid grasps: one weld per hand and tool, off until Simulator.attach_tool() sets its relative pose
       and activates it -->
  <equality>
    <weld name="grasp_left_sponge" body1="left_hand" body2="sponge" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_left_wiper" body1="left_hand" body2="wiper" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_left_broom" body1="left_hand" body2="broom" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_left_mug" body1="left_hand" body2="mug" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_right_sponge" body1="right_hand" body2="sponge" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_right_wiper" body1="right_hand" body2="wiper" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_right_broom" body1="right_hand" body2="broom" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
    <weld name="grasp_right_mug" body1="right_hand" body2="mug" active="false" solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2"/>
  </equality>
</mujoco>
