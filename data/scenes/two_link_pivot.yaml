# Two-link chain with a pivot joint: the example scene of docs/design.md. Beam b1 is clamped at
# the origin along x, b2 continues it through a pivot that shares director d_1 with a cosine
# spring (kappa = 2), and a dead tip force [0, -1, 0] acts at the end of b2. No `normal` is
# given, so d_1 = DefaultNormal([1, 0, 0]) = [0, 0, 1] (models/scene/scene.cc): the pivot axis
# is normal to the x-y plane of the load, and the chain bends in that plane.
name: two-link-pivot
beams:                           # in chain order; beam k+1 starts where beam k ends
  - id: b1
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    direction: [1, 0, 0]         # d_3 of the first beam; d_1 defaults to DefaultNormal
  - id: b2
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    rotation: identity           # R_1 of (1): b2's frame relative to b1's end frame
support: {type: clamp}
joints:                          # one per consecutive pair, in order
  - {type: pivot, axis: 1, kappa: 2.0, law: cosine}
loads:
  - {type: tip_force, beam: b2, value: [0, -1.0, 0]}
solver: {name: ceres-energy, tolerance: 1.0e-10}
kinematics: midpoint
