# Two links on a ball joint under a tip force out of every symmetry plane. Beam b1 is clamped at
# the origin along x; b2 continues it through a spherical joint whose springs act about the
# directors of b1's end frame, Q = 1/2 sum K_i theta_i^2 with theta the rotation vector of b2's
# start frame relative to b1's end frame (docs/design.md). The solve JSON reports theta as
# joints[0].rotation_1, rotation_2, rotation_3.
name: ball-chain
beams:
  - id: b1
    length: 1.0
    elements: 16
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    direction: [1, 0, 0]
  - id: b2
    length: 1.0
    elements: 16
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
support: {type: clamp}
joints:
  - {type: spherical, kappa: [2.0, 0.7, 1.3]}
loads:
  - {type: tip_force, beam: b2, value: [0.3, -1.0, 0.5]}
solver: {name: newton-rtr, tolerance: 1.0e-10}
kinematics: midpoint
