"""Synthetic rcimpact run folders with known indicators, for the post-processing tests.

The force history is a sum of half-sine pulses F_k sin(pi (t - s_k) / T_k) on [s_k, s_k + T_k]:
a first sharp pulse, a gap, a longer smaller pulse (the main pulse goes on), and a late
re-impact more than 60 ms after onset that the Tp window must exclude. Every indicator has a
closed form (see expected()).
"""
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
POSTPROCESS = os.path.join(REPO, "postprocess")
if POSTPROCESS not in sys.path:
    sys.path.insert(0, POSTPROCESS)

G = 9.81

HEADER = ("time_s,impact_force_N,impactor_disp_m,impactor_vel_mps,midspan_disp_m,reaction_left_N,"
          "reaction_right_N,ke_concrete_J,ke_steel_J,ke_impactor_J,internal_energy_J,contact_work_J,"
          "hourglass_energy_J,av_energy_J,bond_energy_J,external_work_J,total_energy_J,energy_error")


class Spec:
    """Parameters of a synthetic history (SI units)."""

    def __init__(self, t0=2.0e-3, f1=40e3, t1=2.0e-3, gap=1.0e-3, f2=20e3, t2=10.0e-3, f3=5e3, t3=2.0e-3,
                 reimpact_after=70e-3, u_max=8.6e-3, t_umax=6.0e-3, u_res=2.0e-3, v_impact=2.0,
                 v_rebound=0.4, dt=1.0e-5, t_total=90e-3):
        self.__dict__.update(locals())
        del self.__dict__["self"]

    def pulses(self):
        s2 = self.t0 + self.t1 + self.gap
        return [(self.t0, self.f1, self.t1), (s2, self.f2, self.t2),
                (self.t0 + self.reimpact_after, self.f3, self.t3)]


def force(spec, t):
    f = np.zeros_like(t)
    for s, amp, dur in spec.pulses():
        m = (t >= s) & (t <= s + dur)
        f[m] += amp * np.sin(np.pi * (t[m] - s) / dur)
    return np.maximum(f, 0.0)


def midspan(spec, t):
    """Rises as a quarter sine to u_max at t0 + t_umax, then relaxes as a cosine to u_res."""
    s = t - spec.t0
    u = np.zeros_like(t)
    rise = (s > 0) & (s <= spec.t_umax)
    u[rise] = spec.u_max * np.sin(0.5 * np.pi * s[rise] / spec.t_umax)
    fall = (s > spec.t_umax) & (s <= 3 * spec.t_umax)
    ph = (s[fall] - spec.t_umax) / (2 * spec.t_umax)
    u[fall] = spec.u_res + (spec.u_max - spec.u_res) * 0.5 * (1 + np.cos(np.pi * ph))
    u[s > 3 * spec.t_umax] = spec.u_res
    return u


def time_grid(spec):
    n = int(round(spec.t_total / spec.dt)) + 1
    return spec.dt * np.arange(n)


def expected(spec, onset_thr=100.0, tp_thr=500.0):
    """Closed-form indicators for the default rules (0.1 kN onset, 0.5 kN Tp, 60 ms window)."""
    t_on = spec.t0 + spec.t1 / math.pi * math.asin(onset_thr / spec.f1)
    s2 = spec.t0 + spec.t1 + spec.gap
    t_end = s2 + spec.t2 - spec.t2 / math.pi * math.asin(tp_thr / spec.f2)
    t_cl = s2 + spec.t2 - spec.t2 / math.pi * math.asin(onset_thr / spec.f2)
    t_rb = s2 + 0.8 * spec.t2  # the impactor starts moving up here (see write_run)
    area = sum(2 * amp * dur / math.pi for _, amp, dur in spec.pulses())
    return {"onset_ms": t_on * 1e3, "F1_kN": spec.f1 / 1e3, "t_F1_ms": (spec.t0 + spec.t1 / 2) * 1e3,
            "Tp_ms": (t_end - t_on) * 1e3, "u_max_mm": spec.u_max * 1e3, "t_cl_ms": t_cl * 1e3,
            "rebound_mps": spec.v_rebound - G * (t_cl - t_rb),
            # impactor_disp_m = v_impact * (t - t0) while t > t0: E = v_impact * integral F dt
            "energy_final_J": spec.v_impact * area}


def write_run(run_dir, spec, case=None, meta_file="run.json", t_shift=0.0, extra_cols=True):
    """Write history.csv (and run.json/model.json with 'case' when case is given)."""
    os.makedirs(run_dir, exist_ok=True)
    t = time_grid(spec)
    f = force(spec, t)
    s = t - spec.t0
    u_imp = np.where(s > 0, spec.v_impact * s, 0.0)
    t_rb = spec.t0 + spec.t1 + spec.gap + 0.8 * spec.t2  # the impactor starts moving up
    v_imp = np.where(t < t_rb, spec.v_impact, -spec.v_rebound + G * (t - t_rb))
    u_mid = midspan(spec, t)
    n = len(t)
    cols = [t + t_shift, f, u_imp, v_imp, u_mid]
    if extra_cols:
        ke_imp = 0.5 * 100.0 * v_imp ** 2
        cols += [0.5 * f, 0.5 * f, 0.1 * ke_imp, 0.01 * ke_imp, ke_imp, 0.5 * ke_imp[0] - 0.1 * ke_imp + 0.1,
                 np.cumsum(f) * 1e-8, np.full(n, 1e-3), np.full(n, 2e-3), np.full(n, 3e-3), np.zeros(n),
                 np.full(n, ke_imp[0]), np.full(n, 1e-4)]
        header = HEADER
    else:
        header = ",".join(HEADER.split(",")[:5])
    np.savetxt(os.path.join(run_dir, "history.csv"), np.column_stack(cols), delimiter=",", fmt="%.12e",
               header=header, comments="")
    if case is not None:
        with open(os.path.join(run_dir, meta_file), "w") as fh:
            json.dump({"case": case}, fh)
    return t, f


def write_fields(run_dir, frames, h=0.01, lx=1.2, ly=0.1, lz=0.15, squeeze_side=False, fragment=False, extra=None):
    """Particle field files on a box lattice; frames = [(index, time_s, damage_function(x0) -> d)];
    extra: {dataset name: function(x0) -> values} written into every frame. Returns the x0 array."""
    import h5py
    fdir = os.path.join(run_dir, "fields")
    os.makedirs(fdir, exist_ok=True)
    xs = np.arange(0.5 * h, lx, h)
    ys = np.arange(0.5 * h, ly, h)
    zs = np.arange(0.5 * h, lz, h)
    x0 = np.array(np.meshgrid(xs, ys, zs, indexing="ij")).reshape(3, -1).T
    n = len(x0)
    for idx, time_s, dfun in frames:
        d = dfun(x0)
        with h5py.File(os.path.join(fdir, "particles_%05d.h5" % idx), "w") as fh:
            fh.attrs["time_s"] = time_s
            g = fh.create_group("particles")
            g["coords"] = x0 + np.array([0.0, 0.0, -1e-3]) * (time_s > 0)
            g["x0"] = x0
            g["velocity"] = np.zeros((n, 3))
            g["stress"] = np.zeros((n, 6))
            g["pressure"] = np.zeros((n, 1))
            g["damage"] = d.reshape(n, 1)
            for name, fun in (extra or {}).items():
                g[name] = fun(x0).reshape(n, 1)
            side = np.where(x0[:, 0] < 0.6, -1, 1).astype(np.int32)
            g["side"] = side.reshape(n, 1) if squeeze_side else side
            if fragment:
                frag = np.full(n, -1.0)  # as the solver writes it: reals, -1 outside fragments
                frag[(np.abs(x0[:, 0] - 0.6) < 0.02) & (x0[:, 2] < 0.02)] = 1
                g["fragment"] = frag
    return x0
