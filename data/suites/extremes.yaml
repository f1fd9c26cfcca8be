# The extremes, every solver with its default options: slenderness EA L^2/EI to
# 1e10, roll-ups to four turns (both kinematics), pivot stiffness 1e-8 ... 1e8 EI/L (both laws),
# slide stops from 1e-9 to none, pulled onto and pushed against, tip loads to P L^2/EI = 100,
# compression at 0.99 and 1.01 of the critical load, shear-soft columns (GA L^2/EI = 1, 8, 1e3)
# at 1.05 and 3 times theirs, tolerances to 1e-14, N = 32 and 1024 per
# beam (to 1e5: the Scale benchmark, docs/performance.md). The scenes are written by
# tools/extreme-scenes.py; their error is the tip against the shooting reference of the same
# scene (scene_reference: shooting). The cases add closed forms at the extremes.
#   jointbench run data/suites/extremes.yaml --out results/extremes
#   /usr/bin/python3 tools/extremes-table.py results/extremes > docs/extremes-table.md
name: extremes
cases: [pure-bending-two-turns, pure-bending-one-turn-helicoidal, elastica-150,
        cantilever-tip-load-5, prismatic-stop-active, shear-soft-ga1-at1.05, shear-soft-ga1-at3,
        shear-soft-ga8-at1.05, shear-soft-ga8-at3, shear-soft-ga1000-at1.05,
        shear-soft-ga1000-at3]
scenes:
  - ../extremes/slender-1e06.yaml
  - ../extremes/slender-1e08.yaml
  - ../extremes/slender-1e10.yaml
  - ../extremes/turns-1.yaml
  - ../extremes/turns-1-h.yaml
  - ../extremes/turns-2.yaml
  - ../extremes/turns-2-h.yaml
  - ../extremes/turns-4.yaml
  - ../extremes/turns-4-h.yaml
  - ../extremes/pivot-1e-08-cosine.yaml
  - ../extremes/pivot-1e-08-linear.yaml
  - ../extremes/pivot-1e-04-cosine.yaml
  - ../extremes/pivot-1e-04-linear.yaml
  - ../extremes/pivot-1e04-cosine.yaml
  - ../extremes/pivot-1e04-linear.yaml
  - ../extremes/pivot-1e08-cosine.yaml
  - ../extremes/pivot-1e08-linear.yaml
  - ../extremes/stop-1e-09-pull.yaml
  - ../extremes/stop-1e-09-push.yaml
  - ../extremes/stop-1e-03-pull.yaml
  - ../extremes/stop-1e-03-push.yaml
  - ../extremes/stop-none-pull.yaml
  - ../extremes/stop-none-push.yaml
  - ../extremes/tip-10.yaml
  - ../extremes/tip-100.yaml
  - ../extremes/column-0.99.yaml
  - ../extremes/column-1.01.yaml
scene_reference: shooting
meshes: [32, 1024]
tolerances: [1.0e-10, 1.0e-14]
repetitions: 1
max_seconds: 20
