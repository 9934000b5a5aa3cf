# Pepper traces a ball with both 5-DoF arms (the reference problem, scaled to Pepper's gesture
# space). Needs the softbank extra (qibullet); without SoftBank's meshes, collisions use the
# capsule proxies of the bundled pepper config (optgesture/data/robots/pepper.yaml).
name: pepper_ball
robot: pepper
object:
  primitive: sphere
  size: 0.094                # [m] diameter
  centre: [0.22, 0.0, 0.80]  # [m] in front of the belly
sampling:
  n: 16
optimization:
  weights:
    position: 1.0e5
    orientation: 10.0        # x 0.1 on Pepper (robot config's orientation_scale)
verify:
  position_mm: 5.0
