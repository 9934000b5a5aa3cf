# A sweep: the reference ball at two sizes, three stroke durations and two orientation weights
# (12 problems). `optgesture batch problems/sweeps/pr2_ball_grid.yaml --dry-run` lists them.
sweep:
  base: ../pr2_ball.yaml
  name: ball
  limit: 100
  grid:
    object.size: [0.26, 0.30]
    timing.duration: [4.0, 5.0, 6.0]
    optimization.weights.orientation: [1.0, 10.0]
