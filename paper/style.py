# SPDX-License-Identifier: MIT
"""What every figure shares: matplotlib set up for print (Agg, TrueType fonts, 300 dpi), the
column widths, a greyscale style per method (marker, line style, grey level: never colour
alone) and the atomic save of a figure as DIR/figures/NAME.pdf and NAME.png."""
import math
import os
import sys

try:
    import matplotlib
except ImportError:
    sys.stderr.write("paper/: needs Debian's python3-matplotlib "
                     "(apt-get install python3-matplotlib, or tools/install-deps.sh)\n")
    sys.exit(2)

matplotlib.use("Agg")
matplotlib.rcParams["pdf.fonttype"] = 42  # TrueType (Type 42) fonts embedded
matplotlib.rcParams["ps.fonttype"] = 42
matplotlib.rcParams["font.size"] = 7
matplotlib.rcParams["axes.titlesize"] = 7
matplotlib.rcParams["axes.labelsize"] = 7
matplotlib.rcParams["xtick.labelsize"] = 6
matplotlib.rcParams["ytick.labelsize"] = 6
matplotlib.rcParams["legend.fontsize"] = 6
import matplotlib.pyplot as plt  # noqa: E402

SINGLE, DOUBLE = 3.5, 7.0  # column widths [in]
DPI = 300
MARKERS = "osD^v<>pXh*"
LINES = ["-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1))]
GREYS = ["0.0", "0.35", "0.55", "0.2", "0.45", "0.65"]


SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079")


def power_of_ten(v, _pos=None):
    """A tick label m·10^k in plain text (Unicode superscripts): no mathtext, fast to lay out."""
    if v <= 0:
        return ""
    k = math.floor(math.log10(v) + 1e-9)
    m = v / 10 ** k
    power = "10" + str(k).translate(SUPERSCRIPT)
    return power if abs(m - 1) < 1e-6 else f"{m:.0f}·{power}"


def log_axis(axis, most=7):
    """Decade ticks (at most `most` labelled; 1, 2, 5 per decade on a range under two
    decades), labels in plain text, no minor ticks. Call it after the limits are set."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullLocator
    lo, hi = sorted(axis.get_view_interval())
    short = lo > 0 and math.log10(hi / lo) < 2
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0) if short else (1.0,),
                                      numticks=most))
    axis.set_major_formatter(FuncFormatter(power_of_ten))
    axis.set_minor_locator(NullLocator())


def method_style(k):
    """Marker, line style, grey and fill of the k-th method: distinct without colour."""
    return {"marker": MARKERS[k % len(MARKERS)], "linestyle": LINES[k % len(LINES)],
            "color": GREYS[k % len(GREYS)],
            "markerfacecolor": "none" if (k // len(LINES)) % 2 == 0 else GREYS[k % len(GREYS)]}


def save(fig, folder, name, written=None):
    """DIR/figures/NAME.pdf and NAME.png, each through a temporary file and os.replace."""
    for ext in ("pdf", "png"):
        final = os.path.join(folder, "figures", f"{name}.{ext}")
        fig.savefig(final + ".tmp", format=ext, dpi=DPI, bbox_inches="tight")
        os.replace(final + ".tmp", final)  # atomic: never a half-written figure
        if written is not None:
            written.append(f"{name}.{ext}")
    plt.close(fig)
