# SPDX-License-Identifier: MIT
# Two stiff beams of length 1 along x, clamped at the origin, joined by the plug-in joint
# `cubic-pivot` (moment k1 phi + k3 phi^3) about the out-of-plane director (world z), under a
# dead tip force [0, -1, 0]. The beams are nearly rigid links (EI = 1e7), so the joint angle
# solves k1 phi + k3 phi^3 = -F L cos(phi): phi = -0.54085 (README.md).
# `plugins:` paths are relative to this file's folder: the plug-in as README.md builds it.
name: cubic-pivot
plugins: [build/libjointbench_cubic_pivot.so]
beams:
  - id: b1
    length: 1.0
    elements: 8
    section: {EA: 1.0e9, GA: 1.0e9, EI: 1.0e7, GJ: 1.0e7}
    direction: [1, 0, 0]
  - id: b2
    length: 1.0
    elements: 8
    section: {EA: 1.0e9, GA: 1.0e9, EI: 1.0e7, GJ: 1.0e7}
support: {type: clamp}
joints:
  - {type: cubic-pivot, axis: 1, k1: 1.0, k3: 2.0}
loads:
  - {type: tip_force, beam: b2, value: [0, -1.0, 0]}
solver: {name: newton-rtr, tolerance: 1.0e-10}
