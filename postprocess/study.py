#!/usr/bin/python3
"""study RESULTS_DIR: the tables and figures of the eccentric-impact program (SPEC.md 3 and 4).

RESULTS_DIR holds one folder per case named by the case (S2C45E0 ... S4C55E3, S4C35S1 ...
S4C45S3), each written by rcimpact. Writes into OUTDIR (default RESULTS_DIR/study):

  study.md               every table below, the figures, missing cases and files, the rules
  study_cases.csv        per case: status, geometry, F1, Tp, V_n, V_f, M_n, M_f, R_V, R_M,
                         A_V,n, E_n, E_f, Ebar_n, Ebar_f, R_E, A_E,n, fragments
  study_matched.csv      per pair k: V_full, V_ref, dV, M_full, M_ref, dM
  study_envelopes.csv    per case and section: x, s, side, envelopes of |V_z| and |M_y|
  study_profiles.csv     the matched profiles against s (reference other half mirrored)
  fig_pulse.png, fig_indicators.png, fig_energy.png        trends against e, a panel per branch
  fig_envelopes_velocity.png, fig_envelopes_strength.png   envelopes along the beam
  fig_matched_k1.png ... fig_matched_k3.png                 profiles of each pair against s
  fig_damage_<Ek>_<Sk>.png                                  paired damage fields, final frame

The computations are in rcstudy.py (definitions and side rules in its docstring).
"""
import argparse
import csv
import io
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rcpost  # noqa: E402
import rcstudy  # noqa: E402

import numpy as np  # noqa: E402


def build_parser():
    p = argparse.ArgumentParser(
        prog="study.py",
        description="Tables (Markdown, CSV) and figures (PNG) of the eccentric-impact study from a folder of "
                    "case folders: F1 and Tp, sectional shear and moment envelopes after t_s, V_n, V_f, M_n, "
                    "M_f, R_V, R_M, A_V,n, energy per unit length Ebar_n, Ebar_f, R_E, A_E,n, the matched "
                    "comparison with the short-span references and the paired damage fields.",
        epilog="Cases missing or not completed (run.json status) are listed and left out; what their "
               "absence leaves computable is computed. On a symmetric beam (E0, Sk) the shorter-span side "
               "n is the side toward which the eccentric cases of the same v, f'c are shifted. "
               "Exit code 2 on a malformed input file (one line naming it); nothing is written then.")
    p.add_argument("results", metavar="RESULTS_DIR", help="folder holding the case folders (RESULTS_DIR/S4C45E2, ...)")
    p.add_argument("--out", metavar="OUTDIR", default=None, help="output folder (default RESULTS_DIR/study)")
    p.add_argument("--ts", type=float, default=rcstudy.T_S_DEFAULT, metavar="SECONDS",
                   help="t_s: the envelopes skip the first t_s after impact onset (default %g s, SPEC.md 4)"
                        % rcstudy.T_S_DEFAULT)
    p.add_argument("--include-incomplete", action="store_true",
                   help="also use cases whose run.json status is not 'completed' (or that have no run.json)")
    p.add_argument("--no-figures", action="store_true", help="tables only")
    return p


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------
def _scale(v, f):
    return None if v is None else v * f


def case_rows(study):
    rows = []
    for name in rcstudy.program_cases():
        c, ind = study.cases[name], study.ind[name]
        g = c.geom
        status = "missing" if not c.present else c.status
        row = {"case": name, "kind": c.info["kind"], "v_mps": c.info["v"], "fc_MPa": c.info["fc"],
               "level": c.info["k"], "status": status, "used": c.used,
               "e_mm": _scale(g.eccentricity, 1e3) if g else None,
               "x_impact_mm": _scale(g.x_impact, 1e3) if g else None,
               "a_n_mm": _scale(ind["a_n"], 1e3), "a_f_mm": _scale(ind["a_f"], 1e3),
               "near_side": ind["near_side"], "near_side_rule": ind["near_side_rule"],
               "F1_kN": c.pulse["F1_kN"] if c.pulse else None, "Tp_ms": c.pulse["Tp_ms"] if c.pulse else None,
               "Tp_truncated": c.pulse["Tp_truncated"] if c.pulse else None,
               "onset_ms": c.pulse["onset_time_ms"] if c.pulse else None,
               "t_from_ms": _scale(ind["t_from_s"], 1e3),
               "V_n_kN": _scale(ind["V_n"], 1e-3), "V_f_kN": _scale(ind["V_f"], 1e-3),
               "x_V_n_mm": _scale(ind["x_V_n"], 1e3), "x_V_f_mm": _scale(ind["x_V_f"], 1e3),
               "M_n_kNm": _scale(ind["M_n"], 1e-3), "M_f_kNm": _scale(ind["M_f"], 1e-3),
               "x_M_n_mm": _scale(ind["x_M_n"], 1e3), "x_M_f_mm": _scale(ind["x_M_f"], 1e3),
               "R_V": ind["R_V"], "R_M": ind["R_M"], "A_Vn": ind.get("A_Vn"),
               "E_n_J": ind["E_n"], "E_f_J": ind["E_f"], "Ebar_n_Jpm": ind["Ebar_n"], "Ebar_f_Jpm": ind["Ebar_f"],
               "R_E": ind["R_E"], "A_En": ind.get("A_En"),
               "fragments": c.fragments["count"] if c.fragments else None,
               "fragment_mass_kg": c.fragments["mass_kg"] if c.fragments else None,
               "missing_files": " ".join(c.missing), "notes": " | ".join(c.notes)}
        rows.append(row)
    return rows


CASE_FIELDS = ["case", "kind", "v_mps", "fc_MPa", "level", "status", "used", "e_mm", "x_impact_mm", "a_n_mm",
               "a_f_mm", "near_side", "near_side_rule", "F1_kN", "Tp_ms", "Tp_truncated", "onset_ms", "t_from_ms",
               "V_n_kN", "V_f_kN", "x_V_n_mm", "x_V_f_mm", "M_n_kNm", "M_f_kNm", "x_M_n_mm", "x_M_f_mm", "R_V",
               "R_M", "A_Vn", "E_n_J", "E_f_J", "Ebar_n_Jpm", "Ebar_f_Jpm", "R_E", "A_En", "fragments",
               "fragment_mass_kg", "missing_files", "notes"]


def matched_rows(study):
    rows = []
    for m in study.matched:
        rows.append({"pair": m["pair"], "k": m["k"], "full": m["full"], "reference": m["reference"],
                     "a_n_mm": _scale(m["a_n"], 1e3),
                     "V_full_kN": _scale(m["V_full"], 1e-3), "V_ref_kN": _scale(m["V_ref"], 1e-3),
                     "dV_kN": _scale(m["dV"], 1e-3), "M_full_kNm": _scale(m["M_full"], 1e-3),
                     "M_ref_kNm": _scale(m["M_ref"], 1e-3), "dM_kNm": _scale(m["dM"], 1e-3)})
    return rows


MATCHED_FIELDS = ["pair", "k", "full", "reference", "a_n_mm", "V_full_kN", "V_ref_kN", "dV_kN", "M_full_kNm",
                  "M_ref_kNm", "dM_kNm"]


def envelope_rows(study):
    rows = []
    for name in rcstudy.program_cases():
        c, ind = study.cases[name], study.ind[name]
        if ind["env_V"] is None:
            continue
        x = c.sections.x
        s = rcstudy.local_s(x, c.geom.x_impact, ind["near_side"])
        tol = rcstudy.impact_tolerance(x)
        for j in range(len(x)):
            side = "n" if s[j] > tol else ("f" if s[j] < -tol else "impact")
            rows.append({"case": name, "x_mm": x[j] * 1e3, "s_mm": s[j] * 1e3, "side": side,
                         "env_V_kN": ind["env_V"][j] * 1e-3, "env_M_kNm": ind["env_M"][j] * 1e-3})
    return rows


ENVELOPE_FIELDS = ["case", "x_mm", "s_mm", "side", "env_V_kN", "env_M_kNm"]


def profile_rows(study):
    rows = []
    for m in study.matched:
        for label, p in m["profiles"].items():
            for s, v, mm in zip(p["s"], p["V"], p["M"]):
                rows.append({"pair": m["pair"], "curve": label, "case": p["case"], "side": p["side"],
                             "s_mm": s * 1e3, "env_V_kN": v * 1e-3, "env_M_kNm": mm * 1e-3})
    return rows


PROFILE_FIELDS = ["pair", "curve", "case", "side", "s_mm", "env_V_kN", "env_M_kNm"]


def csv_text(rows, fields):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else ("%.9g" % r[k] if isinstance(r[k], float) else r[k]))
                    for k in fields})
    return buf.getvalue()


def fmt(v, digits):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "%.*f" % (digits, v)
    return str(v)


def md_table(rows, columns):
    """columns: [(header, key, digits)]."""
    lines = ["| " + " | ".join(h for h, _, _ in columns) + " |", "|" + "---|" * len(columns)]
    for r in rows:
        lines.append("| " + " | ".join(fmt(r.get(k), d) for _, k, d in columns) + " |")
    return "\n".join(lines)


def markdown(study, crows, mrows, figures):
    used = [r for r in crows if r["used"]]
    out = ["# Eccentric-impact study", "",
           "Results folder: `%s`; t_s = %g ms; %d of %d program cases used."
           % (study.results_dir, study.ts * 1e3, len(used), len(crows)), ""]
    if study.missing:
        out += ["**Missing cases** (no folder): " + ", ".join(study.missing), ""]
    if study.incomplete:
        out += ["**Not completed** (left out): " + ", ".join("%s (%s)" % (n, study.cases[n].status)
                                                             for n in study.incomplete), ""]
    files = [(r["case"], r["missing_files"]) for r in used if r["missing_files"]]
    if files:
        out += ["**Missing files**: " + "; ".join("%s: %s" % f for f in files), ""]
    if study.ignored:
        out += ["Folders named like cases but not in the program (ignored): " + ", ".join(study.ignored), ""]
    out += ["## Contact pulse", "", md_table(used, [
        ("case", "case", 0), ("status", "status", 0), ("e (mm)", "e_mm", 0), ("a_n (mm)", "a_n_mm", 0),
        ("a_f (mm)", "a_f_mm", 0), ("n side", "near_side", 0), ("F1 (kN)", "F1_kN", 2), ("Tp (ms)", "Tp_ms", 2),
        ("Tp truncated", "Tp_truncated", 0), ("fragments", "fragments", 0),
        ("fragment mass (kg)", "fragment_mass_kg", 4)]), ""]
    out += ["## Sectional shear and moment (envelopes after t_onset + t_s)", "", md_table(used, [
        ("case", "case", 0), ("V_n (kN)", "V_n_kN", 2), ("V_f (kN)", "V_f_kN", 2), ("R_V", "R_V", 3),
        ("A_V,n", "A_Vn", 3), ("M_n (kN m)", "M_n_kNm", 3), ("M_f (kN m)", "M_f_kNm", 3), ("R_M", "R_M", 3),
        ("x(V_n) (mm)", "x_V_n_mm", 0), ("x(V_f) (mm)", "x_V_f_mm", 0)]), ""]
    out += ["## Absorbed energy per side and per unit span length", "", md_table(used, [
        ("case", "case", 0), ("E_n (J)", "E_n_J", 2), ("E_f (J)", "E_f_J", 2), ("Ebar_n (J/m)", "Ebar_n_Jpm", 1),
        ("Ebar_f (J/m)", "Ebar_f_Jpm", 1), ("R_E", "R_E", 3), ("A_E,n", "A_En", 3)]), ""]
    out += ["## Matched comparison with the short-span references", "", md_table(mrows, [
        ("pair", "pair", 0), ("Ek", "full", 0), ("Sk", "reference", 0), ("a_n (mm)", "a_n_mm", 0),
        ("V_full (kN)", "V_full_kN", 2), ("V_ref (kN)", "V_ref_kN", 2), ("dV (kN)", "dV_kN", 2),
        ("M_full (kN m)", "M_full_kNm", 3), ("M_ref (kN m)", "M_ref_kNm", 3), ("dM (kN m)", "dM_kNm", 3)]), ""]
    if figures:
        out += ["## Figures", ""]
        for title, fname in figures:
            out += ["### " + title, "", "![%s](%s)" % (title, fname), ""]
    notes = [(r["case"], r["notes"]) for r in used if r["notes"]]
    if notes:
        out += ["## Notes", ""] + ["- %s: %s" % n for n in notes] + [""]
    out += ["## Rules", ""] + ["- **%s**: %s" % kv for kv in rcstudy.RULES.items()]
    out += ["- **F1, Tp**: " + rcpost.RULES["F1"] + "; " + rcpost.RULES["Tp"], ""]
    return "\n".join(out)


# ---------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------
def series_color(name):
    """One colour per (v, f'c) series in every figure (S4C45 is in both branches)."""
    info = rcstudy.parse_case(name)
    return "C%d" % rcstudy.SERIES.index((info["v"], info["fc"]))


def trend(study, series_cases, key):
    es, ys = [], []
    for k, name in series_cases:
        v = study.ind[name].get(key) if key in study.ind[name] else None
        if key in ("F1_kN", "Tp_ms"):
            p = study.cases[name].pulse
            v = p[key] if p else None
        if v is not None:
            es.append(rcstudy.ECCENTRICITY_M[k] * 1e3)
            ys.append(v)
    return es, ys


def trend_figure(study, rows):
    """rows: [(ylabel, [(key, scale, linestyle, legend suffix)])]; a column per branch."""
    plt = rcpost.pyplot()
    fig, axes = plt.subplots(len(rows), len(rcstudy.BRANCHES), figsize=(11, 2.8 * len(rows) + 0.6), squeeze=False,
                             sharex=True)
    for j, br in enumerate(rcstudy.BRANCHES):
        for i, (ylabel, curves) in enumerate(rows):
            ax = axes[i][j]
            for label, sc in study.branch_cases(br):
                color = series_color(sc[0][1])
                for key, scale, ls, suffix in curves:
                    es, ys = trend(study, sc, key)
                    if es:
                        ax.plot(es, np.array(ys) * scale, ls, color=color, marker="o", ms=4, label=label + suffix)
            ax.set_ylabel(ylabel)
            ax.set_xticks([rcstudy.ECCENTRICITY_M[k] * 1e3 for k in rcstudy.LEVELS])
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(br["title"])
            if i == len(rows) - 1:
                ax.set_xlabel("eccentricity e (mm)")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def envelope_figure(study, branch):
    plt = rcpost.pyplot()
    sc = study.branch_cases(branch)
    fig, axes = plt.subplots(2, len(sc), figsize=(4.2 * len(sc), 6.4), squeeze=False, sharex=True)
    for j, (label, cases) in enumerate(sc):
        for k, name in cases:
            ind, c = study.ind[name], study.cases[name]
            if ind["env_V"] is None:
                continue
            x = c.sections.x * 1e3
            for i, (env, scale) in enumerate(((ind["env_V"], 1e-3), (ind["env_M"], 1e-3))):
                ax = axes[i][j]
                ax.plot(x, env * scale, "-o", ms=3, color="C%d" % k, label="E%d (e = %.0f mm)"
                        % (k, rcstudy.ECCENTRICITY_M[k] * 1e3))
                ax.axvline(c.geom.x_impact * 1e3, color="C%d" % k, lw=0.8, ls=":")
            for ax in axes[:, j]:
                for xs in (c.geom.x_left, c.geom.x_right):
                    ax.axvline(xs * 1e3, color="k", lw=0.8)
        axes[0][j].set_title("%s, %s" % (branch["title"].split(" (")[0], label))
        axes[0][j].set_ylabel("envelope |V_z| (kN)")
        axes[1][j].set_ylabel("envelope |M_y| (kN m)")
        axes[1][j].set_xlabel("x (mm); dotted: impact point, black: supports")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7)
            else:
                ax.text(0.5, 0.5, "no case", transform=ax.transAxes, ha="center", color="0.5")
    fig.suptitle("Envelopes after t_onset + %.0f ms" % (study.ts * 1e3))
    fig.tight_layout()
    return fig


def matched_figure(study, k):
    plt = rcpost.pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    styles = {"full": ("-o", "%s (full span, n side)"), "ref": ("--s", "%s (reference, matching half)"),
              "ref_mirrored": (":^", "%s (reference, other half mirrored)")}
    a_n = None
    for m in [m for m in study.matched if m["k"] == k]:
        a_n = m["a_n"] if m["a_n"] is not None else a_n
        for label, p in m["profiles"].items():
            ls, text = styles[label]
            for ax, q in zip(axes, ("V", "M")):
                ax.plot(p["s"] * 1e3, p[q] * 1e-3, ls, ms=3, color=series_color(m["full"]), label=text % p["case"])
    if a_n is not None:
        for ax in axes:
            ax.axvline(a_n * 1e3, color="k", lw=0.8)
            ax.annotate("support", (a_n * 1e3, 1.0), xycoords=("data", "axes fraction"), fontsize=7,
                        ha="right", va="top", rotation=90)
    axes[0].set_ylabel("envelope |V_z| (kN)")
    axes[1].set_ylabel("envelope |M_y| (kN m)")
    for ax in axes:
        ax.set_xlabel("s from the impact section toward the compared support (mm)")
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle("Matched comparison, pair k = %d (a_n = %s mm)" % (k, "?" if a_n is None else "%.0f" % (a_n * 1e3)))
    fig.tight_layout()
    return fig


def damage_figure(views, titles):
    plt = rcpost.pyplot()
    s_min = min(v["extent"][0] for v in views)
    s_max = max(v["extent"][1] for v in views)
    z_span = max(v["extent"][3] - v["extent"][2] for v in views)
    panel_h = 11.0 * z_span / (s_max - s_min) + 0.7
    fig, axes = plt.subplots(len(views), 1, figsize=(12, panel_h * len(views) + 0.9), squeeze=False,
                             constrained_layout=True)
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("white")
    im = None
    for ax, view, title in zip(axes[:, 0], views, titles):
        s_lo, s_hi, z_lo, z_hi = view["extent"]
        im = ax.imshow(np.ma.masked_invalid(view["grid"]), origin="lower", cmap=cmap, vmin=0.0, vmax=1.0,
                       extent=(s_lo * 1e3, s_hi * 1e3, z_lo * 1e3, z_hi * 1e3), interpolation="nearest",
                       aspect="equal")
        if "fragment_s" in view and len(view["fragment_s"]):
            ax.scatter(view["fragment_s"] * 1e3, view["fragment_z"] * 1e3, s=6, facecolors="none",
                       edgecolors="red", lw=0.5, label="fragment particles")
            ax.legend(loc="upper right", fontsize=7)
        ax.axvline(0.0, color="w", lw=0.6, ls=":")
        for s_sup in view["supports_s"]:
            ax.plot([s_sup * 1e3], [z_lo * 1e3], marker="^", color="k", ms=7, clip_on=False)
        ax.set_xlim(s_min * 1e3, s_max * 1e3)
        ax.set_title("%s: t = %.2f ms, max damage %.3f; s > 0 toward the %s support (n side); "
                     "triangles: supports" % (title, view["time_s"] * 1e3, view["max"], view["side"]), fontsize=9)
        ax.set_ylabel("z (mm)")
    axes[-1][0].set_xlabel("s from the impact point (mm)")
    fig.colorbar(im, ax=axes[:, 0].tolist(), shrink=0.9, label="damage (max through width)")
    return fig


def figure_jobs(study):
    """[(title, file name, function returning a figure)], data already read."""
    jobs = [("F1 and Tp against e", "fig_pulse.png", lambda: trend_figure(study, [
                ("F1 (kN)", [("F1_kN", 1.0, "-", "")]), ("Tp (ms)", [("Tp_ms", 1.0, "-", "")])])),
            ("V_n, V_f, M_n, M_f, R_V, R_M, A_V,n against e", "fig_indicators.png", lambda: trend_figure(study, [
                ("V_n (-), V_f (--) (kN)", [("V_n", 1e-3, "-", " n"), ("V_f", 1e-3, "--", " f")]),
                ("M_n (-), M_f (--) (kN m)", [("M_n", 1e-3, "-", " n"), ("M_f", 1e-3, "--", " f")]),
                ("R_V (-), R_M (--)", [("R_V", 1.0, "-", " R_V"), ("R_M", 1.0, "--", " R_M")]),
                ("A_V,n", [("A_Vn", 1.0, "-", "")])])),
            ("Energy per unit length, R_E, A_E,n against e", "fig_energy.png", lambda: trend_figure(study, [
                ("Ebar_n (-), Ebar_f (--) (J/m)", [("Ebar_n", 1.0, "-", " n"), ("Ebar_f", 1.0, "--", " f")]),
                ("R_E", [("R_E", 1.0, "-", "")]), ("A_E,n", [("A_En", 1.0, "-", "")])]))]
    for br in rcstudy.BRANCHES:
        jobs.append(("Envelopes, %s" % br["title"], "fig_envelopes_%s.png" % br["name"],
                     (lambda b: lambda: envelope_figure(study, b))(br)))
    for k in rcstudy.REFERENCE_LEVELS:
        jobs.append(("Matched profiles, pair k = %d" % k, "fig_matched_k%d.png" % k,
                     (lambda kk: lambda: matched_figure(study, kk))(k)))
    for full, ref, _v, _fc, _k in rcstudy.pairs():
        views, titles = [], []
        for name in (full, ref):
            c, ind = study.cases[name], study.ind[name]
            if c.used and c.final_frame is not None and c.geom is not None:
                views.append(rcstudy.damage_view(c, ind["near_side"]))
                titles.append(name)
        if views:
            jobs.append(("Damage, %s and %s" % (full, ref), "fig_damage_%s_%s.png" % (full, ref),
                         (lambda v, t: lambda: damage_figure(v, t))(views, titles)))
    return jobs


def write_text(path, text):
    try:
        with open(path, "w") as f:
            f.write(text)
    except OSError as exc:
        raise rcpost.RcPostError("%s: cannot write (%s)" % (path, exc)) from None


def main(argv=None):
    args = build_parser().parse_args(argv)
    study = rcstudy.Study(args.results, args.ts, args.include_incomplete)
    out = args.out or os.path.join(args.results, "study")
    jobs = [] if args.no_figures else figure_jobs(study)  # reads the damage frames before writing
    crows, mrows = case_rows(study), matched_rows(study)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise rcpost.RcPostError("%s: cannot create (%s)" % (out, exc)) from None
    write_text(os.path.join(out, "study_cases.csv"), csv_text(crows, CASE_FIELDS))
    write_text(os.path.join(out, "study_matched.csv"), csv_text(mrows, MATCHED_FIELDS))
    write_text(os.path.join(out, "study_envelopes.csv"), csv_text(envelope_rows(study), ENVELOPE_FIELDS))
    write_text(os.path.join(out, "study_profiles.csv"), csv_text(profile_rows(study), PROFILE_FIELDS))
    figures = []
    for title, fname, make in jobs:
        rcpost.save_figure(make(), os.path.join(out, fname))
        figures.append((title, fname))
    write_text(os.path.join(out, "study.md"), markdown(study, crows, mrows, figures))
    used = sum(1 for c in study.cases.values() if c.used)
    print("study: %d of %d cases used; wrote %s (study.md, 4 CSV tables, %d figures)"
          % (used, len(study.cases), out, len(figures)))
    if study.missing:
        sys.stderr.write("study: note: missing cases: %s\n" % ", ".join(study.missing))
    if study.incomplete:
        sys.stderr.write("study: note: not completed, left out: %s\n" % ", ".join(study.incomplete))
    return 0


if __name__ == "__main__":
    sys.exit(rcpost.run_cli("study", main))
