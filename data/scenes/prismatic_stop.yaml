# Two beams along x joined by a prismatic joint sliding along x (30)-(34): spring
# kappa = 50 and stop |slide| <= 0.01. The axial tip force 1 alone would slide the joint by
# F / kappa = 0.02, so the stop is active and the slide is the bound, 0.01.
name: prismatic-stop
beams:
  - id: b1
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    direction: [1, 0, 0]
  - id: b2
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    rotation: identity
support: {type: clamp}
joints:
  - {type: prismatic, axis: [1, 0, 0], kappa: 50.0, bound: 0.01, convected: false}
loads:
  - {type: tip_force, beam: b2, value: [1.0, 0, 0]}
