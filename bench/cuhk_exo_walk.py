"""Stand-alone walking harness for the CUHK-EXO sagittal model (exploration, issue 5).

mechanics/cuhk_exo.py (exoskeleton + paraplegic wearer + two forearm crutches) driven in a
plain Python loop at 1 kHz by

* the odom Python reference (controller/odom.py): the published crutch-gait joint
  trajectories (SLSP / DLSP, 6 s per step), the online COP-based hip modification and the
  joint PD, its torques straight into the model's ``tau`` input (ideal actuators);
* a *patient arm* model (this file, ``ArmParams``): what the paraplegic wearer does with the
  arms, which the paper does not model.  Per crutch a state machine:

  - PLANTED: the arm acts like a stance leg's hip: a shoulder torque between trunk and crutch
    on the ABSOLUTE trunk-pitch error, tau_trunk = kp (pitch_des - pitch) - kd pitch_rate
    (pitch_des = the standing lean; split over the planted crutches), and the hand is held
    where it was when the tip landed (``axial = "hold"``), or pushes along the crutch with a
    force (``axial = "force"``: the hand spring's set point follows the handle plus F/k, a
    force source along the crutch axis, stiff across it);
  - SWING (in the DLSP window, one crutch after the other): the tip follows a prescribed path
    (lift ``lift_m``, carry, put down ``press_m`` below the ground) from where it was at
    lift-off to ``front ankle + tip_ahead_m``, the target chosen ONCE at lift-off.

  The torque and force laws use the model's existing inputs: the shoulder spring (input
  ``crutch_angle``, stiffness k_s) gives torque T = k_s (set - rel), so set = rel + T / k_s
  realises an explicit torque; the hand spring likewise (set = current + F / k_h).

Usage::

    PYTHONPATH=. .venv/bin/python bench/cuhk_exo_walk.py --seconds 70 [--odom 0] [--kp 1500]

Prints a per-step table and the summary (steps walked, step lengths, peak crutch force,
peak joint torque / power, COP in the desired SLSP area, min COM height, wall time).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import asdict, dataclass, replace

from controller.odom import DLSP, MODE_WALK, Odom, OdomParams
from mechanics.cuhk_exo import CuhkExo, CuhkExoParams

H = 1e-3


@dataclass(frozen=True)
class ArmParams:
    kp_pitch: float = 0.0  # N m/rad, extra, total over the planted crutches (estimate)
    kd_pitch: float = 0.0  # N m s/rad
    pitch_des_rad: float | None = None  # None: the standing lean (trunk_pitch at start)
    axial: str = "hold"  # "hold" | "force"
    push_fraction: float = 0.10  # axial = force: push per planted crutch / body weight
    tip_ahead_m: float = 0.35  # new tip = front ankle + this (chosen at lift-off)
    lift_m: float = 0.06
    press_m: float = 0.005  # the path ends this far below the ground
    windows: tuple = ((0.27, 0.37), (0.38, 0.48))
    land_speed_mps: float = 0.05  # after the path: lower until the tip carries land_force_N
    land_force_N: float = 30.0
    shoulder: str = "spring"  # planted: "spring" (held angle vs desired pitch) | "pin"
    kf_pitch: float = 2000.0  # axial = force: N/rad on the pitch error (total per crutch)
    df_pitch: float = 200.0  # N s/rad
    push_max_fraction: float = 0.4
    lateral_m: float = 0.0  # handle offset across the crutch axis (0: on the axis)
    ideal_kp: float = 0.0  # diagnostic: ideal external trunk-pitch PD (input trunk_torque)
    ideal_kd: float = 0.0
    friction_use: float = 0.3  # extra shoulder torque <= this * F_tip * L (tip friction)  # half-cycle phase u of the two swings
    start_delay_s: float = 0.0  # walking starts after this standing time
    walk: bool = True


class Walker:
    def __init__(self, arm: ArmParams, odom: OdomParams, wearer_kg=66.0, height_m=1.70):
        self.m = m = CuhkExo(CuhkExoParams.from_yaml(wearer_mass_kg=wearer_kg,
                                                     wearer_height_m=height_m))
        m.initialize(0.0)
        self.arm = arm
        self.ctl = Odom(odom)
        self.odom_p = odom
        cr = m.params.crutches
        self.k_sh = cr.shoulder_stiffness_Nm_per_rad
        self.k_hand = cr.hand_stiffness_N_per_m
        self.L = m.crutch_length_m
        self.c_c = cr.link_com_fraction * self.L
        self.sh_local = (0.0, m._wb.hat.length_m - m._trunk_com)
        self.pitch_des = arm.pitch_des_rad if arm.pitch_des_rad is not None else m.y[26]
        self.weight = m.total_mass_kg * 9.81
        self.state = ["planted", "planted"]
        self.swing = [None, None]
        g = self.geometry()
        self.hold = [list(m.u[6:8]), list(m.u[8:10])]
        self.done_u = [-1, -1]
        self.f_push = [0.0, 0.0]
        self.land_count = [0, 0]
        self.ideal_peak = 0.0
        self.a_land = [g["crutch"][0]["angle"], g["crutch"][1]["angle"]]  # half-cycle index of the last swing of each crutch
        self.g0 = g

    # -- geometry from the Exudyn state -------------------------------------------------
    def geometry(self):
        m = self.m
        sd = m._mbs.systemData
        q = sd.GetODE2Coordinates().tolist()
        v = sd.GetODE2Coordinates_t().tolist()
        xt, yt, tht = m._pose(q, 0)
        it = m._bodies[0][0]
        lx, ly = self.sh_local
        c, s = math.cos(tht), math.sin(tht)
        sh = (xt + c * lx - s * ly, yt + s * lx + c * ly)
        out = {"pitch": tht, "pitch_rate": v[it + 2], "shoulder": sh, "crutch": []}
        for cj in m._crutches:
            x, y, th = m._pose(q, cj["body"])
            c, s = math.cos(th), math.sin(th)
            top = (x - s * self.c_c, y + c * self.c_c)
            ly = self.c_c - self.L
            tip = (x - s * ly, y + c * ly)
            out["crutch"].append({"angle": th, "top": top, "tip": tip})
        mt = my = 0.0
        for i, mass, _ in m._bodies:
            my += mass * (m._ref[i + 1] + q[i + 1])
            mt += mass
        out["com_y"] = my / mt
        return out

    # -- the patient's arms -------------------------------------------------------------
    def arms(self, t, g, half_u, half_index, front_ankle_x):
        a, m = self.arm, self.m
        fn = m.y[18:20]
        for j in range(2):  # lift-off decisions (DLSP windows), target chosen once here
            w0, w1 = a.windows[j]
            if (a.walk and self.state[j] == "planted" and w0 <= half_u < w1
                    and self.done_u[j] != half_index):
                tip = g["crutch"][j]["tip"]
                self.state[j] = "swing"
                self.done_u[j] = half_index
                dur = (w1 - w0) * 2.0 * self.odom_p.step_period_s
                self.swing[j] = (t, dur, tip, (front_ankle_x + a.tip_ahead_m, -a.press_m))
        planted = [j for j in range(2) if self.state[j] == "planted"]
        tau_trunk = a.kp_pitch * (self.pitch_des - g["pitch"]) - a.kd_pitch * g["pitch_rate"]
        sh = g["shoulder"]
        for j in range(2):
            cj = g["crutch"][j]
            rel = cj["angle"] - g["pitch"]
            if self.state[j] in ("swing", "landing"):
                t0, dur, p0, p1 = self.swing[j]
                s = min(1.0, (t - t0) / dur)
                sm = s * s * (3.0 - 2.0 * s)
                xt = p0[0] + (p1[0] - p0[0]) * sm
                yt = p0[1] + (p1[1] - p0[1]) * s + a.lift_m * math.sin(math.pi * s)
                if s >= 1.0:  # put down until the tip carries: lower at land_speed
                    self.state[j] = "landing"
                    yt = p1[1] - a.land_speed_mps * (t - t0 - dur)
                sa = max(-0.95, min(0.95, (xt - sh[0]) / self.L))
                ang = math.asin(sa)
                dy = yt + self.L * math.cos(ang) - sh[1]
                m.u[4 + j] = ang - g["pitch"]
                m.u[6 + 2 * j], m.u[7 + 2 * j] = 0.0, dy
                self.land_count[j] = self.land_count[j] + 1 if fn[j] > a.land_force_N else 0
                if self.state[j] == "landing" and self.land_count[j] >= 20:
                    self.state[j] = "planted"
                    self.hold[j] = [0.0, dy]
                    self.a_land[j] = ang  # absolute crutch angle at touch-down
                continue
            # planted: the arm holds the crutch at its landing angle relative to the DESIRED
            # trunk pitch (the shoulder spring: a PD on the absolute pitch error, k_s per
            # crutch), plus an extra PD share limited by what the tip friction can hold
            if a.shoulder == "spring":
                base = self.a_land[j] - self.pitch_des
            else:  # "pin": no torque beyond the extra share
                base = rel
            extra = -tau_trunk / max(1, len(planted))  # on the crutch
            lim = a.friction_use * fn[j] * self.L
            extra = max(-lim, min(lim, extra))
            m.u[4 + j] = base + extra / self.k_sh
            if a.axial == "force":
                # the arm pushes along the crutch like a quadruped's front leg: less when the
                # trunk pitches back (pitch > desired), more when it pitches forward
                e = (math.sin(cj["angle"]), -math.cos(cj["angle"]))  # top -> tip
                nrm = (-e[1], e[0])
                f = (a.push_fraction * self.weight
                     + a.kf_pitch * (self.pitch_des - g["pitch"]) - a.df_pitch * g["pitch_rate"])
                f = max(0.0, min(a.push_max_fraction * self.weight, f))
                self.f_push[j] = f
                cur = (cj["top"][0] - sh[0], cj["top"][1] - sh[1])
                ax = cur[0] * e[0] + cur[1] * e[1] + f / self.k_hand
                lat = a.lateral_m
                m.u[6 + 2 * j] = ax * e[0] + lat * nrm[0]
                m.u[7 + 2 * j] = ax * e[1] + lat * nrm[1]
                self.hold[j] = [m.u[6 + 2 * j], m.u[7 + 2 * j]]
            else:
                m.u[6 + 2 * j], m.u[7 + 2 * j] = self.hold[j]
        if a.ideal_kp or a.ideal_kd:
            m.u[10] = (a.ideal_kp * (self.pitch_des - g["pitch"])
                       - a.ideal_kd * g["pitch_rate"])
            self.ideal_peak = max(self.ideal_peak, abs(m.u[10]))
        return tau_trunk


def run(arm: ArmParams, odom: OdomParams, seconds: float, verbose=True, trace=None):
    wall0 = time.perf_counter()
    w = Walker(arm, odom)
    m, ctl = w.m, w.ctl
    n = round(seconds / H)
    per = odom.step_period_s
    stats = {"peak_crutch_N": 0.0, "peak_tau": [0.0] * 4, "peak_pow": [0.0] * 4,
             "com_min": 9.0, "slsp_samples": 0, "slsp_in_area": 0, "slsp_behind": 0,
             "slsp_ahead": 0, "fell_at": None, "steps": [], "front_x": [], "ideal_abs": [0.0, 0.0],
             "ideal_n": [0, 0], "peak_tau_trunk": 0.0}
    last_half = -1
    out = None
    walk_t0 = arm.start_delay_s
    for k in range(n):
        t = k * H
        y = m.y
        q, qd = y[0:6], y[6:12]
        foot_x, crutch_x, cop_x = y[20:22], y[22], y[23]
        mode = MODE_WALK if (arm.walk and t >= walk_t0) else 0
        out = ctl.step(t, q[:4], qd[:4], list(foot_x), crutch_x, cop_x, mode)
        tau = out[0:4]
        m.u[0:4] = tau
        phase, support = out[12], int(out[13])
        tw = t - walk_t0
        if mode == MODE_WALK:
            half_index = math.floor(tw / per)
            half_u = phase if phase < 0.5 else phase - 0.5
            swing_leg = (odom.first_swing + half_index) % 2
        else:
            half_index, half_u, swing_leg = -1, 0.0, 0
        stance = 1 - swing_leg
        front = max(range(2), key=lambda i: foot_x[i])
        g = w.geometry()
        tau_tr = w.arms(t, g, half_u, half_index, foot_x[front])
        # measurements
        stats["peak_crutch_N"] = max(stats["peak_crutch_N"], *y[18:20])
        stats["peak_tau_trunk"] = max(stats["peak_tau_trunk"], abs(tau_tr))
        for i in range(4):
            stats["peak_tau"][i] = max(stats["peak_tau"][i], abs(tau[i]))
            stats["peak_pow"][i] = max(stats["peak_pow"][i], abs(tau[i] * qd[i]))
        stats["com_min"] = min(stats["com_min"], g["com_y"])
        ph = 0 if support == DLSP else 1
        stats["ideal_abs"][ph] += abs(m.u[10])
        stats["ideal_n"][ph] += 1
        if mode == MODE_WALK and support != DLSP and tw >= odom.ramp_s:
            L = crutch_x - foot_x[stance]
            f = (cop_x - foot_x[stance]) / L if abs(L) > 0.01 else float("nan")
            stats["slsp_samples"] += 1
            if 0.30 <= f <= 0.42:
                stats["slsp_in_area"] += 1
            elif f < 0.30:
                stats["slsp_behind"] += 1
            else:
                stats["slsp_ahead"] += 1
        if trace is not None and k % 20 == 0:
            trace.append([round(t, 3), *[round(v, 4) for v in y[:4]], round(g["pitch"], 4),
                          round(g["com_y"], 4), *[round(v, 1) for v in y[12:14]],
                          *[round(v, 1) for v in y[18:20]], *[round(v, 4) for v in y[20:24]],
                          round(tau_tr, 1), *w.state, round(half_u, 3), support,
                          *[round(v, 1) for v in tau],
                          *[round(c, 3) for cj in g["crutch"] for c in cj["tip"]],
                          *[round(c, 3) for c in g["shoulder"]],
                          *[round(v, 3) for v in m.u[4:10]]])
        if mode == MODE_WALK and half_index != last_half:
            if last_half >= 0:
                sl = foot_x[1 - stance] - foot_x[stance]  # the previous swing leg vs stance
                prev_swing = (odom.first_swing + last_half) % 2
                sl = foot_x[prev_swing] - foot_x[1 - prev_swing]
                stats["steps"].append(round(sl, 4))
                stats["front_x"].append(round(max(foot_x), 4))
                if verbose:
                    print(f"t={t:6.2f} step {last_half + 1}: leg {'LR'[prev_swing]} "
                          f"step length {sl:+.3f} m, feet {foot_x[0]:+.3f} {foot_x[1]:+.3f},"
                          f" tips {crutch_x:+.3f}, pitch {math.degrees(g['pitch']):+.1f} deg,"
                          f" com_y {g['com_y']:.3f}", flush=True)
            last_half = half_index
        if abs(g["pitch"]) > 0.7 or g["com_y"] < 0.6:
            stats["fell_at"] = round(t, 3)
            if verbose:
                print(f"FELL at t={t:.3f}: pitch {math.degrees(g['pitch']):.1f} deg, "
                      f"com_y {g['com_y']:.3f}", flush=True)
            break
        m.step(t, H)
    wall = time.perf_counter() - wall0
    sim_t = (k + 1) * H
    steps_ok = sum(1 for s in stats["steps"] if s > 0.1)
    stats.update(sim_s=round(sim_t, 3), wall_s=round(wall, 1),
                 wall_per_sim_s=round(wall / sim_t, 3), steps_forward=steps_ok,
                 slsp_in_area_fraction=(round(stats["slsp_in_area"] / stats["slsp_samples"], 3)
                                        if stats["slsp_samples"] else None),
                 peak_tau=[round(v, 1) for v in stats["peak_tau"]],
                 peak_pow=[round(v, 1) for v in stats["peak_pow"]],
                 peak_crutch_N=round(stats["peak_crutch_N"], 1),
                 com_min=round(stats["com_min"], 4), peak_tau_trunk=round(stats["peak_tau_trunk"], 1),
                 weight_N=round(w.weight, 1),
                 mean_abs_ideal_dlsp_slsp_Nm=[round(a / max(1, n), 1) for a, n in
                                              zip(stats["ideal_abs"], stats["ideal_n"], strict=True)], peak_ideal_trunk_Nm=round(w.ideal_peak, 1))
    m.terminate()
    return stats


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--stand", action="store_true", help="no walking, arm law only")
    ap.add_argument("--kp", type=float, default=ArmParams.kp_pitch)
    ap.add_argument("--kd", type=float, default=ArmParams.kd_pitch)
    ap.add_argument("--axial", default=ArmParams.axial)
    ap.add_argument("--push", type=float, default=ArmParams.push_fraction)
    ap.add_argument("--shoulder", default=ArmParams.shoulder)
    ap.add_argument("--kf", type=float, default=ArmParams.kf_pitch)
    ap.add_argument("--df", type=float, default=ArmParams.df_pitch)
    ap.add_argument("--pitch-des", type=float, default=None, help="deg, forward negative")
    ap.add_argument("--friction-use", type=float, default=ArmParams.friction_use)
    ap.add_argument("--ahead", type=float, default=ArmParams.tip_ahead_m)
    ap.add_argument("--odom", type=int, default=1)
    ap.add_argument("--kp-hip", type=float, default=OdomParams.kp_hip)
    ap.add_argument("--kd-hip", type=float, default=OdomParams.kd_hip)
    ap.add_argument("--kp-knee", type=float, default=OdomParams.kp_knee)
    ap.add_argument("--kd-knee", type=float, default=OdomParams.kd_knee)
    ap.add_argument("--dlsp-area", type=float, nargs=2, default=None,
                    help="ODOM DLSP COP area (fractions of rear -> front foot)")
    ap.add_argument("--phi-max", type=float, default=OdomParams.phi_max_rad)
    ap.add_argument("--ideal", type=float, nargs=2, default=(0.0, 0.0),
                    help="diagnostic ideal trunk-pitch PD kp kd (external torque)")
    ap.add_argument("--tau-max", type=float, default=OdomParams.tau_max_hip)
    ap.add_argument("--trace", default=None, help="write a 50 Hz trace (json) here")
    a = ap.parse_args()
    arm = ArmParams(kp_pitch=a.kp, kd_pitch=a.kd, axial=a.axial, push_fraction=a.push,
                    tip_ahead_m=a.ahead, walk=not a.stand,
                    shoulder=a.shoulder, kf_pitch=a.kf, df_pitch=a.df,
                    friction_use=a.friction_use, ideal_kp=a.ideal[0], ideal_kd=a.ideal[1],
                    pitch_des_rad=None if a.pitch_des is None else math.radians(a.pitch_des))
    odom = replace(OdomParams(), odom_enable=a.odom, kp_hip=a.kp_hip, kd_hip=a.kd_hip,
                   kp_knee=a.kp_knee, kd_knee=a.kd_knee, tau_max_hip=a.tau_max,
                   tau_max_knee=a.tau_max, phi_max_rad=a.phi_max)
    if a.dlsp_area:
        odom = replace(odom, dlsp_area_low=a.dlsp_area[0], dlsp_area_high=a.dlsp_area[1])
    trace = [] if a.trace else None
    stats = run(arm, odom, a.seconds, trace=trace)
    stats["arm"] = asdict(arm)
    print(json.dumps({k: v for k, v in stats.items() if k != "arm"}))
    if a.trace:
        with open(a.trace, "w") as f:
            json.dump(trace, f)


if __name__ == "__main__":
    main()
