# The jointed example scenes verified by their manufactured solutions (docs/cli.md#verify), with
# the default solver, plain and extrapolated: `jointbench run data/suites/verify.yaml`. The
# summary fits each scene's order (expected 2, and 4 for newton-rtr+extrapolate); `case` is
# verify:PATH.
name: verify
verify: [../scenes/two_link_pivot.yaml, ../scenes/ball_chain.yaml, ../scenes/cylindrical.yaml,
         ../scenes/prismatic_stop.yaml]
solvers: [newton-rtr, {name: newton-rtr, extrapolate: true}]
meshes: [8, 16, 32]
tolerances: [1.0e-12]
