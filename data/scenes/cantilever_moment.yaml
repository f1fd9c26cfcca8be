# Pure bending roll-up: a clamped cantilever of length 1 along x with an end moment
# M = pi about z. Frame: d_3 = [1, 0, 0], d_1 = [0, 1, 0], d_2 = d_3 x d_1 = [0, 0, 1], so the
# moment bends about d_2 (EI = 1). Exact solution: a circle of radius EI / M = 1 / pi, the tip
# turned by L M / EI = pi (half a turn), at [0, 2 / pi, 0].
name: cantilever-moment
beams:
  - id: b1
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}
    direction: [1, 0, 0]
    normal: [0, 1, 0]
support: {type: clamp}
loads:
  - {type: tip_moment, beam: b1, value: [0, 0, 3.14159265358979]}
