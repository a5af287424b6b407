# The one source of truth for the YORI dual-arm robot. robot.urdf and robot.xml are generated
# from this file by `python -m yori.robot.generate` and kept in sync by tests/robot/test_generate.py.
# Units: SI (m, kg, rad, N m, rad/s). Where each number comes from: README.md in this folder.
# Kinematics are NOT here: they are the seed's DH table (yori.robot.dh), which is authoritative.
yori: 1
kind: robot_description
name: yori_dual_arm
base_height: 1.25          # body (torso) frame above the floor; assumption (platform ~1.45 m tall, seed 2.1.2)
tcp_offset: 0.15           # wrist centre -> tool point along the tool axis (seed eq. 2.1, HG = 150 mm)

actuators:                 # Westwood BEAR family (seed Fig. 2.9)
  koala_bear:
    mass: 0.250
    size: [0.0635, 0.062, 0.037]
    continuous_torque: 4.2     # stall torque, 15 s
    peak_torque: 10.5          # stall torque, 1.5 s
    speed_constant: 27.3       # rpm/V
    bus_voltage: 24.0          # assumption (range 9-33.6 V)
    torque_constant: 0.35      # N m/A at the output; assumption (not published)
    armature: 0.002            # reflected rotor inertia, kg m^2; assumption
    friction: 0.05             # Coulomb friction, N m; assumption
  panda_bear:
    mass: 0.685
    size: [0.113, 0.113, 0.0497]
    continuous_torque: 16.8
    peak_torque: 33.5
    speed_constant: 14.3
    bus_voltage: 48.0
    torque_constant: 0.9
    armature: 0.01
    friction: 0.15
  panda_bear_plus:
    mass: 0.925
    size: [0.113, 0.113, 0.0497]
    continuous_torque: 33.0
    peak_torque: 67.0
    speed_constant: 7.1        # 340.8 rpm at 48 V (REFERENCE.md, Table 1.1)
    bus_voltage: 48.0
    torque_constant: 1.8
    armature: 0.02
    friction: 0.3

# The waist and the LEFT arm; the right arm is generated as the mirror image (ids 7-11).
# Limits in the model convention (zero = Table 2.2 home pose); all are assumptions (not published).
joints:
  - {name: waist,          bear_id: 1, actuator: panda_bear_plus, lower: -2.62, upper: 2.62, velocity_limit: 6.0}
  - {name: shoulder_yaw,   bear_id: 2, actuator: panda_bear_plus, lower: -1.57, upper: 1.57, velocity_limit: 6.0}
  - {name: shoulder_pitch, bear_id: 3, actuator: panda_bear_plus, lower: -2.90, upper: 0.80, velocity_limit: 6.0}
  - {name: elbow,          bear_id: 4, actuator: panda_bear_plus, lower: -1.00, upper: 1.65, velocity_limit: 6.0}
  - {name: wrist_pitch,    bear_id: 5, actuator: koala_bear,      lower: -1.90, upper: 1.90, velocity_limit: 10.0}
  - {name: wrist_roll,     bear_id: 6, actuator: koala_bear,      lower: -3.00, upper: 3.00, velocity_limit: 10.0}

# Rigid-body parts per link, in that link's DH frame (link i = frame i; the waist link's frame
# is the body frame rotated by the waist). Inertias are computed from these shapes.
# shape: box (size = full extents), tube (thin-walled carbon tube: radius, length, along axis),
# point. Masses: BEAR datasheet for actuators, carbon-fibre tubes and aluminium brackets assumed.
links:
  waist:
    - {name: shoulder_bar, shape: tube, mass: 0.40, radius: 0.025, length: 0.76, axis: y, pos: [0.07, 0.0, 0.0]}
    - {name: waist_plate, shape: box, mass: 0.50, size: [0.20, 0.20, 0.02], pos: [0.0, 0.0, -0.03]}
    - {name: head, shape: box, mass: 0.50, size: [0.10, 0.14, 0.10], pos: [0.0, 0.0, 0.12]}
    # the two shoulder-yaw actuators sit on the waist link (added per arm by the generator)
  shoulder_yaw:            # frame 2: after the shoulder-yaw joint
    - {name: pitch_actuator, shape: actuator, actuator: panda_bear_plus, pos: [0.0, 0.06, 0.0], axis: y}
    - {name: yaw_bracket, shape: box, mass: 0.15, size: [0.08, 0.08, 0.06], pos: [0.0, 0.0, -0.02]}
  shoulder_pitch:          # frame 3: the upper arm, x3 from shoulder to elbow
    - {name: upper_arm_tube, shape: tube, mass: 0.25, radius: 0.02, length: 0.3988, axis: x, pos: [0.1994, 0.0, 0.0]}
    - {name: elbow_actuator, shape: actuator, actuator: panda_bear_plus, pos: [0.06, 0.0, -0.03], axis: z}
    - {name: four_bar_link, shape: tube, mass: 0.10, radius: 0.008, length: 0.3988, axis: x, pos: [0.1994, 0.0, 0.03]}
  elbow:                   # frame 4: the forearm, x4 from elbow to wrist
    - {name: forearm_tube, shape: tube, mass: 0.20, radius: 0.018, length: 0.3748, axis: x, pos: [0.1874, 0.0, 0.0]}
    - {name: wrist_pitch_actuator, shape: actuator, actuator: koala_bear, pos: [0.3748, 0.0, -0.05], axis: z}
  wrist_pitch:             # frame 5: wrist pitch output
    - {name: wrist_roll_actuator, shape: actuator, actuator: koala_bear, pos: [0.0, 0.0, 0.0], axis: y}
    - {name: wrist_bracket, shape: box, mass: 0.10, size: [0.06, 0.06, 0.04], pos: [0.0, 0.03, 0.0]}
  wrist_roll:              # frame 6: z = tool axis; the tool changer flange
    - {name: tool_changer, shape: box, mass: 0.30, size: [0.07, 0.07, 0.05], pos: [0.0, 0.0, 0.06]}
