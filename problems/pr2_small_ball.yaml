# A small ball (16 cm across) at the PR2's midline: the hands' mirror paths bring the forearms
# together. Without arm-arm collision avoidance (optimization.avoid_collisions: false) the
# forearms interpenetrate by about 10 cm (Coal, on the meshes); with it they stay apart.
name: pr2_small_ball
robot: pr2
object:
  primitive: sphere
  size: 0.16                 # [m] diameter
  centre: [0.60, 0.0, 0.80]  # [m]
sampling:
  n: 24
verify:
  position_mm: 5.0
timing:
  # the stroke alone, as the seed planned it: a collision stress test. With the preparation
  # and retraction planned in the same NLP (phases: true, the default), the rest knots hold
  # the arms apart and the unaware solve stays clear.
  phases: false
