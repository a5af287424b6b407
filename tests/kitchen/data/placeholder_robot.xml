<mujoco model="placeholder_robot">
  <!-- A stand-in robot whose root body sits at the origin (so the scene must attach it in a
       frame at the layout's robot pose). Two stiff hanging arms with tcp sites. -->
  <compiler angle="radian" />
  <default>
    <default class="placeholder">
      <geom contype="2" conaffinity="1" density="500" rgba="0.3 0.3 0.3 1" />
    </default>
  </default>
  <worldbody>
    <body name="base" childclass="placeholder">
      <geom name="pedestal" type="cylinder" size="0.12" fromto="0 0 -1.25 0 0 -0.25" />
      <body name="torso">
        <joint name="waist" axis="0 0 1" range="-2.62 2.62" damping="5" />
        <geom name="chest" type="box" size="0.09 0.3 0.05" />
        <body name="left_hand" pos="0.07 0.38 0">
          <joint name="left_shoulder_pitch" axis="0 1 0" range="-2.9 0.8" damping="5" />
          <geom name="left_arm" type="capsule" size="0.025" fromto="0 0 0 0 0 -0.4" />
          <geom name="left_forearm" type="capsule" size="0.02" fromto="0 0 -0.4 0.45 0 -0.4" />
          <site name="left_tcp" pos="0.52 0 -0.4" />
        </body>
        <body name="right_hand" pos="0.07 -0.38 0">
          <joint name="right_shoulder_pitch" axis="0 1 0" range="-2.9 0.8" damping="5" />
          <geom name="right_arm" type="capsule" size="0.025" fromto="0 0 0 0 0 -0.4" />
          <geom name="right_forearm" type="capsule" size="0.02" fromto="0 0 -0.4 0.45 0 -0.4" />
          <site name="right_tcp" pos="0.52 0 -0.4" />
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
