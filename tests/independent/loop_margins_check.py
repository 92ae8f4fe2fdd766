#!/usr/bin/python3
"""Independent check of the stability margins a qlcc report states
(report.json verification.sampled_loop):

    loop_margins_check.py SPEC DIR

SPEC is the spec `qlcc compile SPEC -o DIR` was given. Prints one line per
failed comparison ("FAIL: ..."), then "N passed, M failed"; exit 1 on failure.
"SKIP: reason" and exit 0 for a plant given by equations (the margins are of
its linearization, which this check does not rebuild) or a compile that was
not verified.

What is independent of qlcc:
  - the plant: read from SPEC (tf, zpk or ss), sampled by scipy.signal's
    cont2discrete (ZOH) at the sample time, one sample of input delay added
    by hand under implementation.computation_delay;
  - the controller: report.json design.controller (the design's matrices),
    closed on its own command (v = u): K = Cc (zI - Ac - Bv Cc)^-1 (By + Bv Dy) + Dy;
  - the loop L = -K P (broken at the plant input), evaluated on a grid 100
    times denser than qlcc's; crossings refined by scipy's brentq, minima by
    its bounded minimize_scalar; stability from numpy's eigenvalues of the
    closed loop;
  - the meaning of the gain margins: the loop with its gain scaled by the
    margin's factor times (1 -+ 1e-4) is stable on one side and not on the
    other; the loop with the largest whole number of samples of extra delay
    below the delay margin is stable.

And one consistency check of the report with itself: the design's discrete
poles (design.closed_loop_poles.discrete) each within 1e-12 of their own
pole of the sampled loop the verification analysed; and a few numbers
recomputed from the others by the definitions of report.json's conventions
(recompute_from_conventions).
"""
import argparse
import json
import math
import os
import sys

import numpy as np
from scipy import optimize, signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shipped_loop_check import plant_state_space  # noqa: E402  (the spec's plant, as that check reads it)

GRID_POINTS = 400000      # qlcc's grid has 4000
LOWEST_FRACTION = 1e-5    # of the Nyquist frequency, as qlcc's grid (verification.sampled_loop)


def to_num(v):
    return {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}.get(v, v) if isinstance(v, str) else v


class Checker:
    def __init__(self):
        self.passed, self.failed = 0, 0

    def near(self, what, got, want, rel=0.0, abs_tol=0.0):
        got, want = to_num(got), to_num(want)
        if (isinstance(got, float) and math.isnan(got)) or (isinstance(want, float) and math.isnan(want)):
            ok = math.isnan(got) and math.isnan(want)
        elif math.isinf(got) or math.isinf(want):
            ok = got == want
        else:
            ok = abs(got - want) <= max(abs_tol, rel * abs(want))
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL: %s: report %.17g, here %.17g" % (what, got, want))

    def true(self, what, cond):
        if cond:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL: %s" % what)


class Loop:
    def __init__(self, spec, ctrl, T):
        a, b, c, _ = plant_state_space(spec["plant"])
        ad, bd, cd, _, _ = signal.cont2discrete((a, b, c, np.zeros((1, 1))), T, method="zoh")
        if int(spec["implementation"].get("computation_delay", 0)):
            # The state holds the previous command: x+ = Ad x + Bd u_prev.
            n = ad.shape[0]
            ad2 = np.zeros((n + 1, n + 1))
            ad2[:n, :n], ad2[:n, n] = ad, bd[:, 0]
            bd2 = np.zeros((n + 1, 1))
            bd2[n, 0] = 1.0
            cd = np.hstack([cd, np.zeros((1, 1))])
            ad, bd = ad2, bd2
        self.T, self.ap, self.bp, self.cp = T, ad, bd[:, 0], cd[0]
        m = {k: np.array(v, float) for k, v in ctrl.items() if k in ("Ac", "By", "Bv", "Cc", "Dy")}
        nc = m["Ac"].shape[0] if m["Ac"].size else 0
        self.ak = (m["Ac"] + np.outer(m["Bv"], m["Cc"])) if nc else np.zeros((0, 0))
        self.bk = (m["By"] + m["Bv"] * float(m["Dy"])) if nc else np.zeros(0)
        self.ck = m["Cc"] if nc else np.zeros(0)
        self.dk = float(m["Dy"])

    def gain(self, w):
        z = np.exp(1j * np.asarray(w, float) * self.T)
        return -self._tf(self.ak, self.bk, self.ck, self.dk, z) * self._tf(self.ap, self.bp, self.cp, 0.0, z)

    @staticmethod
    def _tf(a, b, c, d, z):
        """c (zI - a)^-1 b + d at every z, through the eigenvectors of a
        (diagonalizable here: distinct poles)."""
        if a.shape[0] == 0:
            return np.full(np.shape(z), d, complex)
        lam, v = np.linalg.eig(a)
        cv, vb = c @ v, np.linalg.solve(v, b)
        return (cv * vb) @ (1.0 / (np.atleast_1d(z)[None, :] - lam[:, None])) + d

    def stable(self, k=1.0, extra_delay=0):
        """The closed loop with the controller's output scaled by k and
        extra_delay samples of delay added before the plant."""
        ap, bp, cp = self.ap, self.bp, self.cp
        for _ in range(extra_delay):
            n = ap.shape[0]
            a2 = np.zeros((n + 1, n + 1))
            a2[:n, :n], a2[:n, n] = ap, bp
            b2 = np.zeros(n + 1)
            b2[n] = 1.0
            ap, bp, cp = a2, b2, np.append(cp, 0.0)
        n, nc = ap.shape[0], self.ak.shape[0]
        acl = np.zeros((n + nc, n + nc))
        acl[:n, :n] = ap + k * self.dk * np.outer(bp, cp)
        if nc:
            acl[:n, n:] = k * np.outer(bp, self.ck)
            acl[n:, :n] = np.outer(self.bk, cp)
            acl[n:, n:] = self.ak
        return bool(np.max(np.abs(np.linalg.eigvals(acl))) < 1.0)


def margins(loop):
    nyq = math.pi / loop.T
    w = nyq * np.logspace(math.log10(LOWEST_FRACTION), 0.0, GRID_POINTS)
    L = loop.gain(w)
    gl = lambda x: complex(loop.gain([x])[0])
    gain_x, phase_x = [], []
    mag = np.abs(L) - 1.0
    for i in np.nonzero(np.sign(mag[1:]) != np.sign(mag[:-1]))[0]:
        wc = optimize.brentq(lambda x: abs(gl(x)) - 1.0, w[i], w[i + 1], xtol=1e-14 * w[i], rtol=1e-15)
        pm = (180.0 + math.degrees(np.angle(gl(wc)))) % 360.0
        pm = pm - 360.0 if pm > 180.0 else pm
        gain_x.append((wc, pm))
    im = L.imag
    for i in np.nonzero(np.sign(im[1:]) != np.sign(im[:-1]))[0]:
        if i + 1 == len(w) - 1 or (L[i].real >= 0 and L[i + 1].real >= 0):
            continue
        wp = optimize.brentq(lambda x: gl(x).imag, w[i], w[i + 1], xtol=1e-14 * w[i], rtol=1e-15)
        if gl(wp).real < 0:
            phase_x.append((wp, -20.0 * math.log10(abs(gl(wp)))))
    if L[-1].real < 0:
        phase_x.append((nyq, -20.0 * math.log10(abs(L[-1]))))

    def least(f_grid, f):
        k = int(np.argmin(f_grid))
        a, b = w[max(k - 1, 0)], w[min(k + 1, len(w) - 1)]
        r = optimize.minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-12 * a})
        return (r.x, r.fun) if r.fun < f_grid[k] else (w[k], f_grid[k])

    modulus = least(np.abs(1.0 + L), lambda x: abs(1.0 + gl(x)))
    disk = least(2.0 * np.abs(1.0 + L) / np.abs(1.0 - L), lambda x: 2.0 * abs(1.0 + gl(x)) / abs(1.0 - gl(x)))
    return gain_x, phase_x, modulus, disk


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("spec")
    ap.add_argument("dir")
    args = ap.parse_args()
    spec = json.load(open(args.spec))
    path = os.path.join(args.dir, "report.json")
    if not os.path.isfile(path):
        path = os.path.join(args.dir.rstrip("/") + ".failed", "report.json")
    report = json.load(open(path))
    chk = Checker()
    if report.get("design"):
        recompute_from_conventions(chk, spec, report)
    skip = None
    ver = report.get("verification")
    if "equations" in spec["plant"] or "nonlinear" in spec["plant"]:
        skip = "the plant is given by equations"
    elif not ver or "sampled_loop" not in ver or not report["design"].get("controller"):
        skip = "the design was not verified"
    if skip and chk.passed + chk.failed == 0:
        print("SKIP: " + skip)
        return 0
    if skip:
        print("note: margins not checked: " + skip)
        print("%d passed, %d failed" % (chk.passed, chk.failed))
        return 1 if chk.failed else 0
    m = ver["sampled_loop"]
    loop = Loop(spec, report["design"]["controller"], spec["implementation"]["sample_time_s"])
    stable = loop.stable()
    chk.true("stable: report %s, here %s" % (m["stable"], stable), m["stable"] == stable)
    gain_x, phase_x, modulus, disk = margins(loop)

    chk.true("gain crossovers: report %d, here %d" % (len(m["gain_crossovers"]), len(gain_x)),
             len(m["gain_crossovers"]) == len(gain_x))
    for i, ((wc, pm), c) in enumerate(zip(gain_x, m["gain_crossovers"])):
        chk.near("gain crossover %d w" % i, c["w_rad_s"], wc, rel=1e-8)
        chk.near("gain crossover %d phase margin" % i, c["phase_margin_deg"], pm, abs_tol=1e-6)
        dm = math.radians(pm if pm >= 0 else pm + 360.0) / wc if stable else math.nan
        chk.near("gain crossover %d delay margin" % i, c["delay_margin_s"], dm, rel=1e-7)
    chk.true("phase crossovers: report %d, here %d" % (len(m["phase_crossovers"]), len(phase_x)),
             len(m["phase_crossovers"]) == len(phase_x))
    for i, ((wp, gm), c) in enumerate(zip(phase_x, m["phase_crossovers"])):
        chk.near("phase crossover %d w" % i, c["w_rad_s"], wp, rel=1e-8)
        chk.near("phase crossover %d gain margin" % i, c["gain_margin_db"], gm, abs_tol=1e-7)

    upper = min([gm for _, gm in phase_x if gm > 0], default=math.inf)
    lower = max([gm for _, gm in phase_x if gm < 0], default=-math.inf)
    chk.near("gain_margin_db", m["gain_margin_db"], upper, abs_tol=1e-7)
    chk.near("lower_gain_margin_db", m["lower_gain_margin_db"], lower, abs_tol=1e-7)
    chk.near("phase_margin_deg", m["phase_margin_deg"], min([pm for _, pm in gain_x], default=math.inf),
             abs_tol=1e-6)
    chk.near("modulus_margin", m["modulus_margin"], modulus[1], rel=1e-9)
    if stable:
        dms = [math.radians(pm if pm >= 0 else pm + 360.0) / wc for wc, pm in gain_x]
        dm = min(dms, default=math.inf)
        chk.near("delay_margin_s", m["delay_margin_s"], dm, rel=1e-7)
        chk.near("delay_margin_samples", m["delay_margin_samples"], dm / loop.T, rel=1e-7)
        alpha = disk[1]
        chk.near("disk_margin.alpha", m["disk_margin"]["alpha"], alpha, rel=1e-9)
        chk.near("disk_margin.phase_margin_deg", m["disk_margin"]["phase_margin_deg"],
                 math.degrees(2.0 * math.atan(alpha / 2.0)), abs_tol=1e-6)
        if alpha < 2.0:
            chk.near("disk_margin.gain_margin_upper_db", m["disk_margin"]["gain_margin_upper_db"],
                     20.0 * math.log10((2.0 + alpha) / (2.0 - alpha)), abs_tol=1e-7)
        # What the margins mean, on the closed loop's eigenvalues.
        for name, gm in (("upper", upper), ("lower", lower)):
            if math.isfinite(gm):
                k = 10.0 ** (gm / 20.0)
                inside, outside = (1 - 1e-4, 1 + 1e-4) if gm > 0 else (1 + 1e-4, 1 - 1e-4)
                chk.true("%s gain margin %.6g dB: the loop scaled by %.9g is not stable" % (name, gm, k * inside),
                         loop.stable(k * inside))
                chk.true("%s gain margin %.6g dB: the loop scaled by %.9g is stable" % (name, gm, k * outside),
                         not loop.stable(k * outside))
        # Whole samples of delay act exactly as the phase lag: fewer than the
        # margin keep the loop stable; the next whole number past it (the
        # Nyquist curve swept across -1 at the crossover) does not.
        whole = int(math.floor(dm / loop.T * (1 - 1e-9))) if math.isfinite(dm) else 0
        if 0 < whole <= 50:
            chk.true("%d samples of extra delay (delay margin %.6g samples) destabilize" % (whole, dm / loop.T),
                     loop.stable(extra_delay=whole))
            chk.true("%d samples of extra delay (delay margin %.6g samples) keep the loop stable"
                     % (whole + 1, dm / loop.T), not loop.stable(extra_delay=whole + 1))
    # The design's discrete poles (design.closed_loop_poles.discrete: the
    # whole sampled loop for ADRC, the state feedback's for the servo, whose
    # observer adds its own) are poles of the loop the verification analyses:
    # each must have its own pole there within 1e-12. A multiple pole (the
    # servo's one-sample delay at z = 0 with its observer's) splits under
    # rounding into m poles that each hold only eps^(1/m) of it, but their
    # mean holds it to rounding: poles within 1e-6 of each other are one
    # cluster, on either side, compared through their means; a design
    # cluster may be part of a larger loop cluster (the observer's poles
    # coinciding with the state feedback's) only at one location.
    design_poles = (report["design"].get("closed_loop_poles") or {}).get("discrete")
    if not design_poles:
        print("note: the design lists no discrete poles (a %s design)" % report["design"].get("architecture"))
    else:
        def clusters(poles):
            """(mean, size) of each group of poles within 1e-6 of its first."""
            out, free = [], list(poles)
            while free:
                members = [z for z in free if abs(z - free[0]) < 1e-6]
                free = [z for z in free if abs(z - members[0]) >= 1e-6]
                out.append((sum(members) / len(members), len(members)))
            return out
        loop_poles = [complex(to_num(z["re"]), to_num(z["im"])) for z in m["closed_loop_poles_z"]]
        loop_clusters = clusters(loop_poles)
        for mean, size in clusters([complex(to_num(z["re"]), to_num(z["im"])) for z in design_poles]):
            if not loop_clusters:
                chk.true("design pole %s (x%d) has a pole of the sampled loop" % (mean, size), False)
                continue
            j = min(range(len(loop_clusters)), key=lambda k: abs(loop_clusters[k][0] - mean))
            got, got_size = loop_clusters.pop(j)
            chk.true("design pole %s (x%d) against a loop cluster of %d" % (mean, size, got_size), got_size >= size)
            chk.near("design pole %s (x%d) against the sampled loop's %s (x%d)" % (mean, size, got, got_size),
                     abs(got - mean), 0.0, abs_tol=1e-12)
    print("%d passed, %d failed" % (chk.passed, chk.failed))
    return 1 if chk.failed else 0


def damping_for_overshoot(os_pct):
    """zeta of a second-order step with os_pct % overshoot (1 at 0 %)."""
    if os_pct <= 0:
        return 1.0
    ln = math.log(os_pct / 100.0)
    return -ln / math.sqrt(math.pi ** 2 + ln ** 2)


def match_poles(chk, what, got, want, tol):
    """Each of `want` within tol of its own nearest of `got` (greedy)."""
    free = list(got)
    chk.true("%s: %d poles, report %d" % (what, len(got), len(want)), len(got) == len(want))
    for z in want:
        if not free:
            break
        j = min(range(len(free)), key=lambda k: abs(free[k] - z))
        chk.near("%s %s" % (what, z), abs(free.pop(j) - z), 0.0, abs_tol=tol)


def unit_rise_time(zeta):
    """10-90 % rise time of wn^2 / (s^2 + 2 zeta wn s + wn^2) at wn = 1, from
    its closed-form step response (monotone up to its first peak)."""
    if zeta < 1:
        wd = math.sqrt(1 - zeta * zeta)
        y = lambda t: 1 - math.exp(-zeta * t) * (math.cos(wd * t) + zeta / wd * math.sin(wd * t))
        hi = math.pi / wd
    elif zeta == 1:
        y = lambda t: 1 - math.exp(-t) * (1 + t)
        hi = 100.0
    else:
        r1, r2 = -zeta + math.sqrt(zeta * zeta - 1), -zeta - math.sqrt(zeta * zeta - 1)
        y = lambda t: 1 + (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r1 - r2)
        hi = 100.0 / abs(r1)
    at = lambda level: optimize.brentq(lambda t: y(t) - level, 0.0, hi, xtol=1e-15, rtol=1e-15)
    return at(0.9) - at(0.1)


def prototype_wn(zeta, specs):
    """max(4 / (zeta ts), tau(zeta) / tr) over the given settling and rise times."""
    bounds = []
    if specs.get("settling_time_s"):
        bounds.append(4.0 / (zeta * specs["settling_time_s"]))
    if specs.get("rise_time_s"):
        bounds.append(unit_rise_time(zeta) / specs["rise_time_s"])
    return max(bounds) if bounds else None


def recompute_from_conventions(chk, spec, report):
    """Numbers recomputed from report.json's other numbers and the spec by the
    definitions its conventions block states (conventions.fields), with
    numpy and scipy: the prototype's damping, natural frequency and adjoint
    bandwidth; the pole selection's damping (from 0.8 of the overshoot) and
    natural frequency; and for a servo the state-feedback and observer poles
    from design.gains on design.servo.plant_zoh, whose transfer function
    must be scipy's ZOH of the spec's plant (when the spec gives it as a
    transfer function or state space)."""
    fields = report["conventions"]["fields"]
    specs = spec.get("specs", {})
    os_pct = specs.get("overshoot_pct")
    damping = lambda pct: damping_for_overshoot(pct) if pct is not None else math.sqrt(0.5)
    ab = report.get("adjoint_bandwidth")
    if ab:
        for key in ("zeta", "wn", "omega_a"):
            chk.true("/adjoint_bandwidth/%s is defined in conventions.fields" % key,
                     "/adjoint_bandwidth/" + key in fields)
        zeta = damping(os_pct)
        chk.near("adjoint_bandwidth.zeta from the overshoot spec", ab["zeta"], zeta, rel=1e-12)
        wn = prototype_wn(zeta, specs)
        if wn is not None:
            chk.near("adjoint_bandwidth.wn from zeta and the time specs", ab["wn"], wn, rel=1e-9)
        wn, zeta = ab["wn"], ab["zeta"]
        if zeta < 1:
            sigma, wd = zeta * wn, wn * math.sqrt(1 - zeta * zeta)
            omega_a = math.sqrt(2) * wn * math.exp(-(sigma / wd) * math.atan(wd / sigma))
        else:
            omega_a = math.sqrt(2) * wn / math.e
        chk.near("adjoint_bandwidth.omega_a from zeta and wn", ab["omega_a"], omega_a, rel=1e-12)
    design = report["design"]
    ps = design.get("pole_selection")
    if ps:
        # 0.8 of the overshoot spec; a servo from a damped fallback shape
        # reports max(zeta, 0.95) and keeps the natural frequency of the
        # tightened zeta.
        zeta = damping(0.8 * os_pct if os_pct is not None else None)
        chk.true("pole_selection.zeta %r: zeta(0.8 OS) = %r or max(that, 0.95)" % (ps["zeta"], zeta),
                 abs(ps["zeta"] - zeta) <= 1e-12 * zeta or abs(ps["zeta"] - max(zeta, 0.95)) <= 1e-12)
        wn = prototype_wn(zeta, specs)
        if wn is not None:
            chk.near("pole_selection.wn from the tightened zeta and the time specs", ps["wn"], wn, rel=1e-9)
    servo = design.get("servo")
    if servo is None:
        return
    chk.true("design.servo.plant_zoh is in the report", "plant_zoh" in servo)
    if "plant_zoh" not in servo:
        return
    A, B, C, D = (np.array(servo["plant_zoh"][k], float) for k in "ABCD")
    T = design["controller"]["sample_time"]
    if "equations" in spec["plant"] or "nonlinear" in spec["plant"]:
        print("note: plant_zoh not compared with the plant: the plant is given by equations")
    else:
        a, b, c, _ = plant_state_space(spec["plant"])
        ad, bd, cd, _, _ = signal.cont2discrete((a, b, c, np.zeros((1, 1))), T, method="zoh")
        for w in (0.1, 1.0, 10.0, 100.0, 0.5 * math.pi / T):
            zz = np.exp(1j * w * T)
            got = (C @ np.linalg.solve(zz * np.eye(A.shape[0]) - A, B) + D)[0, 0]
            want = (cd @ np.linalg.solve(zz * np.eye(ad.shape[0]) - ad, bd))[0, 0]
            chk.near("plant_zoh at %g rad/s: |P - scipy's ZOH| / |P|" % w, abs(got - want) / abs(want), 0.0,
                     abs_tol=1e-9)
    g = design["gains"]
    n = A.shape[0]
    boost = servo["gain_boost"]
    K = np.array([g["K%d" % (i + 1)] for i in range(n)]) / boost
    L = np.array([g["L%d" % (i + 1)] for i in range(n)])
    if int(spec["implementation"].get("computation_delay", 0)):
        # The held command w as a state: x+ = A x + B w, w+ = u, eta+ = eta - T C x.
        a_aug = np.zeros((n + 2, n + 2))
        a_aug[:n, :n], a_aug[:n, n] = A, B[:, 0]
        a_aug[n + 1, :n], a_aug[n + 1, n + 1] = -T * C[0], 1.0
        b_aug = np.zeros((n + 2, 1))
        b_aug[n, 0] = 1.0
        f = np.concatenate([K, [g["k_w"] / boost, -g["k_i"] / boost]])
    else:
        a_aug = np.block([[A, np.zeros((n, 1))], [-T * C, np.ones((1, 1))]])
        b_aug = np.vstack([B, np.zeros((1, 1))])
        f = np.append(K, -g["k_i"] / boost)
    as_complex = lambda poles: [complex(to_num(p["re"]), to_num(p["im"])) for p in poles]
    match_poles(chk, "state-feedback pole eig(A_aug - B_aug F)", np.linalg.eigvals(a_aug - b_aug @ f[None, :]),
                as_complex(design["closed_loop_poles"]["discrete"]), 1e-9)
    match_poles(chk, "observer pole eig(A - L C A)", np.linalg.eigvals(A - np.outer(L, C @ A)),
                as_complex(servo["achieved_observer_poles_z"]), 1e-9)

if __name__ == "__main__":
    sys.exit(main())
