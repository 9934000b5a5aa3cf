# A cone, turned by the viewpoint search so that the viewer sees its most identifiable view
# (object.rotation_deg is not given): obliquely, base ellipse and apex both in sight.
name: pr2_cone
robot: pr2
object:
  primitive: cone
  size: 0.30                 # [m] the largest extent
sampling:
  n: 24
