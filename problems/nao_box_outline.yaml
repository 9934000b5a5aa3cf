# NAO (58 cm tall) shows a box the person in front of it sees, 76 x 51 mm: the PR2's box
# outline scaled to NAO's gesture space. Too small for both hands to trace together (they keep
# 70 mm apart), it is enclosed: the palms show its width (depiction.technique: auto; set
# `depiction: {technique: trace}` to have one hand after the other trace it). Needs the
# softbank extra (qibullet); without SoftBank's meshes, collisions use NAO's capsule proxies.
name: nao_box_outline
robot: nao
object:
  primitive: box
  params: {x: 0.4, y: 1.0, z: 0.667}   # extents as ratios of the largest one
  size: 0.076                          # [m] the largest extent (width)
  rotation_deg: [0, 0, 0]              # [deg] as designed (no viewpoint search)
  centre: [0.127, 0.0, 0.0]            # [m] in front of the chest
sampling:
  n: 16
  view_direction: [1, 0, 0]            # the viewer stands in front of the robot
verify:
  position_mm: 5.0
