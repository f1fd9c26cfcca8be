#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Draw one solved shape: the JSON of `jointbench solve --json` (and `solve --plot OUT`).

    /usr/bin/python3 paper/plot_shape.py SOLUTION.json REFERENCE.json|- OUT.png|pdf

REFERENCE.json is the same scene solved with `--load-factor 0` (drawn dashed); `-` means none.
Planar chains (all z = 0) get one x-y view, others the x-y and x-z views (paper/shapes.py).
Exit 0 on success, 2 on bad input or a missing python3-matplotlib.
"""
import os
import sys


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        sys.stderr.write("plot_shape.py: needs Debian's python3-matplotlib "
                         "(apt-get install python3-matplotlib, or tools/install-deps.sh)\n")
        return 2
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import shapes

    solution_path, reference_path, out = argv[1:]
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".png", ".pdf"):
        sys.stderr.write(f"{out}:0: output must end in .png or .pdf\n")
        return 2
    try:
        solution = shapes.read_solution(solution_path)
        reference = None if reference_path == "-" else shapes.read_solution(reference_path)
        for s, p in ((solution, solution_path), (reference, reference_path)):
            if s is not None and not s.get("beams"):
                raise ValueError(f"{p}: no 'beams' (expected the JSON of jointbench solve)")
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write(f"plot_shape.py: cannot read a solution: {e}\n")
        return 2
    shapes.plot_solution(solution, reference, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
