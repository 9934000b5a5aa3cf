# A user catalog for the tests: merged after the bundled one.
objects:
  - name: badge
    category: badge
    aliases: [medal]
    form: {primitive: cylinder, params: {height: 0.1}}
    outline: badge.svg
    size: 0.25
  - name: bangle
    category: loop
    form: {primitive: torus, params: {minor_ratio: 0.2}}
    size: 0.25
    complexity: 0.30
  - name: giant ring
    category: loop
    form: {primitive: torus, params: {minor_ratio: 0.05}}
    size: 0.90
    complexity: 0.25
  - name: pebble
    category: stone
    form: {mesh: stone.obj}
    size: 0.2
