# Talos (PAL Robotics) from example-robot-data: the README's "add your own robot" walkthrough.
name: talos
urdf: example-robot-data:robots/talos_data/robots/talos_reduced.urdf
base_frame: base_link
locked: {}                       # legs, torso and head at zero
end_effectors:
  - name: left
    frame: gripper_left_base_link
    joints: [arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint,
             arm_left_5_joint, arm_left_6_joint, arm_left_7_joint]
    approach_axis: [0, 0.14, -0.99]   # from the gripper's base towards its fingertips
    offset: [0, 0.017, -0.122]         # [m] the tool point, between the fingertips
  - name: right
    frame: gripper_right_base_link
    joints: [arm_right_1_joint, arm_right_2_joint, arm_right_3_joint, arm_right_4_joint,
             arm_right_5_joint, arm_right_6_joint, arm_right_7_joint]
    approach_axis: [0, 0.14, -0.99]
    offset: [0, 0.017, -0.122]
rest:
  arm_left_2_joint: 0.3
  arm_left_4_joint: -1.2
  arm_right_2_joint: -0.3
  arm_right_4_joint: -1.2
gesture_space:                   # a first guess; `optgesture robot check` proposes one
  centre: [0.5, 0.0, 0.3]
  size: 0.3
