# A ring (torus, 30 cm across) facing the viewer: both hands trace its outline together, then
# one hand draws its opening while the other holds outside the ring (depiction.hands: auto).
# Drawn with the point baseline (depiction.technique: points), the arms cross inside the ring
# without arm-arm collision avoidance (about 6 cm of overlap on the meshes); with it they do not.
name: pr2_torus
robot: pr2
object:
  primitive: torus
  params: {minor_ratio: 0.3}   # tube radius / ring radius
  size: 0.30                   # [m] outer diameter
  centre: [0.60, 0.0, 0.80]    # [m]
  rotation_deg: [0, 90, 0]     # [deg] the ring's axis points at the viewer
sampling:
  n: 32
verify:
  position_mm: 5.0
timing:
  # the stroke alone, as the seed planned it: a collision stress test. With the preparation
  # and retraction planned in the same NLP (phases: true, the default), the rest knots hold
  # the arms apart and the unaware solve stays clear.
  phases: false
