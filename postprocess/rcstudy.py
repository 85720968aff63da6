#!/usr/bin/python3
"""rcstudy: the eccentric-impact study of SPEC.md sections 3 and 4, read from case folders.

A results folder holds one folder per case, named by the case (S4C45E2, S4C35S1, ...), as
written by `rcimpact -output_dir RESULTS/<case>`. Per case this module reads

  run.json        status, model.case, the "regions" block {x_i, x_L, x_R (or x_impact,
                  x_support_left, x_support_right), a_n, a_f, near_side} (else model.options x_*_m)
  history.csv     F1, Tp and the impact onset, through rcpost (one rule for every case)
  sections.h5     /time (nt), /x (ns), /V_z and /M_y (nt x ns): sectional resultants
  regions.csv     cumulative positive stress work per side: E_left_J, E_right_J, ...
  fragments.csv   detached fragments (time_s, fragment, mass_kg, ...)
  fields/         particle fields; the final frame gives the damage picture

and computes, exactly as SPEC.md section 4 defines them:

  envelopes       env_V(x) = max |V_z(x, t)|, env_M(x) = max |M_y(x, t)| over t >= t_onset + t_s
  V_n, V_f, M_n, M_f   largest envelope value on the shorter-span (n) / longer-span (f) side
  R_V = V_n / V_f, R_M = M_n / M_f, A_V,n = V_n / V_n(E0 of the same v, f'c)
  Ebar_n = E_n / a_n, Ebar_f = E_f / a_f, R_E = Ebar_n / Ebar_f, A_E,n = Ebar_n / Ebar_n(E0)
  matched pair k  V_full = V_n(Ek), V_ref = largest envelope value in the matching half of Sk,
                  dV = V_full - V_ref (same for M), profiles against s (impact section -> support)

Side rules (written into the report, RULES below):
  * a section or a side is "right" when x > x_impact, "left" when x < x_impact; the section at
    the impact point itself (|x - x_impact| below 1e-3 of the section spacing) is on neither
    side; overhangs belong to their side (as the particles do for the energies).
  * the shorter-span side n is the side of the nearer support. On a symmetric beam (E0, Sk)
    it is the side toward which the eccentric cases of the same v, f'c are shifted (all
    options/eccentric files shift to the right); without any eccentric case of that v, f'c,
    the case's own run.json regions.near_side, else the right side.
  * the matching half of the reference Sk is its n side by that rule: the half compared with
    the shorter-span side of Ek. Local coordinate s = +(x - x_impact) toward a right support,
    -(x - x_impact) toward a left one, so every compared half is drawn on s > 0; the other
    half of a reference is drawn mirrored onto s > 0 as well (s measured toward its support).
"""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rcpost  # noqa: E402  (first: re-runs the script under Debian Python when numpy is missing)

import numpy as np  # noqa: E402

T_S_DEFAULT = 0.005  # SPEC.md section 4: the first 5 ms after impact are excluded
RUN_FILE = "run.json"
SECTIONS_FILE = "sections.h5"
REGIONS_FILE = "regions.csv"
FRAGMENTS_FILE = "fragments.csv"
GEOMETRY_TOL_M = 1e-6  # positions come from the same double arithmetic in the solver
IMPACT_SECTION_TOL = 1e-3  # of the section spacing: a section this close to x_impact is the impact section

# ---------------------------------------------------------------------------
# The program (SPEC.md section 3)
# ---------------------------------------------------------------------------
LEVELS = (0, 1, 2, 3)
ECCENTRICITY_M = {0: 0.0, 1: 0.1, 2: 0.2, 3: 0.3}
FULL_SUPPORT_SPAN_M = 1.0
# (v m/s, f'c MPa) series of the full-span cases, each run at E0..E3
SERIES = ((2, 45), (3, 45), (4, 45), (4, 35), (4, 55))
BRANCHES = (
    {"name": "velocity", "title": "velocity branch (f'c = 45 MPa)", "series": ((2, 45), (3, 45), (4, 45)),
     "label": lambda v, fc: "v = %d m/s" % v},
    {"name": "strength", "title": "strength branch (v = 4 m/s)", "series": ((4, 35), (4, 45), (4, 55)),
     "label": lambda v, fc: "f'c = %d MPa" % fc},
)
REFERENCE_SERIES = ((4, 35), (4, 45))
REFERENCE_LEVELS = (1, 2, 3)
DEFAULT_SHIFT_SIDE = "right"  # options/eccentric/*.opts: impact_offset > 0 moves the impact point right

CASE_RE = re.compile(r"^S(\d+)C(\d+)([ES])(\d)$")

RULES = {
    "t_s": "envelopes keep the samples with t >= t_onset + t_s; t_onset is the impact onset of "
           "history.csv (rcpost rule: first crossing of %.1f kN), or t = 0 when the history is absent"
           % (rcpost.ONSET_THRESHOLD_N / 1e3),
    "sides": "right: x > x_impact, left: x < x_impact; the section at the impact point (|x - x_impact| "
             "< %g of the section spacing) is on neither side; overhangs belong to their side"
             % IMPACT_SECTION_TOL,
    "near_side": "n = side of the nearer support; on a symmetric beam (E0, Sk) the side toward which "
                 "the eccentric cases of the same v, f'c are shifted (else run.json regions.near_side, "
                 "else right)",
    "V_M": "V_n, V_f, M_n, M_f: largest envelope of |V_z|, |M_y| on the n, f side",
    "energy": "E_n, E_f: final cumulative positive stress work of regions.csv on the n, f side "
              "(E_left_J / E_right_J); Ebar = E / a with a the distance from the impact point to "
              "that side's support",
    "matched": "pair k: V_full = V_n(Ek); V_ref = largest envelope |V_z| in the matching (n) half of "
               "Sk; dV = V_full - V_ref; the same for M",
    "s": "s = distance from the impact section toward the compared support; a reference half on the "
         "other side is mirrored onto s > 0",
    "A": "A_V,n = V_n / V_n(E0), A_E,n = Ebar_n / Ebar_n(E0), E0 of the same v and f'c",
}


def parse_case(name):
    """{'name', 'v', 'fc', 'kind': 'full'|'reference', 'k'} of a case name, None when it is none."""
    m = CASE_RE.match(name)
    if not m:
        return None
    return {"name": name, "v": int(m.group(1)), "fc": int(m.group(2)),
            "kind": "full" if m.group(3) == "E" else "reference", "k": int(m.group(4))}


def full_case(v, fc, k):
    return "S%dC%dE%d" % (v, fc, k)


def reference_case(v, fc, k):
    return "S%dC%dS%d" % (v, fc, k)


def full_cases():
    return [full_case(v, fc, k) for v, fc in SERIES for k in LEVELS]


def reference_cases():
    return [reference_case(v, fc, k) for v, fc in REFERENCE_SERIES for k in REFERENCE_LEVELS]


def program_cases():
    """The 26 cases: 20 full-span, then 6 references."""
    return full_cases() + reference_cases()


def pairs():
    """[(full case Ek, reference Sk, v, fc, k)] of the matched comparison."""
    return [(full_case(v, fc, k), reference_case(v, fc, k), v, fc, k)
            for v, fc in REFERENCE_SERIES for k in REFERENCE_LEVELS]


def expected_geometry(info):
    """(e, a_n) of a case by SPEC.md section 3."""
    if info["kind"] == "full":
        e = ECCENTRICITY_M.get(info["k"])
        return (None, None) if e is None else (e, 0.5 * FULL_SUPPORT_SPAN_M - e)
    a_n = {1: 0.4, 2: 0.3, 3: 0.2}.get(info["k"])
    return 0.0, a_n


# ---------------------------------------------------------------------------
# Sides and local coordinates
# ---------------------------------------------------------------------------
SIDES = ("left", "right")


def other_side(side):
    return "left" if side == "right" else "right"


def side_sign(side):
    if side not in SIDES:
        raise ValueError("side must be 'left' or 'right', got %r" % (side,))
    return 1.0 if side == "right" else -1.0


def local_s(x, x_impact, side):
    """s: distance from the impact section toward the support on `side` (negative on the other side)."""
    return side_sign(side) * (np.asarray(x, dtype=float) - x_impact)


def impact_tolerance(x):
    x = np.asarray(x, dtype=float)
    if len(x) > 1:
        return IMPACT_SECTION_TOL * float(np.median(np.diff(x)))
    return 1e-9


def side_mask(x, x_impact, side):
    """Sections strictly on `side` of the impact point (the impact section excluded)."""
    return local_s(x, x_impact, side) > impact_tolerance(x)


def side_max(x, env, x_impact, side):
    """(largest env on `side`, its x) or (None, None) when no section lies there."""
    m = side_mask(x, x_impact, side)
    if not np.any(m):
        return None, None
    idx = np.nonzero(m)[0]
    j = idx[int(np.argmax(env[idx]))]
    return float(env[j]), float(x[j])


def half_profile(x, env, x_impact, side):
    """(s, env) of the sections on `side`, s > 0 toward that side's support, s increasing.
    With the other side of a symmetric reference this is the half mirrored onto +s."""
    s = local_s(x, x_impact, side)
    m = s > impact_tolerance(x)
    order = np.argsort(s[m])
    return s[m][order], np.asarray(env)[m][order]


def envelope(t, values, t_from):
    """max |values(t, x)| over the samples with t >= t_from, per section; None when there are none."""
    keep = np.asarray(t) >= t_from - 1e-12
    if not np.any(keep):
        return None
    return np.max(np.abs(np.asarray(values)[keep, :]), axis=0)


def ratio(a, b):
    if a is None or b is None or not b > 0:
        return None
    return a / b


# ---------------------------------------------------------------------------
# Geometry
# ---------------------------------------------------------------------------
class Geometry:
    """Impact point and supports on the beam axis (m), with the side of the nearer support."""

    def __init__(self, x_impact, x_left, x_right, source, near_side_file=None):
        self.x_impact, self.x_left, self.x_right = float(x_impact), float(x_left), float(x_right)
        self.source = source
        self.near_side_file = near_side_file
        self.a_left = self.x_impact - self.x_left
        self.a_right = self.x_right - self.x_impact
        if not (self.a_left > 0 and self.a_right > 0):
            raise rcpost.RcPostError("%s: the impact point x = %.6g m is not between the supports (%.6g, %.6g m)"
                                     % (source, self.x_impact, self.x_left, self.x_right))

    @property
    def symmetric(self):
        return abs(self.a_left - self.a_right) <= GEOMETRY_TOL_M

    @property
    def shorter_side(self):
        """'left'/'right': the side of the nearer support; None on a symmetric beam."""
        if self.symmetric:
            return None
        return "left" if self.a_left < self.a_right else "right"

    @property
    def eccentricity(self):
        return abs(self.x_impact - 0.5 * (self.x_left + self.x_right))

    def span(self, side):
        """Distance from the impact point to the support on `side`."""
        return self.a_left if side == "left" else self.a_right


GEOMETRY_KEYS = ("x_impact", "x_support_left", "x_support_right")
SOLVER_GEOMETRY_KEYS = (("x_i", "x_impact"), ("x_L", "x_support_left"), ("x_R", "x_support_right"))


def _number(value, where):
    try:
        v = float(np.asarray(value).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        raise rcpost.RcPostError("%s: expected a number, got %r" % (where, value)) from None
    if not math.isfinite(v):
        raise rcpost.RcPostError("%s: not a finite number (%r)" % (where, value))
    return v


def _regions_block(run):
    if not run:
        return None
    block = run.get("regions")
    if block is None and isinstance(run.get("model"), dict):
        block = run["model"].get("regions")
    if isinstance(block, dict):
        # The solver writes x_i, x_L, x_R (src/solver/recorder_hooks.cpp); the long names are accepted too.
        block = dict(block)
        for short, long_name in SOLVER_GEOMETRY_KEYS:
            if long_name not in block and short in block:
                block[long_name] = block[short]
    return block


def read_geometry(case_dir, run, section_attrs):
    """Geometry from, in order, run.json "regions", the sections.h5 attributes, run.json
    model.options; every source that has it must agree within GEOMETRY_TOL_M. None when
    no source has it."""
    run_path = os.path.join(case_dir, RUN_FILE)
    sources = []
    near_file = None
    block = _regions_block(run)
    if block is not None:
        if not isinstance(block, dict):
            raise rcpost.RcPostError("%s: \"regions\" is not an object" % run_path)
        missing = [k for k in GEOMETRY_KEYS if k not in block]
        if missing:
            raise rcpost.RcPostError("%s: \"regions\" lacks %s" % (run_path, ", ".join(missing)))
        vals = [_number(block[k], "%s: regions.%s" % (run_path, k)) for k in GEOMETRY_KEYS]
        sources.append((run_path + " regions", vals))
        if "near_side" in block:
            ns = str(block["near_side"]).strip().lower()
            if ns not in SIDES:
                raise rcpost.RcPostError("%s: regions.near_side is %r, expected 'left' or 'right'"
                                         % (run_path, block["near_side"]))
            near_file = ns
    if section_attrs is not None and all(k in section_attrs for k in GEOMETRY_KEYS):
        path = os.path.join(case_dir, SECTIONS_FILE)
        sources.append((path + " attributes",
                        [_number(section_attrs[k], "%s: attribute %s" % (path, k)) for k in GEOMETRY_KEYS]))
    opts = (run or {}).get("model", {}).get("options") if isinstance((run or {}).get("model"), dict) else None
    okeys = ("x_impact_m", "x_left_support_m", "x_right_support_m")
    if isinstance(opts, dict) and all(k in opts for k in okeys):
        sources.append((run_path + " model.options",
                        [_number(opts[k], "%s: model.options.%s" % (run_path, k)) for k in okeys]))
    if not sources:
        return None
    name0, v0 = sources[0]
    for name, v in sources[1:]:
        for key, a, b in zip(GEOMETRY_KEYS, v0, v):
            if abs(a - b) > GEOMETRY_TOL_M:
                raise rcpost.RcPostError("%s: %s = %.9g m, but %s gives %.9g m" % (name, key, b, name0, a))
    geom = Geometry(v0[0], v0[1], v0[2], name0, near_file)
    if block is not None:
        for key, val in (("a_n", min(geom.a_left, geom.a_right)), ("a_f", max(geom.a_left, geom.a_right))):
            if key in block and abs(_number(block[key], "%s: regions.%s" % (run_path, key)) - val) > GEOMETRY_TOL_M:
                raise rcpost.RcPostError("%s: regions.%s = %.9g m, the supports and the impact point give %.9g m"
                                         % (run_path, key, float(block[key]), val))
        if near_file is not None and geom.shorter_side is not None and near_file != geom.shorter_side:
            raise rcpost.RcPostError("%s: regions.near_side is '%s' but the nearer support is on the %s"
                                     % (run_path, near_file, geom.shorter_side))
    return geom


# ---------------------------------------------------------------------------
# Files of one case
# ---------------------------------------------------------------------------
class Sections:
    """sections.h5: t (nt), x (ns), V (nt x ns, N), M (nt x ns, N m), attrs."""

    def __init__(self, path, t, x, V, M, attrs):
        self.path, self.t, self.x, self.V, self.M, self.attrs = path, t, x, V, M, attrs


def read_sections(path):
    h5py = rcpost._h5py()
    try:
        with h5py.File(path, "r") as f:
            data = {}
            for name in ("time", "x", "V_z", "M_y"):
                if name not in f:
                    raise rcpost.RcPostError("%s: dataset /%s missing" % (path, name))
                data[name] = np.asarray(f[name][()], dtype=float)
            attrs = {}
            for k, v in f.attrs.items():
                if isinstance(v, bytes):
                    v = v.decode("utf-8", "replace")
                attrs[k] = v
    except OSError as exc:
        raise rcpost.RcPostError("%s: cannot open as HDF5 (%s)" % (path, exc)) from None
    t, x, V, M = data["time"].reshape(-1), data["x"].reshape(-1), data["V_z"], data["M_y"]
    if t.size < 1 or x.size < 1:
        raise rcpost.RcPostError("%s: /time has %d and /x %d entries, need at least one each" % (path, t.size, x.size))
    for name, a in (("V_z", V), ("M_y", M)):
        if a.shape != (t.size, x.size):
            raise rcpost.RcPostError("%s: /%s has shape %s, expected (nt, ns) = (%d, %d) from /time and /x"
                                     % (path, name, a.shape, t.size, x.size))
    for name, a in (("time", t), ("x", x), ("V_z", V), ("M_y", M)):
        if not np.all(np.isfinite(a)):
            raise rcpost.RcPostError("%s: /%s holds NaN/inf" % (path, name))
    for name, a in (("time", t), ("x", x)):
        if np.any(np.diff(a) <= 0):
            k = int(np.argmax(np.diff(a) <= 0))
            raise rcpost.RcPostError("%s: /%s is not strictly increasing at index %d" % (path, name, k + 1))
    return Sections(path, t, x, V, M, attrs)


REGIONS_REQUIRED = ("time_s", "E_left_J", "E_right_J")


def read_regions(path):
    """Final cumulative energies per side of regions.csv: {'E_left', 'E_right', 't_final', 'columns'}."""
    cols = rcpost.read_csv_columns(path, required=REGIONS_REQUIRED, min_rows=1)
    t = cols["time_s"]
    if np.any(np.diff(t) <= 0):
        raise rcpost.RcPostError("%s: time_s is not strictly increasing" % path)
    out = {"E_left": float(cols["E_left_J"][-1]), "E_right": float(cols["E_right_J"][-1]),
           "t_final": float(t[-1]), "columns": cols}
    for key in ("E_left", "E_right"):
        if out[key] < 0:
            raise rcpost.RcPostError("%s: final %s_J = %.6g J is negative (positive work only)" % (path, key, out[key]))
    return out


FRAGMENTS_REQUIRED = ("time_s", "fragment", "mass_kg")


def read_fragments(path):
    """Fragments at the last time listed: {'count', 'mass_kg', 't'}; count 0 for an empty file."""
    cols = rcpost.read_csv_columns(path, required=FRAGMENTS_REQUIRED, min_rows=0)
    t = cols["time_s"]
    if len(t) == 0:
        return {"count": 0, "mass_kg": 0.0, "t": None}
    last = t == np.max(t)
    return {"count": int(len(np.unique(cols["fragment"][last]))), "mass_kg": float(np.sum(cols["mass_kg"][last])),
            "t": float(np.max(t))}


def lattice_spacing(case_dir, run):
    """(h_x, h_z) for the damage picture: run.json model.concrete, else model.json, else None."""
    import damage  # the damage picture script's readers of the model's concrete block
    conc = ((run or {}).get("model") or {}).get("concrete") if isinstance((run or {}).get("model"), dict) else None
    return damage.concrete_spacing(conc) or damage.model_spacing(case_dir)


class Case:
    """One case folder, read and checked. Attributes are None where the input is absent."""

    def __init__(self, name, case_dir):
        self.name, self.dir = name, case_dir
        self.info = parse_case(name)
        self.present = os.path.isdir(case_dir)
        self.status = None
        self.used = False  # its data enter the study
        self.run = None
        self.geom = None
        self.pulse = None
        self.sections = None
        self.regions = None
        self.fragments = None
        self.final_frame = None
        self.missing = []
        self.notes = []


def load_case(results_dir, name, include_incomplete=False):
    """Read one case folder. Missing files are listed in case.missing; a malformed file
    raises RcPostError naming it."""
    d = os.path.join(results_dir, name)
    case = Case(name, d)
    if not case.present:
        return case
    run = rcpost.read_json(os.path.join(d, RUN_FILE))
    case.run = run
    if run is None:
        case.missing.append(RUN_FILE)
        case.status = "no run.json (running or killed)"
    else:
        case.status = str(run.get("status", "unknown"))
        model = run.get("model")
        if isinstance(model, dict) and isinstance(model.get("case"), str) and model["case"].strip() \
                and model["case"].strip() != name:
            raise rcpost.RcPostError("%s: model.case is '%s' but the folder is named %s"
                                     % (os.path.join(d, RUN_FILE), model["case"].strip(), name))
    if case.status != "completed" and not include_incomplete:
        return case
    case.used = True
    hpath = os.path.join(d, rcpost.HISTORY_FILE)
    if os.path.isfile(hpath):
        hist = rcpost.read_history(hpath)
        try:
            rcpost.find_onset(hist["time_s"], hist["impact_force_N"])
        except ValueError as exc:  # a run too short to reach the beam: nothing to read from its pulse
            case.notes.append("history.csv: no impact in the record (%s): no F1, Tp" % exc)
        else:
            case.pulse, _ = rcpost.summarize_history(hist)
            case.notes += ["history: " + n for n in case.pulse["notes"]]
    else:
        case.missing.append(rcpost.HISTORY_FILE)
    spath = os.path.join(d, SECTIONS_FILE)
    if os.path.isfile(spath):
        case.sections = read_sections(spath)
    else:
        case.missing.append(SECTIONS_FILE)
    case.geom = read_geometry(d, run, case.sections.attrs if case.sections else None)
    if case.geom is None:
        case.notes.append("no geometry (no run.json regions block, sections.h5 attributes or model.options): "
                          "no side-resolved quantities")
    else:
        e_exp, a_n_exp = expected_geometry(case.info)
        a_n = min(case.geom.a_left, case.geom.a_right)
        if e_exp is not None and (abs(case.geom.eccentricity - e_exp) > 1e-4 or abs(a_n - a_n_exp) > 1e-4):
            raise rcpost.RcPostError("%s: e = %.4f m, a_n = %.4f m, but case %s has e = %.4f m, a_n = %.4f m "
                                     "(SPEC.md section 3)" % (case.geom.source, case.geom.eccentricity, a_n, name,
                                                              e_exp, a_n_exp))
    rpath = os.path.join(d, REGIONS_FILE)
    if os.path.isfile(rpath):
        case.regions = read_regions(rpath)
    else:
        case.missing.append(REGIONS_FILE)
    fpath = os.path.join(d, FRAGMENTS_FILE)
    if os.path.isfile(fpath):
        case.fragments = read_fragments(fpath)
    else:
        case.missing.append(FRAGMENTS_FILE)
    if os.path.isdir(os.path.join(d, rcpost.FIELDS_DIR)):
        case.final_frame = rcpost.list_frames(d)[-1]
    else:
        case.missing.append(rcpost.FIELDS_DIR + "/")
    return case


# ---------------------------------------------------------------------------
# Indicators
# ---------------------------------------------------------------------------
def shift_side(cases, v, fc):
    """The side toward which the eccentric cases of (v, fc) are shifted: that of their nearer
    support. None when no eccentric case of the series has a geometry."""
    sides = {}
    for k in LEVELS[1:]:
        c = cases.get(full_case(v, fc, k))
        if c is not None and c.geom is not None and c.geom.shorter_side is not None:
            sides[c.name] = c.geom.shorter_side
    if not sides:
        return None
    if len(set(sides.values())) > 1:
        raise rcpost.RcPostError("the eccentric cases of S%dC%d are shifted to different sides (%s): no side rule "
                                 "for E0" % (v, fc, ", ".join("%s %s" % kv for kv in sorted(sides.items()))))
    return next(iter(sides.values()))


def near_side(geom, series_shift):
    """SPEC.md section 4: the shorter-span side; on a symmetric beam the series' shift side."""
    if geom.shorter_side is not None:
        return geom.shorter_side, "nearer support"
    if series_shift is not None:
        return series_shift, "shift side of the eccentric cases"
    if geom.near_side_file is not None:
        return geom.near_side_file, "run.json regions.near_side"
    return DEFAULT_SHIFT_SIDE, "default (options/eccentric shift right)"


def case_indicators(case, n_side, ts):
    """Envelopes and the indicators of one case with its n side chosen. Returns a dict;
    entries are None where the input is missing."""
    out = {"near_side": n_side, "near_side_rule": None, "t_from_s": None, "env_V": None, "env_M": None}
    for key in ("V_n", "V_f", "M_n", "M_f", "x_V_n", "x_V_f", "x_M_n", "x_M_f", "R_V", "R_M", "E_n", "E_f",
                "a_n", "a_f", "Ebar_n", "Ebar_f", "R_E"):
        out[key] = None
    g = case.geom
    if g is None or n_side is None:
        return out
    f_side = other_side(n_side)
    out["a_n"], out["a_f"] = g.span(n_side), g.span(f_side)
    if case.sections is not None:
        if case.pulse is not None:
            t_on = case.pulse["onset_time_ms"] * 1e-3
        else:
            t_on = 0.0
            case.notes.append("no impact onset (history.csv absent or without impact): t_s counted from t = 0")
        out["t_from_s"] = t_on + ts
        sec = case.sections
        env_v = envelope(sec.t, sec.V, out["t_from_s"])
        env_m = envelope(sec.t, sec.M, out["t_from_s"])
        if env_v is None:
            case.notes.append("sections.h5 ends at %.3f ms, before t_onset + t_s = %.3f ms: no envelopes"
                              % (sec.t[-1] * 1e3, out["t_from_s"] * 1e3))
        else:
            out["env_V"], out["env_M"] = env_v, env_m
            for q, env in (("V", env_v), ("M", env_m)):
                out[q + "_n"], out["x_%s_n" % q] = side_max(sec.x, env, g.x_impact, n_side)
                out[q + "_f"], out["x_%s_f" % q] = side_max(sec.x, env, g.x_impact, f_side)
            out["R_V"] = ratio(out["V_n"], out["V_f"])
            out["R_M"] = ratio(out["M_n"], out["M_f"])
    if case.regions is not None:
        e = {"left": case.regions["E_left"], "right": case.regions["E_right"]}
        out["E_n"], out["E_f"] = e[n_side], e[f_side]
        out["Ebar_n"], out["Ebar_f"] = out["E_n"] / out["a_n"], out["E_f"] / out["a_f"]
        out["R_E"] = ratio(out["Ebar_n"], out["Ebar_f"])
        cols = case.regions["columns"]
        if "E_n_J" in cols and abs(float(cols["E_n_J"][-1]) - out["E_n"]) > 1e-9 * max(1.0, abs(out["E_n"])):
            case.notes.append("regions.csv E_n_J (%.6g J) is not the %s side's energy used here (%.6g J): the "
                              "solver chose the other side of this symmetric beam" % (float(cols["E_n_J"][-1]),
                                                                                    n_side, out["E_n"]))
    return out


class Study:
    """All program cases of a results folder, with their indicators."""

    def __init__(self, results_dir, ts=T_S_DEFAULT, include_incomplete=False):
        if not os.path.isdir(results_dir):
            raise rcpost.RcPostError("%s: results folder not found" % results_dir)
        if not ts >= 0:
            raise rcpost.RcPostError("--ts %g: must be >= 0 s" % ts)
        self.results_dir, self.ts = results_dir, float(ts)
        names = program_cases()
        self.cases = {n: load_case(results_dir, n, include_incomplete) for n in names}
        self.ignored = sorted(e for e in os.listdir(results_dir)
                              if os.path.isdir(os.path.join(results_dir, e)) and parse_case(e) and e not in names)
        if not any(c.present for c in self.cases.values()):
            raise rcpost.RcPostError("%s: no case folder of the program (%s ... %s) found"
                                     % (results_dir, names[0], names[-1]))
        self.missing = [n for n in names if not self.cases[n].present]
        self.incomplete = [n for n in names if self.cases[n].present and not self.cases[n].used]
        self.shift = {}
        for v, fc in SERIES:
            self.shift[(v, fc)] = shift_side(self.cases, v, fc)
        self.ind = {}
        for n in names:
            c = self.cases[n]
            if not c.used or c.geom is None:
                self.ind[n] = case_indicators(c, None, self.ts)
                continue
            side, why = near_side(c.geom, self.shift.get((c.info["v"], c.info["fc"])))
            self.ind[n] = case_indicators(c, side, self.ts)
            self.ind[n]["near_side_rule"] = why
        # A_V,n and A_E,n against E0 of the same (v, f'c)
        for n in full_cases():
            info = parse_case(n)
            ref = self.ind[full_case(info["v"], info["fc"], 0)]
            self.ind[n]["A_Vn"] = ratio(self.ind[n]["V_n"], ref["V_n"])
            self.ind[n]["A_En"] = ratio(self.ind[n]["Ebar_n"], ref["Ebar_n"])
        self.matched = [self.match(*p) for p in pairs()]

    def match(self, full, ref, v, fc, k):
        """Matched comparison of pair k (SPEC.md section 4) with the profiles against s."""
        fi, ri = self.ind[full], self.ind[ref]
        row = {"pair": "S%dC%d k=%d" % (v, fc, k), "full": full, "reference": ref, "v": v, "fc": fc, "k": k,
               "V_full": fi["V_n"], "M_full": fi["M_n"], "V_ref": ri["V_n"], "M_ref": ri["M_n"],
               "profiles": {}}
        row["dV"] = None if row["V_full"] is None or row["V_ref"] is None else row["V_full"] - row["V_ref"]
        row["dM"] = None if row["M_full"] is None or row["M_ref"] is None else row["M_full"] - row["M_ref"]
        row["a_n"] = fi["a_n"] if fi["a_n"] is not None else ri["a_n"]
        if row["a_n"] is None:
            row["a_n"] = expected_geometry(parse_case(ref))[1]
        for name, ind, curves in ((full, fi, (("full", "n"),)), (ref, ri, (("ref", "n"), ("ref_mirrored", "f")))):
            c = self.cases[name]
            if ind["env_V"] is None:
                continue
            for label, which in curves:
                side = ind["near_side"] if which == "n" else other_side(ind["near_side"])
                s, env_v = half_profile(c.sections.x, ind["env_V"], c.geom.x_impact, side)
                _, env_m = half_profile(c.sections.x, ind["env_M"], c.geom.x_impact, side)
                row["profiles"][label] = {"case": name, "side": side, "s": s, "V": env_v, "M": env_m}
        return row

    def branch_cases(self, branch):
        """[(label, [(k, case name)])] of a branch."""
        return [(branch["label"](v, fc), [(k, full_case(v, fc, k)) for k in LEVELS]) for v, fc in branch["series"]]


# ---------------------------------------------------------------------------
# Damage picture of a case (final frame, side view), in the local coordinate s
# ---------------------------------------------------------------------------
def fragment_mask(fragment):
    """Particles in a detached fragment: the solver numbers fragments 1, 2, ... and writes -1
    for every other particle (as reals)."""
    return np.asarray(fragment, dtype=float).reshape(-1).astype(int) > 0


def damage_view(case, side, coords="coords"):
    """Final-frame damage projected on (s, z) with the max through the width; s toward `side`'s
    support. Returns dict(grid, extent (s_lo, s_hi, z_lo, z_hi) in m, time_s, max, n_fragment)."""
    idx, path = case.final_frame
    fr = rcpost.read_frame(path, ("x0", coords, "damage"), optional=("fragment",))
    h = lattice_spacing(case.dir, case.run) or (rcpost.estimate_spacing(fr["x0"]),) * 2
    pos = fr[coords]
    s = local_s(pos[:, 0], case.geom.x_impact, side)
    d = np.clip(fr["damage"], 0.0, 1.0)
    grid, ext = rcpost.project_max(s, pos[:, 2], d, h)
    view = {"grid": grid, "extent": ext, "time_s": fr["time_s"], "max": float(d.max()), "frame": idx,
            "path": path, "side": side, "h": h,
            "supports_s": (case.geom.span(side), -case.geom.span(other_side(side)))}
    if "fragment" in fr:
        sel = fragment_mask(fr["fragment"])
        view["fragment_s"], view["fragment_z"] = s[sel], pos[sel, 2]
    return view
