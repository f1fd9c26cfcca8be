# Critical loads (jointbench critical inside the harness): Euler, Reissner (finite shear and
# axial stiffness) and spring-hinged columns, and the elastica beyond buckling.
#   jointbench run data/suites/buckling.yaml --out results/buckling
name: buckling
cases: [euler-column, euler-column-reissner, spring-hinged-column, elastica-30, elastica-90,
        elastica-150]
solvers: [ceres-energy]
meshes: [8, 16, 32, 64, 128]
tolerances: [1.0e-9]
