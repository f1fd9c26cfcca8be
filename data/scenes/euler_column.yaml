# Euler buckling of a clamped column: a unit compressive tip force (so that the critical load
# factor is the critical load). With EA = GA the shear and axial corrections of the Reissner
# beam cancel and P_cr = pi^2 EI / (4 L^2) = 2.4674 exactly for this model; EI2 = 2 EI1 makes
# the in-plane mode (about d1 = z) the first.
#   jointbench critical data/scenes/euler_column.yaml --json out.json
#   jointbench path data/scenes/euler_column.yaml --to 3.0 --steps 30 --imperfection 1e-3
name: euler-column
beams:
  - id: column
    length: 1.0
    elements: 32
    section: {EA: 1.0e4, GA: 1.0e4, EI1: 1.0, EI2: 2.0, GJ: 1.0}
    direction: [1, 0, 0]
support: {type: clamp}
loads:
  - {type: tip_force, beam: column, value: [-1.0, 0, 0]}
solver: {name: ceres-energy, tolerance: 1.0e-9}
