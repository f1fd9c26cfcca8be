# SPDX-License-Identifier: MIT
"""Drawing solved shapes of a chain: the JSON of `jointbench solve --json` (docs/design.md, outputs).

A solution is the parsed JSON: beams[i].nodes (the centreline, [[x, y, z], ...]) and
joints[k], joint k between beam k and beam k + 1: its state (type, angle, slide, at_bound and
the type's own values such as angle1, angle2) and its drawing hints `draw`: {kind, axes (world
components at the state), values (the names of the state values to annotate)}. The reference
configuration is the same scene solved with `--load-factor 0`.

    draw_chain(ax, solution, view=(0, 1), reference=None)   one view of a chain on an axes
    plot_solution(solution, reference, out)                 a figure file: one view when the
                                                            chain is planar in x-y, else x-y and
                                                            x-z side by side
Joints are drawn from their `draw.kind` alone, whatever their type, as parts joined by "+":
`pivot` an open circle at the parent's end; `sleeve` a short thick segment along the slide
(from the parent's end to the child's start, at least SLEEVE_FRACTION of the drawing long so
that a small slide stays visible); `cross` the two axes of a universal joint, arms of
CROSS_FRACTION of the drawing through the joint; `ball` a filled circle; `rigid` a small filled
diamond; any other kind a star. A filled square marks a joint at its stop (`at_bound`). The
state values named in `draw.values` are written in the upper right corner (angle* as φ in rad,
slide* as δ). Everything is black and grey with line styles, readable in greyscale.
"""
import json
import math
import os

import numpy as np

from style import DOUBLE as DOUBLE_COLUMN, SINGLE as SINGLE_COLUMN, plt  # matplotlib for print

AXIS_NAMES = "xyz"
PLANAR_FRACTION = 1e-6   # out-of-plane spread below this fraction of the extent: planar
SLEEVE_FRACTION = 0.1    # the shortest sleeve drawn, as a fraction of the chain's extent
CROSS_FRACTION = 0.08    # the length of a cross's arms, as a fraction of the chain's extent
LEGEND = {"pivot": "pivot", "sleeve": "slide sleeve", "cross": "cross (two axes)",
          "ball": "ball", "stop": "stop reached"}


def read_solution(path):
    with open(path) as f:
        return json.load(f)


def beam_nodes(solution):
    return [np.asarray(b["nodes"], dtype=float) for b in solution["beams"]]


def extent(solutions):
    pts = np.vstack([n for s in solutions if s for n in beam_nodes(s)])
    return max(float(np.max(pts.max(axis=0) - pts.min(axis=0))), 1e-300)


def is_planar_xy(solutions):
    """True when every node of every solution has |z| below PLANAR_FRACTION of the extent."""
    scale = extent(solutions)
    return all(np.all(np.abs(n[:, 2]) <= PLANAR_FRACTION * scale)
               for s in solutions if s for n in beam_nodes(s))


def tip_rotation(solution, beam=-1):
    """The angle [rad] between the tip's d_3 and the first beam's reference axis x, in x-y."""
    d3 = solution["beams"][beam]["tip"]["directors"][2]
    return math.atan2(d3[1], d3[0])


def draw_hints(joint):
    """The joint's drawing hints: its kind's parts, its axes (world), the values to annotate."""
    draw = joint.get("draw") or {}
    kind = draw.get("kind") or joint.get("type", "")
    axes = [np.asarray(a, dtype=float) for a in draw.get("axes", [])]
    return kind.split("+"), axes, list(draw.get("values", []))


def slide_direction(parent, child, axis=None):
    """Unit vector of the sleeve: parent end -> child start, else the slide axis, else the
    parent's end tangent."""
    gap = child[0] - parent[-1]
    if np.linalg.norm(gap) > 1e-12 * max(1.0, np.linalg.norm(parent[-1])):
        return gap / np.linalg.norm(gap)
    if axis is not None and np.linalg.norm(axis) > 0:
        return axis / np.linalg.norm(axis)
    t = parent[-1] - parent[-2]
    return t / np.linalg.norm(t)


def draw_joint(ax, joint, parent, child, view, scale, style):
    """One joint between the nodes of its parent and child beams, projected on view=(i, j)."""
    i, j = view
    parts, axes, _ = draw_hints(joint)
    legend = style["legend"]
    p = parent[-1]
    half = max(0.5 * SLEEVE_FRACTION * scale - 0.5 * np.linalg.norm(child[0] - parent[-1]), 0.0)
    u = slide_direction(parent, child, axes[-1] if "sleeve" in parts and axes else None)
    for part in sorted(parts, key=lambda q: q != "sleeve"):  # a sleeve under the rest
        if part == "sleeve":
            seg = np.array([p - half * u, child[0] + half * u])
            ax.plot(seg[:, i], seg[:, j], color=style["sleeve"], lw=5, solid_capstyle="butt",
                    zorder=3, label=LEGEND["sleeve"] if legend else None)
        elif part == "pivot":
            ax.plot([p[i]], [p[j]], "o", ms=5.5, mfc="white", mec="k", mew=1.0, zorder=4,
                    label=LEGEND["pivot"] if legend else None)
        elif part == "cross":
            arm = 0.5 * CROSS_FRACTION * scale
            for k, a in enumerate(axes[:2]):
                seg = np.array([p - arm * a, p + arm * a])
                ax.plot(seg[:, i], seg[:, j], color="k", lw=1.6, solid_capstyle="round",
                        zorder=4, label=LEGEND["cross"] if legend and k == 0 else None)
            ax.plot([p[i]], [p[j]], "o", ms=2.5, mfc="white", mec="k", mew=0.8, zorder=5)
        elif part == "ball":
            ax.plot([p[i]], [p[j]], "o", ms=5.5, mfc="0.3", mec="k", zorder=4,
                    label=LEGEND["ball"] if legend else None)
        elif part == "rigid":
            ax.plot([p[i]], [p[j]], "D", ms=3, mfc="k", mec="k", zorder=4)
        else:
            ax.plot([p[i]], [p[j]], "*", ms=5, mfc="white", mec="k", zorder=4,
                    label=part if legend else None)
    if joint.get("at_bound"):
        q = child[0] + half * u  # the sleeve's far end
        ax.plot([q[i]], [q[j]], "s", ms=3.5, mfc="k", mec="k", zorder=5,
                label=LEGEND["stop"] if legend else None)


def value_text(name, value):
    """'φ = 0.123 rad' for angle*, 'δ = 0.01' for slide*, else 'name = value'."""
    for prefix, symbol, fmt, unit in (("angle", "φ", ".3f", " rad"), ("slide", "δ", ".4g", "")):
        if name.startswith(prefix):
            return f"{symbol}{name[len(prefix):]} = {value:{fmt}}{unit}"
    return f"{name} = {value:.4g}"


def joint_text(joint):
    """The joint's state values named in its drawing hints, '(stop)' at a bound."""
    _, _, names = draw_hints(joint)
    parts = [value_text(n, joint[n]) for n in names if n in joint]
    return (", ".join(parts) or joint["type"]) + (" (stop)" if joint.get("at_bound") else "")


def draw_chain(ax, solution, view=(0, 1), reference=None, label=None, line="-", grey="k",
               joints=True, scale=None, annotate=True, unit=" [scene length unit]"):
    """Centreline of every beam (solid, or `line`), its joints, the reference dashed."""
    i, j = view
    nodes = beam_nodes(solution)
    scale = scale or extent([solution, reference])
    if reference:
        for k, n in enumerate(beam_nodes(reference)):
            ax.plot(n[:, i], n[:, j], "--", color="0.55", lw=0.9,
                    label="reference (load factor 0)" if k == 0 else None)
    for k, n in enumerate(nodes):
        ax.plot(n[:, i], n[:, j], linestyle=line, color=grey, lw=1.3,
                label=label if k == 0 else None)
    if joints:
        seen = set()
        for k, jt in enumerate(solution.get("joints", [])):
            style = {"sleeve": "0.45", "legend": jt["type"] not in seen}
            draw_joint(ax, jt, nodes[k], nodes[k + 1], view, scale, style)
            seen.add(jt["type"])
        if annotate and solution.get("joints"):
            text = "\n".join(f"joint {k + 1}: {joint_text(jt)}"
                             for k, jt in enumerate(solution["joints"]))
            ax.text(0.97, 0.95, text, transform=ax.transAxes, ha="right", va="top", fontsize=5.5,
                    bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": "0.7", "lw": 0.4},
                    zorder=6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"{AXIS_NAMES[i]}{unit}", fontsize=7)
    ax.set_ylabel(f"{AXIS_NAMES[j]}{unit}", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.grid(True, lw=0.3)


def dedupe_legend(ax, **kwargs):
    handles, labels = ax.get_legend_handles_labels()
    seen = {}
    for h, l in zip(handles, labels):
        seen.setdefault(l, h)
    if seen:
        ax.legend(list(seen.values()), list(seen.keys()), **kwargs)


def figure_for(solution, reference=None, title=None):
    """A figure of one solved chain: one x-y view when planar, else the x-y and x-z views."""
    planar = is_planar_xy([solution, reference])
    views = [(0, 1)] if planar else [(0, 1), (0, 2)]
    width = SINGLE_COLUMN if planar else DOUBLE_COLUMN
    fig, axes = plt.subplots(1, len(views), figsize=(width, 2.8), squeeze=False)
    scale = extent([solution, reference])
    for ax, v in zip(axes.flat, views):
        draw_chain(ax, solution, view=v, reference=reference, label="solved", scale=scale)
        ax.set_title(f"{AXIS_NAMES[v[0]]}-{AXIS_NAMES[v[1]]} view", fontsize=7)
    dedupe_legend(axes.flat[0], fontsize=6, loc="best")
    status = solution.get("solver", {})
    fig.suptitle(title or f"{solution.get('scene', '')}: {status.get('name', '')} "
                 f"{status.get('status', '')}, load factor {solution.get('load_factor', 1):g}",
                 fontsize=8)
    fig.tight_layout()
    return fig


def save_atomically(fig, out, dpi=300):
    """Write the figure to out (format from its extension) through a temporary file."""
    ext = os.path.splitext(out)[1].lstrip(".").lower() or "png"
    fig.savefig(out + ".tmp", format=ext, dpi=dpi, bbox_inches="tight")
    os.replace(out + ".tmp", out)  # atomic: never a half-written figure


def plot_solution(solution, reference, out):
    fig = figure_for(solution, reference)
    save_atomically(fig, out)
    plt.close(fig)
