# Baxter traces an upright can (a cylinder, 30 cm across and 36 cm tall) with both grippers.
name: baxter_cylinder
robot: baxter
object:
  primitive: cylinder
  params: {height: 1.2}       # height / diameter
  size: 0.36                  # [m] the largest extent (height)
  rotation_deg: [0, 0, 0]     # [deg] as designed (no viewpoint search)
  centre: [0.85, 0.0, 0.30]   # [m]
sampling:
  n: 32
verify:
  position_mm: 5.0
