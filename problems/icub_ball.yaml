# iCub traces a ball in front of its chest with both hands (the reference problem, scaled to
# iCub's gesture space: iCub is 1.04 m tall, its hands reach about 0.3 m in front of the waist).
name: icub_ball
robot: icub
object:
  primitive: sphere
  size: 0.10                 # [m] diameter
  centre: [-0.28, 0.0, 0.12]  # [m] in front of the chest (iCub faces -x)
sampling:
  n: 16
optimization:
  phase_knots: 2             # the hands pass close in the retraction: more knots to keep them apart
  weights:
    position: 1.0e5
    orientation: 10.0
verify:
  position_mm: 5.0
