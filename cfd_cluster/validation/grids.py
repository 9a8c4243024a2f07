#!/usr/bin/python3
"""Grid node files for the CFD hover cases, all derived from the benchmark
grid data/bench/hover_4ft_grid_nodes.txt (72 x 72 x 72 cells, 4 ft core,
the OpenFOAM peer's graded grid):

  refined N      every axis remapped to N cells: the benchmark's node
                 coordinates as a function of the (fractional) node index,
                 sampled at N + 1 points (monotone cubic interpolation), so
                 the core stays uniform at 4 ft * 72 / N and the far-field
                 grading keeps its shape; the rotor plane (z = 0) stays at
                 the centre of a cell layer and x = y = 0 on a node.
  extended L     the benchmark grid continued outward to +-L ft on every
                 axis, each side with the ratio of its last two cells.
  ground H       the z axis cut at the ground, H ft below the rotor plane:
                 a node at z = -H exactly (the domain's z_min face is the
                 ground), uniform cells of the core spacing from there up,
                 the benchmark's z nodes above the core.

Options (before the kind): --extend L applies "extended L" first (the base
of "refined" and "ground"), --refine N remaps that base to N cells per
benchmark axis of 72 (for "ground": the refined z spacing from the ground),
--grow L continues the refined grid outward to +-L ft with cells growing by
GROWTH (1.1, the solver's max_stretch_ratio) from its last ones: a finer
core in a larger domain without refining the far field as well.

  /usr/bin/python3 cfd_cluster/validation/grids.py refined 104 OUT.txt
  /usr/bin/python3 cfd_cluster/validation/grids.py extended 500 OUT.txt
  /usr/bin/python3 cfd_cluster/validation/grids.py --extend 500 ground 19.59 OUT.txt
  /usr/bin/python3 cfd_cluster/validation/grids.py --grow 500 refined 144 OUT.txt
  /usr/bin/python3 cfd_cluster/validation/grids.py --refine 144 --grow 500 ground 19.59 OUT.txt
"""
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BENCH = os.path.join(ROOT, "data", "bench", "hover_4ft_grid_nodes.txt")
FT = 0.3048


def read_nodes(path=BENCH):
    with open(path) as f:
        rows = [l for l in f if l.strip() and not l.startswith("#")]
    ax = [np.array([float(v) for v in r.split()]) for r in rows]
    if len(ax) == 2:
        ax.insert(1, ax[0])
    return ax


def write_nodes(path, axes, comment):
    with open(path, "w") as f:
        for line in comment.splitlines():
            f.write(f"# {line}\n")
        for name, a in zip("xyz", axes):
            f.write(f"# {name} nodes, {len(a) - 1} cells\n")
            f.write(" ".join(f"{v:.5f}" for v in a) + "\n")


def pchip(xk, yk, x):
    """Monotone cubic (Fritsch-Carlson) interpolation of yk(xk) at x."""
    h = np.diff(xk)
    d = np.diff(yk) / h
    m = np.zeros_like(yk)
    for i in range(1, len(yk) - 1):
        if d[i - 1] * d[i] > 0:
            w1, w2 = 2 * h[i] + h[i - 1], h[i] + 2 * h[i - 1]
            m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i])
    m[0], m[-1] = d[0], d[-1]
    i = np.clip(np.searchsorted(xk, x) - 1, 0, len(h) - 1)
    t = (x - xk[i]) / h[i]
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    return h00 * yk[i] + h10 * h[i] * m[i] + h01 * yk[i + 1] + h11 * h[i] * m[i + 1]


def remap(a, n, anchor):
    """Axis a (nodes) remapped to n cells; `anchor` (a fractional old node
    index) maps to the nearest index of the same kind (integer: a node,
    half-integer: a cell centre), piecewise-linearly in index space."""
    old = len(a) - 1
    half = anchor % 1.0
    new_anchor = round(anchor * n / old - half) + half
    s = np.arange(n + 1, dtype=float)
    s_old = np.where(s <= new_anchor, s * anchor / new_anchor, anchor + (s - new_anchor) * (old - anchor) / (n - new_anchor))
    out = pchip(np.arange(old + 1, dtype=float), a, s_old)
    out[0], out[-1] = a[0], a[-1]
    return out


def refined(n, base=None):
    """Every axis of `base` (default the benchmark grid) remapped by the
    factor n / 72 in cell count."""
    x, y, z = base if base is not None else read_nodes()
    out = []
    for a in (x, y, z):
        anchor = float(np.interp(0.0, a, np.arange(len(a))))  # x, y: a node; z: a cell centre (the rotor plane)
        cells = int(round((len(a) - 1) * n / 72.0))
        out.append(remap(a, cells, anchor))
    return out


GROWTH = 1.1


def extend_side(a, target, low, growth=None):
    """Side `low` of axis a continued to `target` (m), each added cell the
    last one times `growth` (default: the ratio of the side's last two)."""
    a = list(a)
    if low:
        w, r = a[1] - a[0], growth or (a[1] - a[0]) / (a[2] - a[1])
        while a[0] > target:
            w *= r
            a.insert(0, a[0] - w)
        return a
    w, r = a[-1] - a[-2], growth or (a[-1] - a[-2]) / (a[-2] - a[-3])
    while a[-1] < target:
        w *= r
        a.append(a[-1] + w)
    return a


def extend_axis(a, half_ft, growth=None):
    L = half_ft * FT
    n0 = len(a)
    lo = extend_side(a, -L, True, growth)
    added_lo = len(lo) - n0
    both = np.array(extend_side(lo, L, False, growth))
    added_hi = len(both) - len(lo)
    # The last added cell on each side overshoots: scale the added cells
    # so the faces end on -L and +L exactly.
    if added_lo:
        first = both[added_lo]
        both[:added_lo] = first + (both[:added_lo] - first) * (first + L) / (first - both[0])
    if added_hi:
        last = both[-added_hi - 1]
        both[-added_hi:] = last + (both[-added_hi:] - last) * (L - last) / (both[-1] - last)
    return both


def extended(half_ft):
    return [extend_axis(a, half_ft) for a in read_nodes()]


def ground(h_ft, base=None):
    """z from the ground at -h_ft up: uniform cells of the core spacing,
    then the base grid's z nodes above its core."""
    x, y, z = base if base is not None else read_nodes()
    w = np.diff(z)
    h = float(np.min(w))
    core = np.abs(w - h) < 1e-6 * h
    top = z[np.max(np.nonzero(core)[0]) + 1]  # top face of the uniform core
    g = -h_ft * FT
    n = int(round((top - g) / h))
    zz = list(g + (top - g) * np.arange(n + 1) / n)
    zz += [v for v in z if v > top + 1e-9]
    return [x, y, np.array(zz)]


def grown(axes, half_ft):
    return [extend_axis(a, half_ft, GROWTH) for a in axes]


def make(kind, arg, extend=None, refine=None, grow=None):
    """The node lists of one grid (see the module doc)."""
    base = extended(extend) if extend else None
    if kind == "extended":
        return extended(arg)
    if kind == "refined":
        out = refined(int(arg), base)
        return grown(out, grow) if grow else out
    if refine:
        base = refined(int(refine), base)
    if grow:
        base = grown(base if base is not None else read_nodes(), grow)
    return ground(arg, base)


def main():
    args = sys.argv[1:]
    opts = {}
    while args and args[0] in ("--extend", "--refine", "--grow"):
        opts[args[0][2:]] = float(args[1])
        args = args[2:]
    if len(args) != 3 or args[0] not in ("refined", "extended", "ground"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    kind, arg, out = args[0], float(args[1]), args[2]
    axes = make(kind, arg, opts.get("extend"), opts.get("refine"), opts.get("grow"))
    cmd = " ".join(sys.argv[1:-1])
    note = (f"Derived from the benchmark grid data/bench/hover_4ft_grid_nodes.txt by\n"
            f"cfd_cluster/validation/grids.py {cmd}; nodes in m.")
    write_nodes(out, axes, note)
    cells = np.prod([len(a) - 1 for a in axes])
    print(f"{out}: {' x '.join(str(len(a) - 1) for a in axes)} = {cells:,} cells; "
          f"smallest widths {', '.join(f'{np.min(np.diff(a)) / FT:.3f}' for a in axes)} ft; "
          f"largest ratio {max(np.max(np.maximum(np.diff(a)[1:] / np.diff(a)[:-1], np.diff(a)[:-1] / np.diff(a)[1:])) for a in axes):.4f}")


if __name__ == "__main__":
    main()
