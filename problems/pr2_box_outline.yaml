# The PR2 draws the outline of a box in the air, as the person in front of it sees it (a 2D
# gesture): the silhouette of a 36 x 24 cm box face, traced with both hands in mirror image.
name: pr2_box_outline
robot: pr2
object:
  primitive: box
  params: {x: 0.4, y: 1.0, z: 0.667}   # extents as ratios of the largest one
  size: 0.36                           # [m] the largest extent (width)
  rotation_deg: [0, 0, 0]     # [deg] as designed (no viewpoint search)
  centre: [0.62, 0.0, 0.85]            # [m]
sampling:
  n: 24
  view_direction: [1, 0, 0]            # the viewer stands in front of the robot
verify:
  position_mm: 5.0
  orientation_deg: 30.0                # the palms face the outline's edges
timing:
  # the stroke alone, as the seed planned it: a collision stress test. With the preparation
  # and retraction planned in the same NLP (phases: true, the default), the rest knots hold
  # the arms apart and the unaware solve stays clear.
  phases: false
