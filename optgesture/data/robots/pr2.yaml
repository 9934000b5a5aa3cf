# PR2 (Willow Garage): two 7-DoF arms; forearm and wrist roll are continuous joints.
name: pr2
urdf: example-robot-data:robots/pr2_description/urdf/pr2.urdf
base_frame: base_footprint
locked:
  torso_lift_joint: 0.0         # [m] torso down; shoulders at z = 0.791 m
end_effectors:
  - name: left
    frame: l_gripper_tool_frame
    joints: [l_shoulder_pan_joint, l_shoulder_lift_joint, l_upper_arm_roll_joint,
             l_elbow_flex_joint, l_forearm_roll_joint, l_wrist_flex_joint, l_wrist_roll_joint]
    approach_axis: [1, 0, 0]    # the gripper points along +x of its tool frame
    controller: l_arm_controller  # ROS: /l_arm_controller/follow_joint_trajectory
  - name: right
    frame: r_gripper_tool_frame
    joints: [r_shoulder_pan_joint, r_shoulder_lift_joint, r_upper_arm_roll_joint,
             r_elbow_flex_joint, r_forearm_roll_joint, r_wrist_flex_joint, r_wrist_roll_joint]
    approach_axis: [1, 0, 0]
    controller: r_arm_controller
rest:                            # [rad] hands raised in front, at (0.60, +-0.39, 0.66) m
  l_shoulder_pan_joint: 0.3
  l_shoulder_lift_joint: 1.2
  l_upper_arm_roll_joint: 0.0
  l_elbow_flex_joint: -1.6
  l_forearm_roll_joint: 0.0
  l_wrist_flex_joint: -0.3
  l_wrist_roll_joint: 0.0
  r_shoulder_pan_joint: -0.3
  r_shoulder_lift_joint: 1.2
  r_upper_arm_roll_joint: 0.0
  r_elbow_flex_joint: -1.6
  r_forearm_roll_joint: 0.0
  r_wrist_flex_joint: -0.3
  r_wrist_roll_joint: 0.0
limits:
  # velocity limits come from the URDF; URDFs carry no acceleration limits, nor do the PR2's
  # MoveIt configs (has_acceleration_limits: false) [rad/s^2]. These are half the torque
  # capacity at the worst of 31 gesture postures (the rest and 6 along each PR2 problem's
  # path): the arms are counterbalanced, so a motor's torque goes to inertia, and joint j
  # at effort e_j reaches e_j / sum_k |M_jk| with every joint accelerating its worst way
  # (shoulder pan 6.6, lift 9.2, upper-arm roll 20.6, elbow 22.7, forearm roll 156, wrist
  # flex 73, wrist roll 189; at the rest 11.2 / 12.6 / 24 / 32); the other half is left to
  # the Coriolis torques (anywhere in the joint limits, 200 random postures: 1 / 1.61 of the
  # effort), and every joint but the shoulders' pan and lift is capped at 10.
  # The effort check still judges the torques against the URDF's effort limits: the peak
  # share over the PR2 problems 0.34 -> 0.42 (optimal, the torus), 0.12 -> 0.18 (human); the
  # ball's stroke 2.58 -> 2.10 s (optimal), 4.73 -> 3.80 s (human at comfort 0.5).
  default_acceleration: 10.0
  acceleration:
    l_shoulder_pan_joint: 3.3
    r_shoulder_pan_joint: 3.3
    l_shoulder_lift_joint: 4.6
    r_shoulder_lift_joint: 4.6
dynamics:                        # the effort check (joint torques against the URDF's limits)
  # the PR2's arms are counterbalanced by springs: they float where they are left, so the
  # motors supply only the inertial and Coriolis torques (gravity alone needs 54 Nm at the
  # shoulder lift, against the URDF's 30 Nm)
  gravity: counterbalanced
  effort_limits: urdf
gesture_space:
  centre: [0.60, 0.0, 0.79]      # [m] 0.65 m in front of the torso, at shoulder height
  size: 0.30                     # [m]
sagittal:
  point: [0, 0, 0]
  normal: [0, 1, 0]
min_effector_distance: 0.08      # [m]
collision:                       # self-collision checks of the arms (optgesture.collision)
  margin: 0.01                   # [m] safety distance between an arm and the other arm or the body
  # disabled_pairs: []           # [[link, link], ...] never checked, added to the sampled ones
  # enabled_pairs: []            # [[link, link], ...] always checked, even if sampling disables them
  # samples: 2000                # random arm configurations that find always/never-colliding pairs
