#!/usr/bin/python3
"""Independent check of a qlcc compile output folder: does the shipped C, in
closed loop, reproduce the figures the report states for its verification runs?

    shipped_loop_check.py SPEC DIR [--gcc gcc]

SPEC is the spec `qlcc compile SPEC -o DIR` was given; DIR (or DIR.failed,
whose design failed verification: its predictions only) holds report.json,
report.md, <prefix>.c/.h (qlcc_fixed.h in fixed point). Prints one line per
failed comparison ("FAIL: ..."), then "N passed, M failed"; exit 1 on failure.
"SKIP: reason" and exit 0 when out of scope: a nonlinear plant
(report.json verification.plant_model != "linear") or no C in DIR.

What is independent of qlcc:
  - the plant: read from SPEC (tf, zpk or ss), discretized by scipy.signal's
    cont2discrete (ZOH) at h = T / sub_steps (verification.simulation);
  - the controller: the emitted C itself, built by gcc
    (-std=c99 -O2 -fPIC -shared -ffp-contract=off) and called through ctypes
    with <prefix>_init(&s, y0) and u = <prefix>_step(&s, r, y), as firmware does
    (absolute values: y0 + r, y0 + y in, u0 + u out, with the spec's
    plant.operating_point {u0, y0});
  - the loop: u_k from (r_k, y(kT)), held over the sample (ZOH), y recorded
    at every sub-step (the fine grid t = j h, j = 0 .. N sub_steps);
  - the metrics: re-implemented here from the conventions stated in
    compiler/verify/step_metrics.h (MATLAB stepinfo's); no qlcc code is run.
The predictions (design.predicted, N = 1, and design.predicted_quasilinear,
v = N u) are checked on report.json's design.controller replayed in float64
with the saturation replaced by that gain, on the same runs and metrics.
Otherwise report.json's design.controller (Ac, Br, By, Bv, Cc, Dr, Dy, init_per_y)
is replayed in float64 on the same scipy plant, for diagnostics only: when a
figure differs, the figure of that replay and max |y_C - y_replay| / |step| are
printed beside it, so that a settling time that jumps because the response
grazes the 2 % band (tiny trajectory difference) is told from a loop that
really differs (a trajectory difference of the order of the band).

Runs (report.json verification.runs; RUN_KINDS maps a kind to its reference):
  "step" (or no "kind"): from rest, r = step; figures with y0 = 0.
  "transition": from rest, r = from for t < step_time_s, then to; figures of
      t >= step_time_s, times from step_time_s, y0 = from, step = to - from;
      the run lasts step_time_s + duration_s.
  "hold" {start_s, end_s, peak_to_peak_u, peak_to_peak_y, limit_cycle, met}:
      peak-to-peak of u over the samples and of y over the fine grid in
      [start_s, end_s], and the hold rule (hold_verdict) recomputed from the
      C's trajectory.
  verification.bumpless_start: re-simulated from the scipy plant's rest state
      at the level, the C started there, r held.
  verification.uncertain_plants: every plant k G of plant.uncertainty but
      the nominal one, re-simulated with the C over the same step and load
      runs; its worst figures, and no row meets whose runs miss here
      (check_uncertain_plants).
  verification.load_steps: the C holding the level from rest (r = level),
      the load step added to the plant input from the sub-step of start_s;
      peak deviation, recovery time and effort from start_s (check_load_step).
  verification.random_runs: the C holding the level under sensor noise and
      the random load drawn here by numpy (another realization, the colouring
      filter sampled here by Van Loan), the statistics after settle_s against
      the report's within twice the combined 95 % half-widths
      (check_random_runs).
Each run's checks and meets_specs are recomputed from the shipped loop's
figures against the spec's specs (and, for a step from rest unless intent is
"boost", no sample on a limit and limit usage <= 1 - effort_margin), then
verification.shipped_meets_specs.

Fixed point (q15/q31): inputs are converted as the emitted header tells the
firmware user, raw = round(value * 2^f) saturated to the integer type; the
rounding is C99 round() (half away from zero), the one `lround()` gives; ties
have probability zero for a simulated measurement. u = raw_u * 2^-f_u.

Tolerances: |mine - report| <= max(rel |report|, rel scale), where scale is
the figure's natural scale (1 for the fractions of the step: final value,
steady-state error; 100 for overshoot in percent; the actuator range hi - lo
for u; the run's duration for times; 1 for limit usage and the saturated
fraction). The `rel scale` floor is there for figures that are ~0 (a
steady-state error of 7e-15, no overshoot, no saturation), where a relative
test is meaningless: in float64 it is 1e-9 of the step for the steady-state
error. rel by numeric type:
  float64  1e-9: the C is the compiler's update bit for bit (same sum order)
           and the plants differ only by rounding in the discretization
           (measured: at most 0.6 % of the tolerance);
  float32  1e-4, not 1e-6: the float32 states reach ~7e3 (xhat2 of the
           maglev servo) while u ~ 1, so float32 rounding (6e-8 relative)
           moves u by ~4e-5 and y by 4e-6 to 1.2e-5 of the step against the
           float64 loop; the ADRC's settling time then moves by 1.1e-5 s
           (1.3e-4 relative, 24 % of this tolerance). 1e-4 of the scale is the
           bound the project's own back-to-back test uses for float32 (README);
  q15/q31  report.md's %.5g: half a unit in the 5th significant digit of the
           figure's scale (5e-5 scale), or of the figure itself when larger,
           or the quantum of y (u) in the figure's unit when coarser. The C is
           the compiler's model bit for bit, but the scipy plant differs from
           qlcc's by rounding (1e-15), and a fixed-point loop turns such a
           difference into a different rounding of y now and then: figures
           agree to what report.md prints, and a loop in a limit cycle to the
           cycle's amplitude and period (check_run).
Effort figures: the report's are of the unsaturated command u; the C returns
v = sat(u) only, so the report's figures are clamped to the limits first
(identical while the run never saturates) and saturated_fraction counts the
samples where v sits on a limit.
"""
import argparse
import ctypes
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy import linalg, signal

REPORT_MD_DIGITS = 5  # report.md prints figures with %.5g
CONTROLLER_DEFAULTS = {"intent": "inactive", "effort_margin": 0.1}  # dsl-spec/README.md


# ---------------------------------------------------------------- the plant
def plant_state_space(plant):
    """(A, B, C, D) of the spec's linear plant (dsl-spec/README.md `plant`)."""
    if "tf" in plant:
        return signal.tf2ss(plant["tf"]["num"], plant["tf"]["den"])
    if "zpk" in plant:
        z = plant["zpk"]
        as_complex = lambda v: complex(v[0], v[1]) if isinstance(v, list) else complex(v)
        zeros = [as_complex(v) for v in z.get("zeros", [])]
        poles = [as_complex(v) for v in z["poles"]]
        num, den = signal.zpk2tf(zeros, poles, z["gain"])
        return signal.tf2ss(np.real(num), np.real(den))
    if "ss" in plant:
        s = plant["ss"]
        return (np.array(s["A"], float), np.array(s["B"], float), np.array(s["C"], float),
                np.array(s.get("D", [[0.0]]), float))
    raise ValueError("plant form not linear: %s" % sorted(plant))


def scaled_plant(plant, k):
    """The spec's linear plant times k (dsl-spec/README.md plant.uncertainty)."""
    p = json.loads(json.dumps(plant))
    if "tf" in p:
        p["tf"]["num"] = [k * c for c in p["tf"]["num"]]
    elif "zpk" in p:
        p["zpk"]["gain"] = k * p["zpk"]["gain"]
    else:
        p["ss"]["C"] = [[k * c for c in row] for row in p["ss"]["C"]]
        if "D" in p["ss"]:
            p["ss"]["D"] = [[k * c for c in row] for row in p["ss"]["D"]]
    return p


class DiscretePlant:
    def __init__(self, plant, h):
        self.continuous = plant_state_space(plant)
        ad, bd, cd, dd, _ = signal.cont2discrete(self.continuous, h, method="zoh")
        self.ad, self.bd = ad, bd[:, 0]
        self.cd, self.dd = cd[0], float(dd[0, 0])

    def rest(self, y):
        """The state at rest with output y under a constant input:
        [A, B; C, 0] [x; u] = [0; y] (least squares, checked), on the
        continuous model: the ZOH keeps its equilibria, and the sampled form
        [Ad - I, Bd; C, 0] is ill conditioned at short sample times (Ad - I is
        of the order of T A)."""
        a, b, c, _ = self.continuous
        n = a.shape[0]
        m = np.zeros((n + 1, n + 1))
        m[:n, :n], m[:n, n], m[n, :n] = a, b[:, 0], c[0]
        rhs = np.zeros(n + 1)
        rhs[n] = y
        z = np.linalg.lstsq(m, rhs, rcond=None)[0]
        if np.linalg.norm(m @ z - rhs) > 1e-9 * (1.0 + abs(y)):
            return None
        self.rest_input = float(z[n])  # the input that holds it there
        return z[:n]


# ------------------------------------------------------- the emitted C (ctypes)
class EmittedController:
    """The shipped <prefix>.c, built by gcc, called in real units."""

    def __init__(self, folder, prefix, gcc, tmp, u0=0.0, y0=0.0):
        # The C takes absolute r, y and returns the absolute command when the
        # spec gives an operating point; the loop here runs in deviations.
        self.u0, self.y0 = u0, y0
        header = open(os.path.join(folder, prefix + ".h")).read()
        m = re.search(r"(\w+)\s+%s_step\s*\(\s*%s_state_t\s*\*\s*\w+\s*,\s*(\w+)\s+\w+\s*,\s*(\w+)\s+\w+\s*\)"
                      % (prefix, prefix), header)
        if not m:
            raise RuntimeError("no %s_step declaration in %s.h" % (prefix, prefix))
        self.c_type = m.group(1)
        ctype = {"double": ctypes.c_double, "float": ctypes.c_float,
                 "int16_t": ctypes.c_int16, "int32_t": ctypes.c_int32}[self.c_type]
        self.fixed = self.c_type.startswith("int")
        if self.fixed:
            bits = lambda sig: int(re.search(r"#define\s+%s_%s_FRAC_BITS\s+(\d+)" % (prefix.upper(), sig),
                                             header).group(1))
            self.frac = {s: bits(s.upper()) for s in ("r", "y", "u")}
            width = 16 if self.c_type == "int16_t" else 32
            self.raw_min, self.raw_max = -(1 << (width - 1)), (1 << (width - 1)) - 1
        helper = os.path.join(tmp, "state_size.c")
        with open(helper, "w") as f:
            f.write('#include <stddef.h>\n#include "%s.h"\nsize_t indep_state_size(void) '
                    '{ return sizeof(%s_state_t); }\n' % (prefix, prefix))
        lib = os.path.join(tmp, "lib%s.so" % prefix)
        build = subprocess.run([gcc, "-std=c99", "-O2", "-fPIC", "-shared", "-ffp-contract=off", "-I", folder,
                                "-o", lib, os.path.join(folder, prefix + ".c"), helper, "-lm"],
                               capture_output=True, text=True)
        if build.returncode:
            raise RuntimeError("gcc could not build %s.c:\n%s" % (prefix, build.stderr))
        self.lib = ctypes.CDLL(lib)
        self.lib.indep_state_size.restype = ctypes.c_size_t
        self.state = ctypes.create_string_buffer(self.lib.indep_state_size())
        self._init = getattr(self.lib, prefix + "_init")
        self._init.argtypes, self._init.restype = [ctypes.c_void_p, ctype], None
        self._step = getattr(self.lib, prefix + "_step")
        self._step.argtypes, self._step.restype = [ctypes.c_void_p, ctype, ctype], ctype

    def to_raw(self, value, sig):
        if not self.fixed:
            return value
        x = value * 2.0 ** self.frac[sig]
        x = math.copysign(math.floor(abs(x) + 0.5), x)  # C99 round(): half away from zero
        return int(min(max(x, self.raw_min), self.raw_max))

    def start(self, y0):
        ctypes.memset(self.state, 0, len(self.state))
        self._init(self.state, self.to_raw(y0 + self.y0, "y"))

    def step(self, r, y):
        u = self._step(self.state, self.to_raw(r + self.y0, "r"), self.to_raw(y + self.y0, "y"))
        return (u * 2.0 ** -self.frac["u"] if self.fixed else float(u)) - self.u0


class DesignReplay:
    """report.json design.controller in float64: v = N sat(u) with the limits
    [lo, hi], the plant's input, which the controller's own input gets too
    (step() returns it; the commands u are kept in self.u). The design's loop:
    N = 1 and its limits (diagnostics only); design.predicted: N = 1, no
    limits; design.predicted_quasilinear: the solution's N, no limits."""

    def __init__(self, c, lo=-math.inf, hi=math.inf, N=1.0):
        self.c = {k: np.array(v, float) for k, v in c.items() if k != "state_names"}
        self.lo, self.hi, self.N = lo, hi, N

    def start(self, y0):
        self.x, self.u = self.c["init_per_y"] * y0, []

    def step(self, r, y):
        c = self.c
        u = float(c["Cc"] @ self.x + c["Dr"] * r + c["Dy"] * y)
        self.u.append(u)
        v = self.N * min(max(u, self.lo), self.hi)
        self.x = c["Ac"] @ self.x + c["Br"] * r + c["By"] * y + c["Bv"] * v
        return v


# ------------------------------------------------------------ the run kinds
# Each kind maps a report run to: r_k as a function of the sample time, the
# run's length, and the segment the figures are of (start, y0, step).
def step_kind(run, duration):
    return dict(reference=lambda t: run["step"], length=duration, t0=0.0, y0=0.0, step=run["step"],
                duration=duration, label="step %g" % run["step"])


def transition_kind(run, duration):
    t_step, a, b = run["step_time_s"], run["from"], run["to"]
    return dict(reference=lambda t: a if t < t_step else b, length=t_step + duration, t0=t_step, y0=a,
                step=b - a, duration=duration, label="%g -> %g at %g s" % (a, b, t_step))


RUN_KINDS = {"step": step_kind, "transition": transition_kind}


# implementation.computation_delay of the spec being checked (main sets it):
# 1 applies the command of sample k over [t_{k+1}, t_{k+2}).
COMPUTATION_DELAY = 0


def simulate(ctrl, plant, T, sub, n_samples, reference, x0=None, load=None, held=0.0):
    """Closed loop from rest (at the origin, or at the state x0 with the
    controller started at its output): (t_fine, y_fine, t_samples, u_samples).
    load = (size, first sub-step): a load step added to the plant input.
    held: the input the plant rests with (applied first under a delay)."""
    x = np.zeros(plant.ad.shape[0]) if x0 is None else np.array(x0, float)
    ctrl.start(float(plant.cd @ x))
    y_fine, u_samples = [float(plant.cd @ x)], []
    for k in range(n_samples):
        y = float(plant.cd @ x)  # the measurement at kT (D = 0: strictly proper, checked)
        u = ctrl.step(reference(k * T), y)
        u_samples.append(u)
        applied = held if COMPUTATION_DELAY else u
        held = u
        for j in range(sub):
            d = load[0] if load is not None and k * sub + j >= load[1] else 0.0
            x = plant.ad @ x + plant.bd * (applied + d)
            y_fine.append(float(plant.cd @ x + plant.dd * u))
    h = T / sub
    return np.arange(n_samples * sub + 1) * h, np.array(y_fine), np.arange(n_samples) * T, np.array(u_samples)


# ---------------------------------------------------------------- the metrics
def crossing(t, y, i, level):
    """Time y crosses `level` between samples i-1 and i, interpolated."""
    if i == 0 or y[i] == y[i - 1]:
        return t[i]
    return t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1])


def step_metrics(t, y, y0, step, duration):
    """The conventions of compiler/verify/step_metrics.h, on the fine grid (t from 0)."""
    yn = (y - y0) / step
    window = t >= t[-1] - 0.1 * duration - 1e-12 * duration
    yf = float(np.mean(yn[window]))
    peak = float(np.max(yn))
    out = dict(final_value=yf, overshoot_pct=100.0 * max(0.0, peak - yf) / abs(yf),
               steady_state_error=abs(1.0 - yf), peak_time_s=float(t[np.argmax(yn)]))
    band = 0.02 * abs(yf)
    outside = np.nonzero(np.abs(yn - yf) > band)[0]
    if len(outside) == 0:
        out.update(settled=True, settling_time_s=float(t[0]))
    elif outside[-1] == len(yn) - 1:
        out.update(settled=False, settling_time_s=math.inf)
    else:
        i = outside[-1] + 1
        level = yf + band if yn[i - 1] > yf else yf - band
        out.update(settled=True, settling_time_s=crossing(t, yn, i, level))
    rise = []
    for frac in (0.1, 0.9):
        level = frac * yf
        hit = np.nonzero(yn >= level)[0] if yf > 0 else np.nonzero(yn <= level)[0]
        rise.append(crossing(t, yn, hit[0], level) if len(hit) else math.inf)
    out["rise_time_s"] = rise[1] - rise[0]
    return out


def effort_metrics(u, lo, hi):
    return dict(max_abs_u=float(np.max(np.abs(u))), min_u=float(np.min(u)), max_u=float(np.max(u)),
                saturated_fraction=float(np.mean((u <= lo) | (u >= hi))),
                limit_usage=max(float(np.max(u)) / hi, float(np.min(u)) / lo))


# ---------------------------------------------------------------- the check
class Checker:
    def __init__(self):
        self.passed, self.failed = 0, 0

    def fail(self, msg):
        self.failed += 1
        print("FAIL: " + msg)

    def ok(self):
        self.passed += 1


# Relative tolerance of a figure, by numeric type (the module docstring says why).
RELATIVE = {"float64": 1e-9, "float32": 1e-4, "q15": 0.5e-4, "q31": 0.5e-4}


def tolerance(numeric, ref, scale, quantum):
    """Allowed |mine - report| for a figure `ref` whose natural scale is `scale`."""
    rel = RELATIVE[numeric]
    if not math.isfinite(ref):  # "inf" (not settled, never risen): only inf agrees
        return 0.0
    tol = max(rel * abs(ref), rel * scale, quantum)
    if numeric in ("q15", "q31"):  # half a unit in the last digit report.md prints, or the quantum
        digit = 0.5 * 10.0 ** (math.floor(math.log10(abs(ref))) - (REPORT_MD_DIGITS - 1)) if ref else 0.0
        tol = max(rel * scale, digit, quantum)
    return tol


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("spec")
    ap.add_argument("dir")
    ap.add_argument("--gcc", default="gcc")
    args = ap.parse_args()
    spec = json.load(open(args.spec))
    folder = args.dir
    if not os.path.isfile(os.path.join(folder, "report.json")):
        folder = args.dir.rstrip("/") + ".failed"
        if not os.path.isfile(os.path.join(folder, "report.json")):
            print("FAIL: no report.json in %s" % args.dir)
            return 1
    report = json.load(open(os.path.join(folder, "report.json")))
    ver = report["verification"]
    if not ver or ver.get("plant_model") != "linear":
        print("SKIP: verification.plant_model is %r, not linear" % (ver or {}).get("plant_model"))
        return 0
    impl = spec["implementation"]
    prefix, T = impl["prefix"], impl["sample_time_s"]
    global COMPUTATION_DELAY
    COMPUTATION_DELAY = int(impl.get("computation_delay", 0))
    numeric = impl.get("numeric", "float64")
    sim = ver["simulation"]
    sub = int(sim["sub_steps"])
    if not (report.get("codegen", {}).get("emitted") and os.path.exists(os.path.join(folder, prefix + ".c"))):
        # A design that failed verification ships no C; its predictions are
        # still the report's and are checked.
        plant = DiscretePlant(spec["plant"], T / sub)
        if not report["design"].get("controller") or plant.dd != 0.0:
            print("SKIP: no C emitted in %s, and no controller or a biproper plant" % folder)
            return 0
        chk = Checker()
        check_predictions(chk, report, ver, plant, T, sub, sim)
        print("no C emitted in %s: the predictions only\n%d passed, %d failed" % (folder, chk.passed, chk.failed))
        return 1 if chk.failed else 0
    # The operating point and the limits as deviations from it (the spec
    # language's plant.operating_point and actuator.saturation or .range).
    op = spec["plant"].get("operating_point", {"u0": 0.0, "y0": 0.0})
    u0, y0 = float(op["u0"]), float(op["y0"])
    if "range" in spec["actuator"]:
        lo, hi = spec["actuator"]["range"]["min"] - u0, spec["actuator"]["range"]["max"] - u0
    else:
        lo, hi = spec["actuator"]["saturation"]["min"], spec["actuator"]["saturation"]["max"]
    ctl_spec = dict(CONTROLLER_DEFAULTS, **spec["controller"])
    plant = DiscretePlant(spec["plant"], T / sub)
    if plant.dd != 0.0:
        print("SKIP: the plant is biproper (D = %g): y(kT) depends on u_k, a loop this check does not model"
              % plant.dd)
        return 0
    chk = Checker()
    with tempfile.TemporaryDirectory(prefix="shipped_loop_") as tmp:
        try:
            ctrl = EmittedController(folder, prefix, args.gcc, tmp, u0, y0)
        except (RuntimeError, OSError, KeyError, AttributeError) as e:
            print("FAIL: the emitted C: %s\n0 passed, 1 failed" % e)
            return 1
        if ctrl.c_type != {"float64": "double", "float32": "float", "q15": "int16_t",
                           "q31": "int32_t"}[numeric]:
            chk.fail("%s.h steps in %s, the spec says %s" % (prefix, ctrl.c_type, numeric))
        else:
            chk.ok()
        replay = DesignReplay(report["design"]["controller"], lo, hi)
        verdicts = []
        for index, run in enumerate(ver["runs"]):
            verdicts.append(check_run(chk, index, run, ctrl, replay, plant, T, sub, sim, spec, ctl_spec,
                                      numeric, lo, hi))
        for index, run in enumerate(ver.get("load_steps", [])):
            verdicts.append(check_load_step(chk, index, run, ctrl, plant, T, sub, sim, spec, ctl_spec, numeric,
                                            lo, hi))
        verdicts += check_random_runs(chk, ver, ctrl, plant, T, sub, spec, lo, hi)
        check_uncertain_plants(chk, ver, ctrl, T, sub, sim, spec, ctl_spec, numeric, lo, hi)
        check_predictions(chk, report, ver, plant, T, sub, sim)
        bumpless = check_bumpless(chk, ver, ctrl, plant, T, sub, spec, numeric, lo, hi)
        if bumpless is not None:
            verdicts.append(bumpless)
        if "shipped_meets_specs" in ver or "meets_specs" in ver:
            key = "shipped_meets_specs" if "shipped_meets_specs" in ver else "meets_specs"
            if ver[key] == all(verdicts):
                chk.ok()
            else:
                chk.fail("verification.%s %s, the shipped loop's runs give %s" % (key, ver[key], all(verdicts)))
    print("%d passed, %d failed" % (chk.passed, chk.failed))
    return 1 if chk.failed else 0


def check_run(chk, index, run, ctrl, replay, plant, T, sub, sim, spec, ctl_spec, numeric, lo, hi):
    kind = run.get("kind", "step")
    if kind not in RUN_KINDS:
        chk.fail("run %d: unknown kind %r" % (index, kind))
        return False
    setup = RUN_KINDS[kind](run, run.get("duration_s", sim["duration_s"]))
    name = "run %d (%s %s)" % (index, kind, run.get("name", setup["label"]))
    n = int(round(setup["length"] / T))
    traj = {}
    for who, c in (("C", ctrl), ("replay", replay)):
        t, y, ts, u = simulate(c, plant, T, sub, n, setup["reference"])
        seg, seg_u = t >= setup["t0"] - 1e-9 * T, ts >= setup["t0"] - 1e-9 * T
        fig = step_metrics(t[seg] - setup["t0"], y[seg], setup["y0"], setup["step"], setup["duration"])
        fig.update(effort_metrics(u[seg_u], lo, hi))
        traj[who] = dict(t=t, y=y, ts=ts, u=u, fig=fig)
    mine, other = traj["C"]["fig"], traj["replay"]["fig"]
    dy = float(np.max(np.abs(traj["C"]["y"] - traj["replay"]["y"]))) / abs(setup["step"])
    du = float(np.max(np.abs(traj["C"]["u"] - traj["replay"]["u"])))
    step = abs(setup["step"])
    qy = 2.0 ** -ctrl.frac["y"] / step if ctrl.fixed else 0.0
    qu = 2.0 ** -ctrl.frac["u"] if ctrl.fixed else 0.0
    # A fixed-point loop in a limit cycle is sensitive to the last bit of the
    # plant's state: a plant discretized by another implementation (1e-15
    # apart) shifts the cycle's phase, so the figures it touches agree only to
    # within the cycle's own amplitude (y) and period (times), as the report
    # states them in the run's hold.
    hold = run.get("hold", {})
    cycling = ctrl.fixed and hold.get("limit_cycle") is True
    cy = float(hold["peak_to_peak_y"]) / step if cycling else 0.0
    ct = float(hold["period_s"]) if cycling and hold.get("period_s") is not None else 0.0
    # The same holds for float32 where its rounding moves the loop visibly
    # (dy, the C's distance from the float64 replay, above the float32
    # tolerance): the report's float32 loop and the C differ by the plant's
    # last bits, which the rounding amplifies up to its own effect dy on y,
    # and a band crossing moves by up to a sample.
    if numeric == "float32" and dy > RELATIVE["float32"]:
        cy, ct = max(cy, dy), max(ct, T)
    scales = {  # figure -> (scale, fixed-point quantum in the figure's unit)
        "final_value": (1.0, qy + cy), "steady_state_error": (1.0, qy + cy),
        "overshoot_pct": (100.0, 100 * (qy + cy)),
        "settling_time_s": (setup["duration"], ct), "rise_time_s": (setup["duration"], ct),
        "peak_time_s": (setup["duration"], ct),
        "max_abs_u": (hi - lo, qu), "min_u": (hi - lo, qu), "max_u": (hi - lo, qu),
        "limit_usage": (1.0, qu / min(hi, -lo)), "saturated_fraction": (1.0, 1.0 / n)}
    reported = {k: float(run[k]) for k in scales if k in run}  # float(): the report writes inf as "inf"
    if "min_u" in run and "max_u" in run and not lo <= run["min_u"] <= run["max_u"] <= hi:
        # The report's u is before the saturation, the C returns v = sat(u): clamp the report's.
        reported["min_u"], reported["max_u"] = max(run["min_u"], lo), min(run["max_u"], hi)
        reported["max_abs_u"] = max(-reported["min_u"], reported["max_u"])
        reported["limit_usage"] = max(reported["max_u"] / hi, reported["min_u"] / lo)
    agree = lambda a, ref, tol: math.isinf(ref) and math.isinf(a) or abs(a - ref) <= tol
    # The peak time of a response whose peak stands above the final value by
    # no more than ten times the overshoot's own tolerance is where a flat top
    # happens to be highest: two correct loops put it anywhere on the top.
    if "overshoot_pct" in reported and "peak_time_s" in reported:
        os_scale, os_quantum = scales["overshoot_pct"]
        if reported["overshoot_pct"] <= 10.0 * tolerance(numeric, reported["overshoot_pct"], os_scale, os_quantum):
            del reported["peak_time_s"]
    for k, ref in sorted(reported.items()):
        scale, quantum = scales[k]
        tol = tolerance(numeric, ref, scale, quantum)
        if agree(mine[k], ref, tol):
            chk.ok()
        else:
            chk.fail("%s: %s = %.17g, report %.17g (|diff| %.3g > tol %.3g); replay of design.controller "
                     "%.17g; max |y_C - y_replay| / |step| = %.3g (2 %% band %.3g), max |u_C - u_replay| = %.3g"
                     % (name, k, mine[k], ref, abs(mine[k] - ref), tol, other[k], dy,
                        0.02 * abs(mine["final_value"]), du))
        if not agree(other[k], ref, tolerance("float64", ref, scale, 0.0)):
            print("NOTE: %s: the float64 replay of design.controller gives %s = %.17g, report %.17g: the "
                  "diagnostics' reference is not the reported loop" % (name, k, other[k], ref))
    if "settled" in run:
        if run["settled"] == mine["settled"]:
            chk.ok()
        else:
            chk.fail("%s: settled %s, report %s" % (name, mine["settled"], run["settled"]))
    y_tolerance = output_resolution_needed(spec, step)
    if "hold" in run:
        check_hold(chk, name, run["hold"], traj["C"], numeric, hi - lo, step, qu, qy * step,
                   command_resolution(numeric, ctrl, lo, hi), y_tolerance)
    met = recompute_checks(mine, spec.get("specs", {}), ctl_spec, run.get("kind", "step"))
    if "hold" in run:
        met["hold"] = hold_verdict(traj["C"], run["hold"]["start_s"], run["hold"]["end_s"],
                                   command_resolution(numeric, ctrl, lo, hi), hi - lo, y_tolerance)[1]
    for c in run.get("checks", []):
        if c["metric"] in met and met[c["metric"]] != c["met"]:
            chk.fail("%s: check %s met=%s in the report, %s for the shipped loop (%s = %.6g, limit %g)"
                     % (name, c["metric"], c["met"], met[c["metric"]], c["metric"], mine[c["metric"]],
                        c["limit"]))
    verdict = all(met.values())
    if run.get("meets_specs", verdict) == verdict:
        chk.ok()
    else:
        chk.fail("%s: meets_specs %s in the report, %s for the shipped loop (%s)"
                 % (name, run["meets_specs"], verdict, ", ".join(k for k, v in met.items() if not v)))
    return verdict


def check_predictions(chk, report, ver, plant, T, sub, sim):
    """design.predicted (N = 1) and design.predicted_quasilinear (v = N u):
    the verification's steps from rest (kind "step"), each of the
    prediction's duration_s, on DesignReplay, figures by step_metrics, the
    worst over those runs, as report.json's conventions state. The
    verification's ladder adds smaller steps to the declared ones; the
    predicted loops are linear, so their normalized figures are the same at
    every size and max |u| is the largest step's: the worst is the declared
    steps' either way."""
    for key in ("predicted", "predicted_quasilinear"):
        p = report["design"].get(key)
        if not p:
            continue
        N = float(p.get("N", 1.0))
        replay = DesignReplay(report["design"]["controller"], N=N)
        worst = dict(overshoot_pct=0.0, settling_time_s=0.0, rise_time_s=0.0, steady_state_error=0.0,
                     max_abs_u=0.0, saturated_fraction=0.0)
        for run in ver["runs"]:
            kind = run.get("kind", "step")
            if kind != "step":
                continue
            setup = RUN_KINDS[kind](run, float(p["duration_s"]))
            t, y, ts, _ = simulate(replay, plant, T, sub, int(round(setup["length"] / T)), setup["reference"])
            seg = t >= setup["t0"] - 1e-9 * T
            fig = step_metrics(t[seg] - setup["t0"], y[seg], setup["y0"], setup["step"], setup["duration"])
            fig["max_abs_u"] = float(np.max(np.abs(replay.u)))
            fig["saturated_fraction"] = 0.0  # no limits: never saturated
            for k in worst:
                worst[k] = max(worst[k], fig[k])
        for k, want in worst.items():
            got = float(p[k])
            # Times cross the 2 % band or the 10/90 % levels by interpolation
            # on the fine grid, where 1e-12 of trajectory moves them by 1e-12
            # of the sample; the others are values of the trajectory, to 1e-9
            # of themselves or absolutely (the steady-state error, a fraction
            # of the step, is 1e-15 for a loop with integral action: rounding).
            tol = 1e-9 * max(1.0, abs(want)) + (1e-9 * T if k.endswith("_time_s") else 0.0)
            if math.isfinite(want) and abs(got - want) <= tol or got == want:
                chk.ok()
            else:
                chk.fail("design.%s.%s (N = %.17g) = %.17g, the replay of design.controller with v = N u gives "
                         "%.17g" % (key, k, N, got, want))


def load_step_metrics(t, y, level, start, band):
    """The conventions of compiler/verify/verify_design.h's LoadStepRun, on the
    fine grid from `start` on: peak |y - level| and its time, and the recovery
    time (to the first fine point after the last one outside the band; 0 if
    none is outside, inf if the last one is)."""
    seg = t >= start - 1e-9
    ts, dev = t[seg] - start, np.abs(y[seg] - level)
    i = int(np.argmax(dev))
    out = dict(peak_deviation=float(dev[i]), peak_time_s=float(ts[i]))
    outside = np.nonzero(dev > band)[0]
    if len(outside) == 0:
        out["recovery_time_s"] = 0.0
    elif outside[-1] == len(dev) - 1:
        out["recovery_time_s"] = math.inf
    else:
        out["recovery_time_s"] = float(ts[outside[-1] + 1])
    return out


def check_load_step(chk, index, run, ctrl, plant, T, sub, sim, spec, ctl_spec, numeric, lo, hi):
    """A load step run (dsl-spec/README.md `disturbance`): the loop holds the
    level from t = 0, d steps at start_s; figures re-measured on the C's loop
    against the scipy plant, checks recomputed from the spec."""
    level, size, start = float(run["level"]), float(run["size"]), float(run["start_s"])
    name = "load step %d (d = %g at level %g from %g s)" % (index, size, level, start)
    first = int(round(start / T))
    n = first + int(round(float(sim["duration_s"]) / T))
    # The recovery band, from the spec: the settling band of the largest step.
    band = 0.02 * float(spec["reference"]["step"]["max"])
    if abs(float(run["band"]) - band) <= 1e-12 * band:
        chk.ok()
    else:
        chk.fail("%s: band %.17g, the spec gives %.17g" % (name, run["band"], band))
    t, y, ts, u = simulate(ctrl, plant, T, sub, n, lambda _t: level, load=(size, first * sub))
    fig = load_step_metrics(t, y, level, first * T, band)
    fig.update(effort_metrics(u[first:], lo, hi))
    qy = 2.0 ** -ctrl.frac["y"] if ctrl.fixed else 0.0
    qu = 2.0 ** -ctrl.frac["u"] if ctrl.fixed else 0.0
    h = T / sub
    scales = {"peak_deviation": (band, qy), "peak_time_s": (sim["duration_s"], h),
              "recovery_time_s": (sim["duration_s"], h), "max_abs_u": (hi - lo, qu), "min_u": (hi - lo, qu),
              "max_u": (hi - lo, qu), "limit_usage": (1.0, qu / min(hi, -lo)), "saturated_fraction": (1.0, 1.0 / n)}
    for k, (scale, quantum) in sorted(scales.items()):
        ref = float(run[k])
        tol = tolerance(numeric, ref, scale, quantum)
        if math.isinf(ref) and math.isinf(fig[k]) or abs(fig[k] - ref) <= tol:
            chk.ok()
        else:
            chk.fail("%s: %s = %.17g, report %.17g (|diff| %.3g > tol %.3g)" % (name, k, fig[k], ref,
                                                                               abs(fig[k] - ref), tol))
    bounds = spec.get("specs", {}).get("disturbance", {})
    met = {k: fig[k] <= bounds[k] for k in ("peak_deviation", "recovery_time_s") if k in bounds}
    if ctl_spec["intent"] != "boost":
        met["saturated_fraction"] = fig["saturated_fraction"] <= 0.0
        met["limit_usage"] = fig["limit_usage"] <= 1.0 - ctl_spec["effort_margin"]
    reported = {c["metric"]: c["met"] for c in run["checks"]}
    if reported == met:
        chk.ok()
    else:
        chk.fail("%s: checks %s in the report, %s for the shipped loop" % (name, reported, met))
    verdict = all(met.values())
    if run["meets_specs"] == verdict:
        chk.ok()
    else:
        chk.fail("%s: meets_specs %s in the report, %s for the shipped loop" % (name, run["meets_specs"], verdict))
    return verdict


def butterworth_sampled(omega, h):
    """The unit-H2 third-order Butterworth colouring filter of qlc-theory.md
    section 2, F(s) = sqrt(3/omega) omega^3 / (s^3 + 2 omega s^2 + 2 omega^2 s
    + omega^3), sampled exactly at step h for unit white noise (Van Loan):
    (Ad, G, C) with x+ = Ad x + G w, w ~ N(0, I), value = C x, and its
    stationary covariance P for the first state."""
    a, b, c, _ = signal.tf2ss([math.sqrt(3.0 / omega) * omega ** 3], [1.0, 2 * omega, 2 * omega ** 2, omega ** 3])
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n], m[:n, n:], m[n:, n:] = -a, b @ b.T, a.T
    e = linalg.expm(m * h)
    ad = e[n:, n:].T
    qd = ad @ e[:n, n:]
    w, v = np.linalg.eigh(0.5 * (qd + qd.T))
    g = v @ np.diag(np.sqrt(np.clip(w, 0.0, None)))
    p = linalg.solve_continuous_lyapunov(a, -b @ b.T)
    return ad, g, c[0], p


def coloured_noise(rng, sigma, omega, h, count):
    """count samples of sigma (F w) at step h, stationary: the recursion
    x+ = Ad x + G w from x = 0 as three IIR filters (scipy.signal.lfilter),
    one per component of w, after a warm-up of 40 / omega (twenty times the
    slowest mode's 2 / omega) that is dropped."""
    ad, g, c, _ = butterworth_sampled(omega, h)
    warm = int(math.ceil(40.0 / (omega * h)))
    total = count + warm
    w = rng.standard_normal((total, 3))
    out = np.zeros(total)
    for i in range(3):
        # value_k = C x_k with x_k = sum_{j<k} Ad^(k-1-j) G w_j (+ Ad^k x0): the
        # strictly proper C (zI - Ad)^-1 G of each component, its delay included.
        num, den = signal.ss2tf(ad, g[:, i:i + 1], c[np.newaxis, :], [[0.0]])
        out += signal.lfilter(num[0], den, w[:, i])
    return sigma * out[warm:]


def check_random_runs(chk, ver, ctrl, plant, T, sub, spec, lo, hi):
    """verification.random_runs (dsl-spec/README.md `noise`): the C against the
    scipy plant with sensor noise and the random load drawn here (numpy's
    generator, not qlcc's), at each level: r = level from t = 0, statistics
    after settle_s over the same number of samples. Another realization of the
    same random inputs, so the report's figures must agree within twice the
    combined 95 % half-widths (batch means here too); its checks are recomputed
    from the spec."""
    runs = ver.get("random_runs", [])
    noise = spec.get("noise")
    load = next((d["random"] for d in (spec["disturbance"] if isinstance(spec.get("disturbance"), list)
                                       else [spec.get("disturbance", {})]) if "random" in d), None)
    if noise is None and load is None:
        if runs:
            chk.fail("random runs in the report, and the spec has no noise and no random disturbance")
        return []
    step = spec["reference"].get("step")
    levels = [0.0, step["max"], step.get("min", -step["max"])] if step else [0.0]
    if [float(r["level"]) for r in runs] == levels:
        chk.ok()
    else:
        chk.fail("random runs at levels %s, the spec's levels are %s" % ([r["level"] for r in runs], levels))
    rng = np.random.default_rng(20240601)
    h = T / sub
    ad_t = np.linalg.matrix_power(plant.ad, sub)
    bd_t = sum(np.linalg.matrix_power(plant.ad, j) @ plant.bd for j in range(sub))
    # The load held over sub-step j of a sample reaches the state at the next sample through Ad^(sub-1-j) Bd.
    paths = np.array([np.linalg.matrix_power(plant.ad, sub - 1 - j) @ plant.bd for j in range(sub)])
    bounds = {"sigma_u": spec.get("specs", {}).get("noise", {}).get("sigma_u"),
              "sigma_y": spec.get("specs", {}).get("disturbance", {}).get("sigma_y")}
    if spec.get("specs", {}).get("noise", {}).get("sigma_u_pct") is not None:
        bounds["sigma_u"] = spec["specs"]["noise"]["sigma_u_pct"] / 100.0 * 0.5 * (hi - lo)
    verdicts = []
    for run in runs:
        level = float(run["level"])
        if any(not isinstance(run[k]["value"], (int, float)) for k in ("sigma_u", "mu_u", "sigma_y")):
            chk.fail("random run at level %g: no figures in the report (%s)" % (level, run["sigma_u"]))
            verdicts.append(False)
            continue
        settle = int(round(float(run["settle_s"]) / T))
        count = int(run["samples"])
        n = settle + count
        d = coloured_noise(rng, load["sigma"], load["bandwidth"], h, n * sub) + load.get("mean", 0.0) \
            if load else np.zeros(n * sub)
        pushes = d.reshape(n, sub) @ paths
        if noise is None:
            meas = np.zeros(n)
        elif "bandwidth" in noise:
            meas = coloured_noise(rng, noise["sigma"], noise["bandwidth"], T, n)
        else:
            meas = noise["sigma"] * rng.standard_normal(n)
        x = np.zeros(plant.ad.shape[0])
        ctrl.start(0.0)
        held, us, ys = 0.0, np.zeros(n), np.zeros(n)
        for k in range(n):
            y = float(plant.cd @ x)
            v = ctrl.step(level, y + meas[k])
            us[k], ys[k] = v, y
            applied = held if COMPUTATION_DELAY else v
            held = v
            x = ad_t @ x + bd_t * applied + pushes[k]
        name = "random run at level %g" % level
        # The C returns v = sat(u): the samples on a limit stand for those
        # outside it (u itself is not observable here), so sigma_u is compared
        # only where the run saturates less than 1 % of the time.
        u, yd = us[settle:settle + count], ys[settle:settle + count] - level
        per = count // 20
        batches = [slice(i * per, (i + 1) * per) for i in range(20)]
        def estimate(f):
            values = np.array([f(b) for b in batches])
            return f(slice(0, 20 * per)), 2.093 * values.std(ddof=1) / math.sqrt(20)
        mine = {"sigma_u": estimate(lambda b: u[b].std()), "mu_u": estimate(lambda b: u[b].mean()),
                "sigma_y": estimate(lambda b: math.sqrt(np.mean(yd[b] ** 2)))}
        inside = float(np.mean((u > lo) & (u < hi)))
        for key, (value, hw) in mine.items():
            if key != "sigma_y" and run["saturated_fraction"] > 0.01:
                continue
            ref = run[key]
            allowed = 2.0 * math.hypot(hw, ref["half_width_95"])
            if abs(value - ref["value"]) <= allowed:
                chk.ok()
            else:
                chk.fail("%s: %s = %.6g +- %.3g here, report %.6g +- %.3g (|diff| %.3g > %.3g)"
                         % (name, key, value, hw, ref["value"], ref["half_width_95"], abs(value - ref["value"]),
                            allowed))
        # The fraction inside the limits: a binomial proportion of correlated
        # samples; within 0.01 plus five of its naive standard errors.
        naive = math.sqrt(max(inside * (1.0 - inside), 1e-12) / count)
        if abs(inside - run["N"]) <= 0.01 + 5.0 * naive:
            chk.ok()
        else:
            chk.fail("%s: fraction inside the limits %.6g here, report N %.6g" % (name, inside, run["N"]))
        met = {k: run[k]["value"] <= b for k, b in bounds.items() if b is not None and (k != "sigma_y" or load)}
        mine_met = {k: mine[k][0] <= b for k, b in bounds.items() if b is not None and (k != "sigma_y" or load)}
        reported = {c["metric"]: c["met"] for c in run["checks"]}
        if reported == met:
            chk.ok()
        else:
            chk.fail("%s: checks %s in the report, %s from its own figures" % (name, reported, met))
        # A bound within the statistical spread of the estimate cannot tell
        # the two realizations apart (the report's own realization decides
        # there); elsewhere they must agree.
        verdict = {}
        for k, b in bounds.items():
            if k not in met:
                continue
            if abs(run[k]["value"] - b) > 2.0 * math.hypot(mine[k][1], run[k]["half_width_95"]):
                if met[k] == mine_met[k]:
                    chk.ok()
                else:
                    chk.fail("%s: %s %.6g here against the bound %g, the report says %s" % (name, k, mine[k][0], b,
                                                                                       met[k]))
                verdict[k] = mine_met[k]
            else:
                verdict[k] = met[k]
        if run["meets_specs"] == all(verdict.values()):
            chk.ok()
        else:
            chk.fail("%s: meets_specs %s in the report, checks %s" % (name, run["meets_specs"], verdict))
        verdicts.append(all(verdict.values()))
    return verdicts


def check_uncertain_plants(chk, ver, ctrl, T, sub, sim, spec, ctl_spec, numeric, lo, hi):
    """verification.uncertain_plants: each row's worst figures, re-measured by
    running the C over the report's step and load runs on the scipy plant
    times the row's gain; a row that says it meets must have every run's
    checks met here (a row that misses may do so on the hold or the bumpless
    start, which are not re-run)."""
    u = ver.get("uncertain_plants")
    if u is None:
        return
    lo_k, hi_k = spec["plant"]["uncertainty"]["gain"]
    corners = sorted(r["gain"] for r in u["plants"] if r["kind"] == "corner")
    if corners == sorted(k for k in (lo_k, hi_k) if k != 1.0):
        chk.ok()
    else:
        chk.fail("uncertain plants: corners %s, the spec's range [%g, %g]" % (corners, lo_k, hi_k))
    for row in u["plants"]:
        if row["kind"] == "nominal":
            continue
        k = float(row["gain"])
        if not lo_k <= k <= hi_k:
            chk.fail("uncertain plant k = %g outside [%g, %g]" % (k, lo_k, hi_k))
        plant = DiscretePlant(scaled_plant(spec["plant"], k), T / sub)
        worst = dict(overshoot_pct=0.0, settling_time_s=0.0, rise_time_s=0.0, steady_state_error=0.0,
                     limit_usage=0.0)
        met = True
        for run in ver["runs"]:
            kind = run.get("kind", "step")
            setup = RUN_KINDS[kind](run, run.get("duration_s", sim["duration_s"]))
            n = int(round(setup["length"] / T))
            t, y, ts, uu = simulate(ctrl, plant, T, sub, n, setup["reference"])
            seg, seg_u = t >= setup["t0"] - 1e-9 * T, ts >= setup["t0"] - 1e-9 * T
            fig = step_metrics(t[seg] - setup["t0"], y[seg], setup["y0"], setup["step"], setup["duration"])
            fig.update(effort_metrics(uu[seg_u], lo, hi))
            for key in ("overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error"):
                worst[key] = max(worst[key], fig[key])
            if kind == "step":
                worst["limit_usage"] = max(worst["limit_usage"], fig["limit_usage"])
            met = met and all(recompute_checks(fig, spec.get("specs", {}), ctl_spec, kind).values())
        band = 0.02 * float(spec["reference"]["step"]["max"])
        bounds = spec.get("specs", {}).get("disturbance", {})
        for run in ver.get("load_steps", []):
            first = int(round(float(run["start_s"]) / T))
            n = first + int(round(float(sim["duration_s"]) / T))
            t, y, ts, uu = simulate(ctrl, plant, T, sub, n, lambda _t, lv=float(run["level"]): lv,
                                    load=(float(run["size"]), first * sub))
            fig = load_step_metrics(t, y, float(run["level"]), first * T, band)
            fig.update(effort_metrics(uu[first:], lo, hi))
            worst["limit_usage"] = max(worst["limit_usage"], fig["limit_usage"])
            met = met and all(fig[b] <= bounds[b] for b in ("peak_deviation", "recovery_time_s") if b in bounds)
            if ctl_spec["intent"] != "boost":
                met = met and fig["saturated_fraction"] <= 0.0 and fig["limit_usage"] <= 1.0 - ctl_spec["effort_margin"]
        scales = {"overshoot_pct": 100.0, "settling_time_s": sim["duration_s"], "rise_time_s": sim["duration_s"],
                  "steady_state_error": 1.0, "limit_usage": 1.0}
        for key, scale in sorted(scales.items()):
            ref = float(row[key])
            # A band crossing may move by a fine step when the plants differ by rounding.
            quantum = T / sub if key.endswith("_s") else (2.0 ** -ctrl.frac["u"] / min(hi, -lo) if ctrl.fixed else 0.0)
            tol = tolerance(numeric, ref, scale, quantum)
            if math.isinf(ref) and math.isinf(worst[key]) or abs(worst[key] - ref) <= tol:
                chk.ok()
            else:
                chk.fail("uncertain plant k = %.6g: %s = %.17g, report %.17g (tol %.3g)"
                         % (k, key, worst[key], ref, tol))
        # One way only: a row may also miss on what is not re-run here (the
        # hold, the bumpless start, the sampled loop's stability).
        if row["meets_specs"] and not met:
            chk.fail("uncertain plant k = %.6g: meets_specs true in the report, the runs here miss a spec" % k)
        else:
            chk.ok()


def hold_verdict(tr, a, b, resolution, u_range, y_tolerance):
    """The hold rule of report.md (compiler/verify/hold_analysis.h states it):
    (limit_cycle, met) from the C's own trajectory over [a, b]."""
    eps = 1e-9 * (b - a + 1.0)
    mid = a + 0.5 * (b - a)
    ptp = lambda v, t, lo, hi: float(np.ptp(v[(t >= lo - eps) & (t <= hi + eps)])) if len(v) else 0.0
    early, late = ptp(tr["u"], tr["ts"], a, mid), ptp(tr["u"], tr["ts"], mid, b)
    dither = 2.0 * resolution + 1e-9 * u_range
    cycle = late > dither and late > 0.5 * early
    late_y, all_y, all_u = ptp(tr["y"], tr["t"], mid, b), ptp(tr["y"], tr["t"], a, b), ptp(tr["u"], tr["ts"], a, b)
    met = late_y <= y_tolerance and (not cycle or (all_y <= y_tolerance and all_u <= dither + 0.01 * u_range))
    return cycle, met


def check_hold(chk, name, hold, tr, numeric, u_scale, y_scale, qu, qy, resolution=None, y_tolerance=None):
    a, b = hold["start_s"], hold["end_s"]
    if resolution is not None and "met" in hold:
        cycle, met = hold_verdict(tr, a, b, resolution, u_scale, y_tolerance)
        # A cycling fixed-point loop's phase is not reproducible (check_run):
        # its verdict is compared, its flag only where the loop is at rest.
        if met == hold["met"] and (cycle == hold["limit_cycle"] or numeric in ("q15", "q31")):
            chk.ok()
        else:
            chk.fail("%s: hold limit_cycle %s met %s in the report, %s %s for the C" %
                     (name, hold["limit_cycle"], hold["met"], cycle, met))
    eps = 1e-9 * (b - a + 1.0)
    u = tr["u"][(tr["ts"] >= a - eps) & (tr["ts"] <= b + eps)]
    y = tr["y"][(tr["t"] >= a - eps) & (tr["t"] <= b + eps)]
    for key, values, scale, quantum in (("peak_to_peak_u", u, u_scale, qu), ("peak_to_peak_y", y, y_scale, qy)):
        if key not in hold:
            continue
        mine = float(np.ptp(values)) if len(values) else 0.0
        tol = tolerance(numeric, hold[key], scale, quantum)
        cycling = numeric in ("q15", "q31") and hold.get("limit_cycle") is True
        # A fixed-point limit cycle's peak-to-peak depends on its phase and on
        # which roundings a 1e-15 plant difference flips (check_run): within a
        # factor 3 of the report's (the maglev ADRC in q31 cycles with y
        # peak-to-peak from 1.8e-5 to 3.9e-5 across the runs of one loop).
        close = abs(mine - hold[key]) <= tol or (cycling and hold[key] / 3.0 <= mine <= 3.0 * hold[key])
        if close:
            chk.ok()
        else:
            chk.fail("%s: hold [%g, %g] %s = %.17g, report %.17g (|diff| %.3g > tol %.3g%s)"
                     % (name, a, b, key, mine, hold[key], abs(mine - hold[key]), tol,
                        ", and not within a factor 3 of a limit cycle's" if cycling else ""))


def output_resolution_needed(spec, step):
    """A quarter of the steady-state error tolerance (default 1 %) of the step (dsl-spec/README.md)."""
    return 0.25 * spec.get("specs", {}).get("steady_state_error", 0.01) * abs(step)


def command_resolution(numeric, ctrl, lo, hi):
    """The step between neighbouring commands: u's LSB, float32's spacing at the larger limit, 0."""
    if ctrl.fixed:
        return 2.0 ** -ctrl.frac["u"]
    return float(np.finfo(np.float32).eps) * max(abs(lo), abs(hi)) if numeric == "float32" else 0.0


def check_bumpless(chk, ver, ctrl, plant, T, sub, spec, numeric, lo, hi):
    """The plant at rest at y = level, the C started there, r held: y must stay
    inside the settling band (2 % of the level) and the hold rule hold."""
    b = ver.get("bumpless_start", {})
    if "level" not in b:
        return None
    level = float(b["level"])
    x0 = plant.rest(level)
    if x0 is None:
        chk.fail("bumpless start: the scipy plant has no rest at %g, the report ran one" % level)
        return False
    n = int(round(float(ver["simulation"]["duration_s"]) / T))
    t, y, ts, u = simulate(ctrl, plant, T, sub, n, lambda _t: level, x0, held=plant.rest_input)
    peak = float(np.max(np.abs(y - level)))
    tol = tolerance(numeric, float(b["peak_deviation"]), abs(level), 2.0 ** -ctrl.frac["y"] if ctrl.fixed else 0.0)
    tol = max(tol, 1e-12 * abs(level))  # a deviation at the rounding level of the rest state
    if abs(peak - float(b["peak_deviation"])) <= tol:
        chk.ok()
    else:
        chk.fail("bumpless start at %g: peak deviation %.17g, report %.17g (tol %.3g)"
                 % (level, peak, float(b["peak_deviation"]), tol))
    hold_met = hold_verdict(dict(t=t, y=y, ts=ts, u=u), 0.5 * t[-1], t[-1], command_resolution(numeric, ctrl, lo, hi),
                            hi - lo, output_resolution_needed(spec, level))[1]
    met = peak <= 0.02 * abs(level) and hold_met
    if met == b["met"]:
        chk.ok()
    else:
        chk.fail("bumpless start at %g: met %s in the report, %s for the C" % (level, b["met"], met))
    return met


def recompute_checks(fig, specs, ctl, kind):
    """metric -> met, against the spec (dsl-spec/README.md `specs`, `controller`).
    The transition between the extremes is a larger step than any declared
    one: its response is judged, its actuator may saturate (dsl-spec/README.md)."""
    met = {}
    for key in ("overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error"):
        if key in specs:
            met[key] = fig[key] <= specs[key] and (key != "settling_time_s" or fig["settled"])
    if ctl["intent"] != "boost" and kind == "step":
        met["saturated_fraction"] = fig["saturated_fraction"] <= 0.0
        met["limit_usage"] = fig["limit_usage"] <= 1.0 - ctl["effort_margin"]
    return met


if __name__ == "__main__":
    sys.exit(main())
