# The reference problem: both PR2 arms trace a ball (sphere, r = 0.15 m) in front of the torso.
name: pr2_ball
robot: pr2
object:
  primitive: sphere
  size: 0.30                 # [m] diameter
  centre: [0.60, 0.0, 0.79]  # [m] 0.65 m in front of the torso, at shoulder height
sampling:
  n: 32                      # 16 targets per hand along its half of the outline
optimization:
  weights:
    position: 1.0e5
    orientation: 10.0
verify:
  position_mm: 5.0
