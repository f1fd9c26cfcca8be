# Two beams along x joined by a cylindrical joint (35)-(37): a pivot about the shared
# director d_2 = [0, 0, 1] (normal d_1 = [0, 1, 0], d_2 = d_3 x d_1 = z) with a cosine spring
# kappa = 2, and a slide along x with spring 50 and stop |slide| <= 0.1. The tip force
# [0.5, -0.5, 0] lies in the x-y plane: its y part bends the chain and turns the pivot about z,
# its x part slides the joint (0.5 / 50 = 0.01 in the straight state, below the stop).
name: cylindrical
beams:
  - id: b1
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    direction: [1, 0, 0]
    normal: [0, 1, 0]
  - id: b2
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    rotation: identity
support: {type: clamp}
joints:
  - {type: cylindrical, axis: 2, slide_axis: [1, 0, 0], kappa: 2.0, kappa_slide: 50.0,
     bound: 0.1, law: cosine, convected: false}
loads:
  - {type: tip_force, beam: b2, value: [0.5, -0.5, 0]}
# The attainable equilibrium residual is bounded below by the rounding of the positions seen by
# the axial stiffness: about eps * (EA / h) * L / F_s = 2.2e-16 * 3.2e5 * 2 / 0.71 = 2e-10 here
# (measured: 1.35e-10 with ceres-energy), so 1e-10 is out of reach at this mesh.
solver: {name: ceres-energy, tolerance: 1.0e-9}
