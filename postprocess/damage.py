#!/usr/bin/python3
"""damage DIR: side view (x-z) of the concrete damage field of one run.

Writes a PNG of the final frame of DIR/fields/particles_NNNNN.h5 and one more for
each time given with --times (the nearest frame). Particles are binned on an x-z
grid of about one particle spacing; each bin shows the largest damage through the
width (y), so a crack on any y-layer is visible. Detached fragments are outlined
when DIR/fragments.csv exists and the field file has a per-particle 'fragment' id
(the solver's fragment finder: fragment number >= 1, -1 for the main body and every
particle not in a fragment; fragments.csv has one row per fragment per time).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rcpost  # noqa: E402  (first: it re-runs the script under Debian Python if numpy is missing)

import numpy as np  # noqa: E402

# fragments.csv as the solver writes it: one row per fragment per listed time.
FRAGMENT_COLUMNS = ("time_s", "fragment", "count", "mass_kg", "cx_m", "cy_m", "cz_m", "speed_mps", "rel_speed_mps")


# The particle fields a picture can show (field_writer.cpp; the two CSCM
# branches only for the CSCM concrete).
FIELDS = ("damage", "damage_ductile", "damage_brittle")


def build_parser():
    p = argparse.ArgumentParser(
        prog="damage.py",
        description="Side view (x-z) of the concrete damage field, coloured 0..1, max through the width.",
        epilog="Default output: DIR/damage_final.png and DIR/damage_t<ms>ms.png for each --times value. "
               "With --out FILE.png the final frame goes to FILE.png and the others to FILE_t<ms>ms.png. "
               "Exit code 2 on a missing or malformed input; nothing is written then.")
    p.add_argument("dir", metavar="DIR", help="run folder holding fields/particles_NNNNN.h5")
    p.add_argument("--times", type=float, nargs="+", metavar="T_MS", default=[],
                   help="also draw the frames nearest to these times (ms, simulation time)")
    p.add_argument("--out", metavar="FILE.png", default=None, help="output PNG of the final frame")
    p.add_argument("--coords", choices=("current", "initial"), default="current",
                   help="project the current positions (default; shows fragments where they went) or x0")
    p.add_argument("--field", choices=FIELDS, default="damage",
                   help="damage (the one the stress carries, default), or CSCM's two branches: damage_ductile "
                        "(crushing) or damage_brittle (cracking)")
    p.add_argument("--bin-mm", type=float, default=None,
                   help="bin size in mm (default: the lattice spacing from model.json, else estimated from x0)")
    return p


def output_names(run_dir, out, times_ms):
    if out is None:
        base, ext = os.path.join(run_dir, "damage_final"), ".png"
        stem = os.path.join(run_dir, "damage")
    else:
        base, ext = os.path.splitext(out)
        ext = ext or ".png"
        stem = base
    return base + ext, [stem + "_t%gms%s" % (t, ext) for t in times_ms]


def read_fragments(run_dir):
    """Rows of fragments.csv as columns, or None when the file does not exist."""
    path = os.path.join(run_dir, "fragments.csv")
    if not os.path.exists(path):
        return None
    return rcpost.read_csv_columns(path, required=FRAGMENT_COLUMNS, min_rows=0)


def prepare(run_dir, times_ms, coords, bin_mm, field="damage"):
    """Everything needed for the pictures, read and checked before anything is written."""
    rcpost.check_run_dir(run_dir)
    frames = rcpost.list_frames(run_dir)
    chosen = [frames[-1]]
    if times_ms:
        ftimes = np.array([rcpost.frame_time(p) for _, p in frames])
        for t in times_ms:
            chosen.append(frames[int(np.argmin(np.abs(ftimes - t * 1e-3)))])
    fragments = read_fragments(run_dir)
    name_pos = "coords" if coords == "current" else "x0"
    data = {}
    for idx, path in set(chosen):
        fr = rcpost.read_frame(path, ("x0", name_pos, field), optional=("fragment",))
        fr["path"] = path
        fr["index"] = idx
        fr["field"] = field
        d = fr["damage"] = fr[field]
        if d.min() < -1e-9 or d.max() > 1.0 + 1e-9:
            sys.stderr.write("damage: note: %s: damage outside [0, 1] (%.4g .. %.4g), clipped for the colours\n"
                             % (path, d.min(), d.max()))
        data[idx] = fr
    first = data[chosen[0][0]]
    if bin_mm:
        h = (bin_mm * 1e-3, bin_mm * 1e-3)
    else:
        h = model_spacing(run_dir) or (rcpost.estimate_spacing(first["x0"]),) * 2
    return chosen, data, fragments, name_pos, h


def model_spacing(run_dir):
    """(h_x, h_z) of the particle lattice from model.json (concrete.lattice_spacing_m or
    concrete.spacing_m) when the solver wrote it, else None."""
    model = rcpost.read_json(os.path.join(run_dir, "model.json")) or {}
    return concrete_spacing(model.get("concrete"))


def concrete_spacing(conc):
    """(h_x, h_z) from a model "concrete" block (lattice_spacing_m, else spacing_m), else None."""
    if not isinstance(conc, dict):
        return None
    lat = conc.get("lattice_spacing_m")
    try:
        if isinstance(lat, list) and len(lat) == 3 and float(lat[0]) > 0 and float(lat[2]) > 0:
            return float(lat[0]), float(lat[2])
        if float(conc.get("spacing_m", 0)) > 0:
            return (float(conc["spacing_m"]),) * 2
    except (TypeError, ValueError):
        pass
    return None


def draw(frame, name_pos, h, case, fragments):
    plt = rcpost.pyplot()
    pos = frame[name_pos]
    d = np.clip(frame["damage"], 0.0, 1.0)
    grid, (a_lo, a_hi, b_lo, b_hi) = rcpost.project_max(pos[:, 0], pos[:, 2], d, h)
    width_mm = (a_hi - a_lo) * 1e3
    height_mm = (b_hi - b_lo) * 1e3
    fig_w = 12.0
    fig_h = min(max(0.85 * fig_w * height_mm / width_mm + 1.5, 2.6), 9.0)
    fig, ax = plt.subplots(figsize=(fig_w, fig_h))
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("white")
    im = ax.imshow(np.ma.masked_invalid(grid), origin="lower", cmap=cmap, vmin=0.0, vmax=1.0,
                   extent=(a_lo * 1e3, a_hi * 1e3, b_lo * 1e3, b_hi * 1e3), interpolation="nearest", aspect="equal")
    from mpl_toolkits.axes_grid1 import make_axes_locatable
    cax = make_axes_locatable(ax).append_axes("right", size=0.15, pad=0.12)
    cb = fig.colorbar(im, cax=cax)
    cb.set_label("%s (max through width)" % frame["field"])
    n = len(d)
    title = "%s: concrete %s at t = %.3f ms (frame %05d, %s positions)" % (
        case, frame["field"].replace("_", " "), frame["time_s"] * 1e3, frame["index"], "current" if name_pos == "coords" else "initial")
    sub = "max %.3f; %d of %d particles with damage > 0.5; bin %.2f x %.2f mm" % (
        float(d.max()), int(np.sum(d > 0.5)), n, h[0] * 1e3, h[1] * 1e3)
    if fragments is not None and "fragment" in frame:
        frag = frame["fragment"].astype(int)
        sel = frag > 0  # the solver writes -1 outside fragments
        if np.any(sel):
            ax.scatter(pos[sel, 0] * 1e3, pos[sel, 2] * 1e3, s=6, facecolors="none", edgecolors="red", lw=0.5,
                       label="detached fragments: %d piece(s), %d particle(s)"
                       % (len(np.unique(frag[sel])), int(sel.sum())))
            ax.legend(loc="upper right", fontsize=8)
        last = np.asarray(fragments["time_s"], dtype=float)
        n_last = int((last == last.max()).sum()) if len(last) else 0
        sub += "; fragments.csv lists %d fragment(s) at the last time" % n_last
    ax.set_title(title + "\n" + sub, fontsize=10)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    fig.tight_layout()
    return fig


def main(argv=None):
    args = build_parser().parse_args(argv)
    if args.bin_mm is not None and not args.bin_mm > 0:
        raise rcpost.RcPostError("--bin-mm %g: must be positive" % args.bin_mm)
    chosen, data, fragments, name_pos, h = prepare(args.dir, args.times, args.coords, args.bin_mm, args.field)
    case = rcpost.case_name(args.dir)
    final_png, time_pngs = output_names(args.dir, args.out, args.times)
    if fragments is not None and "fragment" not in data[chosen[0][0]]:
        sys.stderr.write("damage: note: fragments.csv exists but %s has no particles/fragment dataset: "
                         "fragments not highlighted\n" % data[chosen[0][0]]["path"])
    jobs = [(final_png, chosen[0][0])] + [(png, idx) for png, (idx, _) in zip(time_pngs, chosen[1:])]
    figs = [(png, idx, draw(data[idx], name_pos, h, case, fragments)) for png, idx in jobs]
    for png, idx, fig in figs:
        rcpost.save_figure(fig, png)
        print("damage: wrote %s (frame %05d, t = %.3f ms)" % (png, idx, data[idx]["time_s"] * 1e3))
    return 0


if __name__ == "__main__":
    sys.exit(rcpost.run_cli("damage", main))
