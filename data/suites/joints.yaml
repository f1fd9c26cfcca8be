# Jointed chains with closed forms or shooting references, with both Ceres solvers and LM vs
# dogleg: the cost of a joint model at equal accuracy.
#   jointbench run data/suites/joints.yaml --out results/joints --jobs 2
name: joints
cases: [rigid-links-pivot-cosine, rigid-links-pivot-linear, pivot-spring-end-moment,
        prismatic-stop-inactive, prismatic-stop-active, cylindrical-joint]
solvers:
  - ceres-energy
  - {name: ceres-energy, trust_region: dogleg}
  - ceres-equilibrium
meshes: [8, 16, 32, 64, 128]
tolerances: [1.0e-6, 1.0e-9]
repetitions: 3
warmup: true
max_seconds: 30
