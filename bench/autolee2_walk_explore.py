"""AutoLEE-II walk exploration (issue 8): bench/autolee2_walk_demand.py extended with
prototype torque laws on top of the zmp_com Python reference (Python only, nothing ported
to the FMU yet).

    PYTHONPATH=. .venv/bin/python bench/autolee2_walk_explore.py --steps 6 --ff plan ...

Additions to the zmp_com joint PD (all off by default = the demand bench):

- ``--ff plan``: static (gravity + support load) feedforward torque per joint.  A mass
  model of the legs (thigh, shank, ankle link, foot: mass and COM in the link frame) and
  the whole-body weight M g carried by the feet: in single support all of it on the stance
  foot at the planned ZMP (cart-table ZMP of the planned CoM, clamped into the sole), in
  double support split by where the planned ZMP lies between the sole centres.  Per leg,
  from the joint references q_ref (pelvis upright), tau_i = -e_i . sum over the bodies
  distal of joint i of (r - p_i) x F (the ground reaction on the foot, the links' weight):
  the torque that holds the leg statically.  ``--ff meas`` uses the measured foot normal
  forces and centres of pressure instead of the plan (needs the foot F/T in the FMU).
- per-joint-type gains (``--kp-haa`` etc. override the group gain);
- ``--blend``: stance / swing gains per leg blended by the leg's load share (planned or
  measured normal force): a swing (unloaded) leg's gains scaled by ``--swing-scale``.
- ``--tau-lim hip,knee,ankle``: the drives' limits on the total torque.
- ``--zmp-frame foot``: the measured ZMP as the foot F/T sensors give it (each foot's CoP
  relative to the foot, placed at the controller's planned foot position), so a foot that
  landed off its planned place does not read as a ZMP error (re-anchoring).
- ``--pelvis-height``, ``--half-width`` (hips and feet, controller AND model: a hardware
  change), ``--foot-half-width`` (feet inward of the hips, controller only), gait times,
  ``--wearer-mass``.
Reported as the demand bench, plus the share of samples above the drive limits, RMS, the
longest stretch above the continuous rating and the drive's I^2 t state (25 A / 50 A class).

Best found (2026-12-13, issue 8; docs/decisions.md "AutoLEE-II walk exploration"):

    --steps 20 --ff plan --zmp-frame foot --kp 8000 --kd 80 --pelvis-height 0.95
    --half-width 0.10 --t-double 0.5 --t-transfer 1.0 --tau-lim 197,190,160

20 steps walked, least ZMP margin 39.4 mm, |tau| max HAA 181, HFE 49, HEE 23, KFE 130,
AIE 26, ADP 111 N m -- with the model's hip half width 0.10 m instead of 0.1915 (at 0.1915
the single-support HAA needs ~345 N m statically and the stance AIE rides its 15 deg ROM).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from controller.zmp_com import JOINT_NAMES, MODE_WALK, SAMPLE_EPS, T_S, ZmpCom, ZmpComParams
from cosim.devices import DEVICES
from cosim.scenario import PROJECT_ROOT, load_scenario
from mechanics import autolee2 as al

H = 1e-3
DRIVE_LIM = (197.0, 190.0, 160.0)  # hip class, knee (HSG40 class), ankle (HSG32 class)
# continuous ratings at the joint (electrical/parts/autolee2_electrical.yaml header):
# SMP8024 + HSG40 78 N*m (HAA, HFE, KFE), HEE (EC 60 flat + HSG20) ~40 (0.401 N*m x 100),
# NBL9040 + HSG32 70 N*m (AIE, ADP)
CONT_LIM = (78.0, 78.0, 40.0, 78.0, 70.0, 70.0)


# drive current per joint N*m (linear, from the 1 s peaks at the 50 A drive peak: 197 / 50,
# ankle 162 / 50; HEE 120 / 50 as a bound) and the drive's I^2 t fold-back
# (electrical/parts/mhlrr_copley_drive.yaml: 25 A continuous, 50 A peak, tau 3.48 s)
KT_NM_PER_A = (197 / 50, 197 / 50, 120 / 50, 197 / 50, 162 / 50, 162 / 50)
I_CONT_A, I2T_TAU_S = 25.0, 3.48


def i2t_peak(tau_abs, kt):
    """Largest sqrt of the I^2 t filter state [A] (the drive folds back above I_CONT_A)."""
    i2 = (tau_abs / kt) ** 2
    a = H / I2T_TAU_S
    x = best = 0.0
    for v in i2:
        x += a * (v - x)
        best = max(best, x)
    return math.sqrt(best)


def longest_above(a, lim):
    """Longest stretch [s] with |tau| above lim (the peak-current time of the drive)."""
    best = run = 0
    for v in a > lim:
        run = run + 1 if v else 0
        best = max(best, run)
    return best * H


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


EX, EY, EZ = np.eye(3)


class LegMass:
    """Mass model of one leg (the model's split: exo links + Winter wearer segments)."""

    def __init__(self, wearer_kg=66.0, height_m=1.65, scale=1.0):
        from mechanics.winter import winter_body

        wb = winter_body(wearer_kg, height_m)
        exo = {k: v * scale for k, v in al.EXO_SPLIT_KG.items()}
        self.m_thigh = exo["thigh"] + wb.thigh.mass_kg
        self.m_shank = exo["shank"] + wb.shank.mass_kg
        self.m_ankle = exo["ankle"]
        self.m_foot = exo["foot"] + wb.foot.mass_kg
        per_leg = exo["hip"] + self.m_thigh + self.m_shank + self.m_ankle + self.m_foot
        self.m_total = wb.modelled_mass_kg + exo["waist"] + 2.0 * per_leg


def leg_frames(q6, side, l1, l2):
    """Joint points, positive-rotation axes (6, order HAA HFE HEE KFE AIE ADP) and the link
    COMs (thigh, shank, ankle link, foot) relative to the hip, pelvis upright."""
    haa, hfe, hee, kfe, aie, adp = q6
    r0 = _rz(side * hee)
    r1 = r0 @ _rx(side * haa)
    rt = r1 @ _ry(-hfe)
    rs = rt @ _ry(kfe)
    ra = rs @ _ry(-adp)
    rf = ra @ _rx(side * aie)
    hip = np.zeros(3)
    knee = rt @ np.array([0.0, 0.0, -l1])
    ankle = knee + rs @ np.array([0.0, 0.0, -l2])
    axes = [None] * 6
    pts = [None] * 6
    axes[2], pts[2] = side * EZ, hip  # HEE
    axes[0], pts[0] = r0 @ (side * EX), hip  # HAA
    axes[1], pts[1] = r1 @ (-EY), hip  # HFE
    axes[3], pts[3] = rt @ EY, knee  # KFE
    axes[5], pts[5] = rs @ (-EY), ankle  # ADP
    axes[4], pts[4] = ra @ (side * EX), ankle  # AIE
    coms = (
        rt @ np.array([0.0, 0.0, -0.45 * l1]),
        knee + rs @ np.array([0.0, 0.0, -0.43 * l2]),
        ankle,
        ankle + rf @ np.array([al.FOOT_COM_X_M, 0.0, 0.04 - al.ANKLE_H_M]),
    )
    return pts, axes, coms, rf, ankle


# bodies distal of each joint (index into coms: 0 thigh, 1 shank, 2 ankle link, 3 foot)
DISTAL = {0: (0, 1, 2, 3), 1: (0, 1, 2, 3), 2: (0, 1, 2, 3), 3: (1, 2, 3), 5: (2, 3), 4: (3,)}


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def static_torques(q6, side, l1, l2, lm: LegMass, f_grf, cop_rel):
    """Joint torques (6) that hold the leg with the ground reaction f_grf (3, N, on the
    foot) at cop_rel (relative to the hip) and the links' weight:
    M_j = sum_b m_b c_b x g + cop x F - p_j x (sum_b m_b g + F), tau_j = -e_j . M_j."""
    pts, axes, coms, _, _ = leg_frames(q6, side, l1, l2)
    ms = (lm.m_thigh, lm.m_shank, lm.m_ankle, lm.m_foot)
    g = -al.G_MPS2
    tau = np.zeros(6)
    for j in range(6):
        p = pts[j].tolist()
        e = axes[j].tolist()
        sx = sy = sm = 0.0
        for b in DISTAL[j]:
            c = coms[b]
            sx += ms[b] * float(c[0])
            sy += ms[b] * float(c[1])
            sm += ms[b]
        # (sum m c) x (0, 0, g) = (sy g, -sx g, 0)
        m = [sy * g, -sx * g, 0.0]
        fz = sm * g
        f = [0.0, 0.0, fz]
        if f_grf is not None:
            mc = _cross(cop_rel.tolist(), f_grf.tolist())
            m = [m[i] + mc[i] for i in range(3)]
            f = [f[i] + float(f_grf[i]) for i in range(3)]
        mp = _cross(p, f)
        tau[j] = -sum(e[i] * (m[i] - mp[i]) for i in range(3))
    return tau


class ZmpComX(ZmpCom):
    """zmp_com with the prototype additions (module docstring)."""

    def __init__(self, params, args, lm: LegMass):
        super().__init__(params)
        self.args = args
        self.lm = lm
        self.kp = np.zeros(12)
        self.kd = np.zeros(12)
        for i in range(12):
            j = i % 6
            grp = "hip" if j <= 2 else ("knee" if j == 3 else "ankle")
            kp = getattr(params, f"kp_{grp}")
            kd = getattr(params, f"kd_{grp}")
            o = getattr(args, f"kp_{JOINT_NAMES[j].lower()}")
            if o is not None:
                kp = o
            o = getattr(args, f"kd_{JOINT_NAMES[j].lower()}")
            if o is not None:
                kd = o
            self.kp[i], self.kd[i] = kp, kd
        self.lim = np.array([args.tau_lim[0 if i % 6 <= 2 else (1 if i % 6 == 3 else 2)]
                             for i in range(12)])  # fmt: skip
        self.tau_ff = np.zeros(12)
        self.share = np.array([0.5, 0.5])

    def _load(self, y):
        """Per foot (ground reaction vector, cop world xy) and load share."""
        p = self.params
        so = self.sample_out
        mg = self.lm.m_total * al.G_MPS2
        if self.args.ff == "meas":
            fz = np.array([y[24], y[25]])
            tot = fz.sum()
            share = fz / tot if tot > 1.0 else np.array([0.5, 0.5])
            cops = [np.array([y[26], y[27]]), np.array([y[28], y[29]])]
            return [np.array([0.0, 0.0, fz[i]]) for i in range(2)], cops, share
        zx, zy = so["zmp_plan_x"], so["zmp_plan_y"]
        # sole centres (planned)
        c = [np.array([so["ankle_x"][i] + p.sole_offset_x_m, so["ankle_y"][i]]) for i in range(2)]
        sup = int(so["support"])
        if sup == 1:
            share = np.array([1.0, 0.0])
        elif sup == 2:
            share = np.array([0.0, 1.0])
        else:
            d = c[0] - c[1]
            a = float((np.array([zx, zy]) - c[1]) @ d / (d @ d))
            a = min(1.0, max(0.0, a))
            share = np.array([a, 1.0 - a])
        cops = []
        for i in range(2):
            if share[i] > 0.999:  # single support: the planned ZMP, inside the sole
                cx = min(max(zx, so["ankle_x"][i] + al.SOLE_X_M[0] + 0.01),
                         so["ankle_x"][i] + al.SOLE_X_M[1] - 0.01)  # fmt: skip
                cy = min(max(zy, c[i][1] - 0.055), c[i][1] + 0.055)
                cops.append(np.array([cx, cy]))
            else:
                cops.append(c[i])
        return [np.array([0.0, 0.0, share[i] * mg]) for i in range(2)], cops, share

    def _ff(self, y):
        p = self.params
        so = self.sample_out
        fs, cops, share = self._load(y)
        self.share = share
        q = self.q_ref if self.args.ff_q == "ref" else list(y[:12])
        for leg in range(2):
            side = 1.0 if leg == 0 else -1.0
            q6 = q[6 * leg : 6 * leg + 6]
            _, _, _, _, ank = leg_frames(q6, side, p.thigh_length_m, p.shank_length_m)
            # hip position in the world = planned ankle - ankle relative to the hip
            aw = np.array([so["ankle_x"][leg], so["ankle_y"][leg], so["ankle_z"][leg]])
            hip = aw - ank
            cop = np.array([cops[leg][0], cops[leg][1], 0.0]) - hip
            f = fs[leg] if share[leg] > 1e-6 else None
            self.tau_ff[6 * leg : 6 * leg + 6] = static_torques(
                q6, side, p.thigh_length_m, p.shank_length_m, self.lm, f, cop
            )
        self.tau_ff *= self.args.ff_gain

    def step(self, t, q, qd, y=None, zmp_x=0.0, zmp_y=0.0, mode=MODE_WALK):
        if not self.started:
            self.started = True
            self.t0 = t
        last = math.floor((t - self.t0) / T_S + SAMPLE_EPS)
        new = False
        while self.next_sample <= last:
            self._sample(self.next_sample, zmp_x, zmp_y, mode)
            self.next_sample += 1
            new = True
        if new:
            if self.args.ff != "off":
                self._ff(y)
            else:
                self._load(y) if self.args.blend else None
        a = self.args
        kp, kd = self.kp, self.kd
        if a.blend:
            if a.ff == "off":
                _, _, self.share = self._load(y)
            sc = np.repeat(a.swing_scale + (1.0 - a.swing_scale) * np.minimum(
                1.0, self.share / a.blend_full), 6)  # fmt: skip
            kp, kd = kp * sc, kd * sc
        x = kp * (np.asarray(self.q_ref) - q) + kd * (np.asarray(self.qd_ref) - qd) + self.tau_ff
        return np.clip(x, -self.lim, self.lim)


def patch_foot_width(w_foot: float) -> None:
    """Feet at y = +-w_foot while the hips stay at +-hip_half_width_m: zmp_com's leg_y
    (reference ZMP, foot targets) gives the foot, the IK puts the hips at the hip width
    (patched into the module: the device's initial posture uses it too)."""
    import controller.zmp_com as zc

    hip_y = zc.leg_y

    def foot_y(p, leg):
        return w_foot if leg == 0 else -w_foot

    def _ik(self, pelvis, fx, fz, q):
        p = self.params
        clamped = False
        ank = [0.0] * 6
        for leg in range(2):
            ax, ay, az = fx[leg], foot_y(p, leg), fz[leg] + p.ankle_height_m
            hx, hy, hz = pelvis[0], pelvis[1] + hip_y(p, leg), pelvis[2]
            side = 1.0 if leg == 0 else -1.0
            q6, out = zc.leg_ik(hx - ax, hy - ay, hz - az, side, p.thigh_length_m,
                                p.shank_length_m)  # fmt: skip
            q[6 * leg : 6 * leg + 6] = q6
            clamped = clamped or out
            ank[leg], ank[2 + leg], ank[4 + leg] = ax, ay, az
        return clamped, ank

    zc.leg_y = foot_y
    zc.ZmpCom._ik = _ik


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=6)
    ap.add_argument("--kp", type=float, default=30000.0)
    ap.add_argument("--kd", type=float, default=300.0)
    for j in JOINT_NAMES:
        ap.add_argument(f"--kp-{j.lower()}", type=float, default=None)
        ap.add_argument(f"--kd-{j.lower()}", type=float, default=None)
    ap.add_argument("--leg-mass-fraction", type=float, default=0.13)
    ap.add_argument("--ff", choices=("off", "plan", "meas"), default="off")
    ap.add_argument("--ff-q", choices=("ref", "meas"), default="ref")
    ap.add_argument("--ff-gain", type=float, default=1.0)
    ap.add_argument("--blend", action="store_true")
    ap.add_argument("--swing-scale", type=float, default=0.3)
    ap.add_argument("--blend-full", type=float, default=0.3, help="load share at full gain")
    ap.add_argument("--tau-lim", type=lambda s: [float(v) for v in s.split(",")],
                    default=[1e4, 1e4, 1e4])  # fmt: skip
    ap.add_argument("--t-single", type=float, default=1.0)
    ap.add_argument("--t-double", type=float, default=1.5)
    ap.add_argument("--t-transfer", type=float, default=2.0)
    ap.add_argument("--half-width", type=float, default=0.1915)
    ap.add_argument(
        "--foot-half-width",
        type=float,
        default=None,
        help="feet at +-this, hips stay at +-half-width (controller only)",
    )
    ap.add_argument("--pelvis-height", type=float, default=0.95)
    ap.add_argument("--step-height", type=float, default=0.05)
    ap.add_argument("--com-mod", type=int, default=1)
    ap.add_argument("--z-com", type=float, default=0.883)
    ap.add_argument(
        "--zmp-frame",
        choices=("world", "foot"),
        default="world",
        help="foot: the measured ZMP from the feet's CoPs relative to each foot, "
        "at the planned foot positions (re-anchored)",
    )
    ap.add_argument("--pelvis-offset-x", type=float, default=-0.0125)
    ap.add_argument(
        "--wearer-mass",
        type=float,
        default=66.0,
        help="the model's wearer and the feedforward's mass model (kg)",
    )
    ap.add_argument(
        "--ff-wearer-mass",
        type=float,
        default=None,
        help="the feedforward's wearer mass if it differs from the model's",
    )
    ap.add_argument("--save", default=None, help="npz of the time series")
    args = ap.parse_args()
    gains = {f"{k}_{g}": v for g in ("hip", "knee", "ankle")
             for k, v in (("kp", args.kp), ("kd", args.kd), ("tau_max", 1e4))}  # fmt: skip
    geo = dict(hip_half_width_m=args.half_width, pelvis_height_m=args.pelvis_height)
    params = ZmpComParams(
        n_steps=args.steps, t_single_s=args.t_single, t_double_s=args.t_double,
        t_transfer_s=args.t_transfer, pelvis_offset_x_m=args.pelvis_offset_x,
        leg_mass_fraction=args.leg_mass_fraction, step_height_m=args.step_height,
        com_modification=args.com_mod, z_com_m=args.z_com, **geo, **gains,
    )  # fmt: skip
    sc = load_scenario(PROJECT_ROOT / "scenarios" / "autolee2_squat.yaml")
    sc = sc.model_copy(
        update={"controller": sc.controller.model_copy(update={"parameters": {
            "pelvis_offset_x_m": args.pelvis_offset_x, "leg_mass_fraction": args.leg_mass_fraction,
            **geo}}),
            "wearer": sc.body.model_copy(update={"mass_kg": args.wearer_mass})},
    )  # fmt: skip
    if args.foot_half_width is not None:
        patch_foot_width(args.foot_half_width)
    dev = DEVICES["autolee2"]
    if abs(args.half_width - al.HIP_HALF_WIDTH_M) > 1e-12:
        al.HIP_HALF_WIDTH_M = args.half_width  # the model's hip width follows (exploration)
    m = dev.build(sc, dev, H)
    lm = LegMass(args.ff_wearer_mass or args.wearer_mass)
    ctrl = ZmpComX(params, args, lm)
    m.initialize(0.0)
    duration = (params.preview_s + 2 * params.t_transfer_s
                + args.steps * (params.t_single_s + params.t_double_s) + 1.0)  # fmt: skip
    n = int(duration / H)
    tau = np.zeros((n, 12))
    ff = np.zeros((n, 12))
    rec = np.zeros((n, 15))  # margin, zmp - plan (x, y), com z, steps, t, fz l, fz r, support
    y = m.y
    t0 = time.perf_counter()
    fell = False
    ctrl_q = []
    for k in range(n):
        t = k * H
        zx, zy = y[30], y[31]
        if args.zmp_frame == "foot" and ctrl.sample_out is not None and y[32] > 1.0:
            # the ZMP as the foot F/T sensors measure it (each foot's CoP relative to the
            # foot), placed at the controller's planned foot positions
            pso = ctrl.sample_out
            zx = zy = 0.0
            for leg in range(2):
                fx_act = 0.5 * (y[36 + 4 * leg] + y[37 + 4 * leg]) - al.FOOT_COM_X_M
                fy_act = 0.5 * (y[38 + 4 * leg] + y[39 + 4 * leg])
                w = y[24 + leg] / y[32]
                zx += w * (y[26 + 2 * leg] - fx_act + pso["ankle_x"][leg])
                zy += w * (y[27 + 2 * leg] - fy_act + pso["ankle_y"][leg])
        tq = ctrl.step(t, np.asarray(y[:12]), np.asarray(y[12:24]), y, zx, zy, MODE_WALK)
        so = ctrl.sample_out
        m.u[:12] = [float(v) for v in tq]
        try:
            m.step(t, H)
        except Exception as err:  # noqa: BLE001 (a solver failure = a fall)
            print(f"solver failed at {t:.3f} s: {err}")
            fell = True
            n = k
            break
        tau[k] = tq
        ctrl_q.append(y[:12])
        ff[k] = ctrl.tau_ff
        rec[k] = (y[46], zx - so["zmp_plan_x"], zy - so["zmp_plan_y"], y[35],
                  so["step_count"], t, y[24], y[25], so["support"], y[33], y[47],
                  0.5 * (y[36] + y[37]) - so["ankle_x"][0] - al.FOOT_COM_X_M,
                  0.5 * (y[38] + y[39]) - so["ankle_y"][0],
                  0.5 * (y[40] + y[41]) - so["ankle_x"][1] - al.FOOT_COM_X_M,
                  0.5 * (y[42] + y[43]) - so["ankle_y"][1])  # fmt: skip
        if y[35] < 0.5:
            fell = True
            n = k + 1
            break
    wall = time.perf_counter() - t0
    m.terminate()
    tau, ff, rec = tau[:n], ff[:n], rec[:n]
    if args.save:
        np.savez(args.save, tau=tau, ff=ff, rec=rec, q=np.asarray(ctrl_q))
    keep = rec[:, 5] > 0.05
    up = rec[:, 3].min() > 0.6 and not fell
    print(f"{args.steps} steps planned, {rec[-1, 4]:.0f} completed, COM z min "
          f"{rec[:, 3].min():.3f} m ({'walked' if up else 'FELL'} at t={rec[-1, 5]:.2f}); "
          f"{duration:.1f} s planned, wall {wall:.1f} s; "
          f"IK clamped {ctrl.ik_clamped:.0f} samples")  # fmt: skip
    names = [f"{j}_{s}" for s in "lr" for j in JOINT_NAMES]
    a = np.abs(tau)
    cols = ("max", "p99.9", "p99.5", ">drive%", "ffmax", "rms", ">lim1s", "I2t A")
    print(f"{'joint':8s} " + " ".join(f"{c:>7s}" for c in cols))
    for i, name in enumerate(names):
        lim = DRIVE_LIM[0 if i % 6 <= 2 else (1 if i % 6 == 3 else 2)]
        print(f"{name:8s} {a[:, i].max():7.0f} {np.percentile(a[:, i], 99.9):7.0f} "
              f"{np.percentile(a[:, i], 99.5):7.0f} {100 * (a[:, i] > lim).mean():7.2f} "
              f"{np.abs(ff[:, i]).max():6.0f} {np.sqrt(np.mean(tau[:, i] ** 2)):6.0f} "
              f"{longest_above(a[:, i], CONT_LIM[i % 6]):6.2f} "
              f"{i2t_peak(a[:, i], KT_NM_PER_A[i % 6]):6.1f}")  # fmt: skip
    ex, ey = np.abs(rec[keep, 1]), np.abs(rec[keep, 2])
    print(f"ZMP - planned ZMP: x mean {1e3 * ex.mean():.1f} max {1e3 * ex.max():.1f} mm, "
          f"y mean {1e3 * ey.mean():.1f} max {1e3 * ey.max():.1f} mm")  # fmt: skip
    mg = rec[keep, 0]
    qa = np.asarray(ctrl_q)
    print(
        "joint angle range [deg] over the run (ROM: HAA -30..60 HFE -25..125 HEE -30..60 "
        "KFE 0..130 AIE -35..15 ADP -50..30):"
    )
    print("  " + " ".join(f"{nm}:{np.degrees(qa[:, i].min()):.0f}..{np.degrees(qa[:, i].max()):.0f}"
                          for i, nm in enumerate(names)))  # fmt: skip
    print(
        f"least ROM margin {np.degrees(rec[:, 10].min()):.1f} deg (negative: on an end stop, "
        f"{100 * (rec[:, 10] < 0).mean():.2f} % of samples)"
    )
    print(f"least ZMP margin {1e3 * mg.min():.1f} mm; p1 {1e3 * np.percentile(mg, 1):.1f} mm; "
          f"share of samples < 10 mm {100 * (mg < 0.01).mean():.2f} %")  # fmt: skip


if __name__ == "__main__":
    main()
