# The bundled object catalog (optgesture.front.catalog). Sizes are real-world largest extents [m].
# A user catalog has the same form; its paths are relative to its own file.
objects:
  - name: basketball
    category: ball
    aliases: [basket ball]
    form: {primitive: sphere}
    size: 0.24
  - name: tennis ball
    category: ball
    form: {primitive: sphere}
    size: 0.067
  - name: rugby ball
    category: ball
    aliases: [football, american football]
    form: {primitive: ellipsoid, params: {x: 1.0, y: 0.62, z: 0.62}}
    size: 0.28
  - name: cube
    category: box
    aliases: [dice, die, block]
    form: {primitive: box}
    size: 0.30
  - name: shoebox
    category: box
    aliases: [shoe box]
    form: {primitive: box, params: {x: 0.6, y: 1.0, z: 0.36}}
    size: 0.33
  - name: pyramid
    category: pyramid
    form: {primitive: pyramid, params: {height: 0.8}}
    size: 0.30
  - name: soda can
    category: can
    aliases: [tin can, soup can]
    form: {primitive: cylinder, params: {height: 1.8}}
    size: 0.12
  - name: drum
    category: can
    aliases: [barrel]
    form: {primitive: cylinder, params: {height: 1.2}}
    size: 0.40
  - name: traffic cone
    category: cone
    aliases: [pylon]
    form: {primitive: cone, params: {height: 1.6}}
    size: 0.45
  - name: donut
    category: ring
    aliases: [doughnut, bagel]
    form: {primitive: torus, params: {minor_ratio: 0.45}}
    size: 0.10
  - name: hoop
    category: ring
    aliases: [hula hoop]
    form: {primitive: torus, params: {minor_ratio: 0.05}}
    size: 0.80
  - name: mug
    category: mug
    aliases: [coffee mug]
    form: {mesh: mug.obj}
    size: 0.117
  - name: bottle
    category: bottle
    aliases: [water bottle, wine bottle]
    form: {mesh: bottle.obj}
    size: 0.30
  - name: star
    category: star
    outline: star.svg
    size: 0.30
  - name: heart
    category: heart
    outline: heart.svg
    size: 0.25
  - name: hammer
    category: hammer
    aliases: [mallet]
    form: {primitive: box, params: {x: 0.12, y: 0.3, z: 1.0}}   # its shape: a handle
    size: 0.33
    use:                       # hammering: the left hand holds a nail, the right one strikes
      keyframes:               # [left, right] relative to the gesture centre [m]
        - [[0.0, 0.15, -0.08], [0.0, -0.08, 0.12]]
        - [[0.0, 0.15, -0.08], [0.0, -0.04, -0.06]]
      repeat: 3
