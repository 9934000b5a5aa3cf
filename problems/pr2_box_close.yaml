# A box (30 cm) held close in front of the PR2, low: tracing its bottom face brings the
# forearms down onto the top of the base. Without collision avoidance
# (optimization.avoid_collisions: false) an arm passes through the base (Coal, on the meshes:
# 447 mm deep, 13 cm for the stroke alone); with it the arms keep off the convex parts of the
# base and the torso. Traced (depiction.technique: auto), the palm at the bottom edge's middle,
# 4 cm in front of the base, faces up; the preparation's guide brings the forearms in clear.
name: pr2_box_close
robot: pr2
object:
  primitive: box
  size: 0.30                 # [m] edge
  rotation_deg: [0, 0, 0]     # [deg] as designed (no viewpoint search)
  centre: [0.35, 0.0, 0.55]  # [m]
sampling:
  n: 24
