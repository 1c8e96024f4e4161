/*
 * zmp_com model core (see zmp_com_core.h).  Every function mirrors its namesake in
 * controller/zmp_com.py (ZmpCom._transitions, _targets, _ik, _sample, step; _cart_table,
 * _modify): same operations in the same order, so that both agree to the last bit.
 * Compile without -ffast-math and without FMA contraction (-ffp-contract=off, fmus/Makefile).
 */
#include "zmp_com_core.h"
#include "torque_limit.h"
#include "zmp_com_ff.h"
#include "zmp_com_ik.h"
#include "zmp_com_preview.h"

#include <math.h>
#include <stddef.h>

void zc_ensure_gains(const ZcParams *p, ZcState *s)
{
    const int n = (int)zc_n_samples(p->preview_s);
    if (s->gains_valid && s->key_z_com == p->z_com_m && s->key_qe == p->preview_qe &&
        s->key_r == p->preview_r && s->key_n == n)
        return;
    s->riccati_converged = zcp_preview_gains(p->z_com_m, p->preview_qe, p->preview_r, n, ZC_T_S,
                                             &s->gi, s->gx, s->gp, &s->riccati_iterations);
    s->key_z_com = p->z_com_m;
    s->key_qe = p->preview_qe;
    s->key_r = p->preview_r;
    s->key_n = n;
    s->gains_valid = 1;
}

void zc_reset_state(const ZcParams *p, ZcState *s)
{
    double zx, zy;
    int i;
    zc_ensure_gains(p, s);
    s->started = 0;
    s->t0 = 0.0;
    s->next_sample = 0;
    s->state = ZC_STATE_STAND;
    s->origin_x = 0.0;
    s->walk_start = 0;
    s->plan.origin_x = 0.0;
    s->plan.n_eff = p->n_steps;
    s->plan.first_swing = p->first_swing;
    s->plan.n_ss = 0;
    s->plan.n_ds = 0;
    s->plan.n_tr = 0;
    s->truncated = 0;
    s->walk_block = 0;
    s->squat_start = 0;
    s->squat_stop = 0;
    s->squat_stop_cycle = 0.0;
    s->steps_done = 0;
    zc_stand_zmp(p, 0.0, &zx, &zy);
    s->cx[0] = zx;
    s->cy[0] = zy;
    for (i = 1; i < 3; i++) {
        s->cx[i] = 0.0;
        s->cy[i] = 0.0;
    }
    s->esx = 0.0;
    s->esy = 0.0;
    for (i = 0; i < 2; i++) {
        s->dx[i] = 0.0;
        s->dy[i] = 0.0;
    }
    for (i = 0; i <= ZC_MAX_PREVIEW; i++) {
        s->bufx[i] = zx;
        s->bufy[i] = zy;
    }
    s->head = 0;
    s->last.ik_clamped = 0.0;
    for (i = 0; i < ZC_N_JOINTS; i++) {
        s->last.q_ref[i] = 0.0;
        s->last.qd_ref[i] = 0.0;
        s->tau_ff[i] = 0.0;
    }
}

/* Reference ZMP at absolute sample m for the current state. */
static void ref_at(const ZcParams *p, const ZcState *s, long long m, double *zx, double *zy)
{
    if (s->state == ZC_STATE_WALK)
        zc_plan_zmp(&s->plan, p, m - s->walk_start, zx, zy);
    else
        zc_stand_zmp(p, s->origin_x, zx, zy);
}

/* Mode state machine at sample k (one transition per sample). */
static void transitions(const ZcParams *p, ZcState *s, long long k, int mode, int n_prev)
{
    if (mode != ZC_MODE_WALK) s->walk_block = 0;
    if (s->state == ZC_STATE_STAND) {
        if (mode == ZC_MODE_WALK && !s->walk_block) {
            s->state = ZC_STATE_WALK;
            /* plan sample 0 at the far end of the preview horizon (the lead-in) */
            s->walk_start = k + n_prev;
            s->plan.origin_x = s->origin_x;
            s->plan.n_eff = p->n_steps;
            s->plan.first_swing = p->first_swing;
            s->plan.n_ss = zc_n_samples(p->t_single_s);
            s->plan.n_ds = zc_n_samples(p->t_double_s);
            s->plan.n_tr = zc_n_samples(p->t_transfer_s);
            s->truncated = 0;
            s->steps_done = 0;
        } else if (mode == ZC_MODE_SQUAT) {
            s->state = ZC_STATE_SQUAT;
            s->squat_start = k;
            s->squat_stop = 0;
        }
    } else if (s->state == ZC_STATE_WALK) {
        const long long n = k - s->walk_start;
        if (n >= zc_plan_end(&s->plan)) {
            s->origin_x = zc_landing_x(&s->plan, p, s->plan.n_eff - 1);
            s->state = ZC_STATE_STAND;
            if (mode == ZC_MODE_WALK) s->walk_block = 1;
        } else if (mode != ZC_MODE_WALK && !s->truncated) {
            /* shorten the plan beyond the preview horizon (zmp_com.py _transitions) */
            long long ks, j, n_eff = s->plan.n_eff;
            const int kind = zc_plan_segment(&s->plan, n + n_prev, &ks, &j);
            s->truncated = 1;
            if (kind == ZC_SEG_LEAD || kind == ZC_SEG_TRANSFER_IN)
                n_eff = 1;
            else if (kind == ZC_SEG_SINGLE || kind == ZC_SEG_DOUBLE)
                n_eff = ks + 2;
            if (n_eff < s->plan.n_eff) s->plan.n_eff = n_eff;
        }
    } else { /* squat */
        const double cycle = floor((double)(k - s->squat_start) * ZC_T_S / p->squat_period_s);
        if (mode != ZC_MODE_SQUAT && !s->squat_stop) {
            s->squat_stop = 1;
            s->squat_stop_cycle = cycle;
        }
        if (s->squat_stop && cycle > s->squat_stop_cycle) s->state = ZC_STATE_STAND;
    }
}

/* Pelvis (x, y, z), sole x[2] and z[2], support and steps at sample k for the commanded CoM
 * (cx, cy) and the current state. */
static void targets(const ZcParams *p, const ZcState *s, long long k, double cx, double cy,
                    double pelvis[3], double fx[2], double fz[2], int *support,
                    long long *steps)
{
    double pz = p->pelvis_height_m;
    if (s->state == ZC_STATE_WALK) {
        zc_plan_feet(&s->plan, p, k - s->walk_start, fx, fz, support, steps);
    } else {
        fx[0] = s->origin_x;
        fx[1] = s->origin_x;
        fz[0] = 0.0;
        fz[1] = 0.0;
        *support = 0;
        *steps = s->steps_done;
        if (s->state == ZC_STATE_SQUAT) {
            const double tau = (double)(k - s->squat_start) * ZC_T_S;
            pz = pz - p->squat_depth_m * (1.0 - cos(2.0 * ZC_PI * tau / p->squat_period_s)) / 2.0;
        }
    }
    {
        const double b = p->leg_mass_fraction; /* the legs' share of the CoM (0: pelvis) */
        const double yl = p->hip_half_width_m; /* leg_y: +w left, -w right */
        pelvis[0] = (cx - b * (fx[0] + fx[1])) / (1.0 - 2.0 * b) + p->pelvis_offset_x_m;
        pelvis[1] = (cy - b * (yl + -yl)) / (1.0 - 2.0 * b);
    }
    pelvis[2] = pz;
}

/* Joint references q[12] for pelvis / feet; ankle[6] = x left, x right, y l, y r, z l, z r.
 * Returns 1 if a leg target is out of reach. */
static int leg_refs(const ZcParams *p, const double pelvis[3], const double fx[2],
                    const double fz[2], double q[ZC_N_JOINTS], double ankle[6])
{
    int leg, clamped = 0;
    for (leg = 0; leg < ZC_N_LEGS; leg++) {
        const double yl = zc_leg_y(p, leg);
        const double ax = fx[leg], ay = yl, az = fz[leg] + p->ankle_height_m;
        const double hx = pelvis[0], hy = pelvis[1] + yl, hz = pelvis[2];
        const double side = leg == 0 ? 1.0 : -1.0;
        const int out = zc_leg_ik(hx - ax, hy - ay, hz - az, side, p->thigh_length_m,
                                  p->shank_length_m, &q[6 * leg]);
        clamped = clamped || out;
        ankle[leg] = ax;
        ankle[2 + leg] = ay;
        ankle[4 + leg] = az;
    }
    return clamped;
}

/* x(k+1) = A x(k) + B u of the cart-table model */
static void cart_table(double x[3], double u)
{
    const double t = ZC_T_S;
    const double x0 = x[0] + t * x[1] + t * t / 2.0 * x[2] + t * t * t / 6.0 * u;
    const double x1 = x[1] + t * x[2] + t * t / 2.0 * u;
    const double x2 = x[2] + t * u;
    x[0] = x0;
    x[1] = x1;
    x[2] = x2;
}

/* One step of the CoM modification: ZOH of a = -(k0 dz + k1 dx + k2 dx'), |dx| bound. */
static void modify(double d[2], double dz, const double k[3], double lim)
{
    const double t = ZC_T_S;
    const double a = -(k[0] * dz + k[1] * d[0] + k[2] * d[1]);
    double x = d[0] + t * d[1] + t * t / 2.0 * a;
    double v = d[1] + t * a;
    if (x > lim) {
        x = lim;
        if (v > 0.0) v = 0.0;
    } else if (x < -lim) {
        x = -lim;
        if (v < 0.0) v = 0.0;
    }
    d[0] = x;
    d[1] = v;
}

/* One control sample k (zmp_com.py ZmpCom._sample). */
static void sample(const ZcParams *p, ZcState *s, long long k, const ZcInputs *in)
{
    const int n = s->key_n;
    const int mm = n + 1;
    const int h = s->head;
    const double zg = p->z_com_m / ZC_G;
    double zrx, zry, px, py, comx, comy, pelvis[3], fx[2], fz[2], ankle[6];
    double q_now[ZC_N_JOINTS], q_next[ZC_N_JOINTS], sx = 0.0, sy = 0.0, ux, uy, zmx, zmy;
    int support, j, i;
    long long steps;
    ZcOutputs *o = &s->last;

    transitions(p, s, k, in->mode, n);
    if (s->state == ZC_STATE_WALK) {
        zc_plan_feet(&s->plan, p, k - s->walk_start, fx, fz, &support, &steps);
        s->steps_done = steps;
    }
    zrx = s->bufx[h];
    zry = s->bufy[h];
    px = s->cx[0] - zg * s->cx[2]; /* cart-table ZMP of the planned CoM */
    py = s->cy[0] - zg * s->cy[2];
    s->esx = s->esx + (px - zrx);
    s->esy = s->esy + (py - zry);

    /* outputs of sample k (state before its update) */
    comx = s->cx[0] + s->dx[0];
    comy = s->cy[0] + s->dy[0];
    targets(p, s, k, comx, comy, pelvis, fx, fz, &support, &steps);
    if (leg_refs(p, pelvis, fx, fz, q_now, ankle)) o->ik_clamped = o->ik_clamped + 1.0;
    o->zmp_ref_x = zrx;
    o->zmp_ref_y = zry;
    o->zmp_plan_x = px;
    o->zmp_plan_y = py;
    o->com_ref_x = s->cx[0];
    o->com_ref_y = s->cy[0];
    o->com_cmd_x = comx;
    o->com_cmd_y = comy;
    o->dcom_x = s->dx[0];
    o->dcom_y = s->dy[0];
    o->support = (double)support;
    o->step_count = (double)steps;
    o->gait_state = (double)s->state;
    o->pelvis_z = pelvis[2];
    o->phase = s->state == ZC_STATE_WALK ? zc_gait_phase(&s->plan, k - s->walk_start) : 0.0;
    for (i = 0; i < ZC_N_LEGS; i++) {
        o->ankle_x[i] = ankle[i];
        o->ankle_y[i] = ankle[2 + i];
        o->ankle_z[i] = ankle[4 + i];
    }
    if (p->ff_gain != 0.0) { /* static feedforward for the posture and load of sample k */
        double f[2], cops[4];
        zc_support_load(p, px, py, &ankle[0], &ankle[2], support, f, cops);
        for (i = 0; i < ZC_N_LEGS; i++) {
            const double side = i == 0 ? 1.0 : -1.0;
            const double hx = pelvis[0], hy = pelvis[1] + zc_leg_y(p, i);
            const double cop[3] = {cops[2 * i] - hx, cops[2 * i + 1] - hy, fz[i] - pelvis[2]};
            zc_static_leg_torques(p, &q_now[6 * i], side, f[i], cop, &s->tau_ff[6 * i]);
        }
    }

    /* preview servo: jerk, then the cart-table update */
    for (j = 1; j <= n; j++) {
        int idx = h + j;
        double g;
        if (idx >= mm) idx -= mm;
        g = s->gp[j - 1];
        sx += g * s->bufx[idx];
        sy += g * s->bufy[idx];
    }
    ux = -s->gi * s->esx - (s->gx[0] * s->cx[0] + s->gx[1] * s->cx[1] + s->gx[2] * s->cx[2]) - sx;
    uy = -s->gi * s->esy - (s->gx[0] * s->cy[0] + s->gx[1] * s->cy[1] + s->gx[2] * s->cy[2]) - sy;
    cart_table(s->cx, ux);
    cart_table(s->cy, uy);

    /* CoM modification (the measured ZMP of sample k acts from k+1 on); zmp_feet: the
     * feet's F/T readings at the planned ankles of sample k */
    zmx = in->zmp_x;
    zmy = in->zmp_y;
    if (p->zmp_feet == 1 && in->foot_force[0] + in->foot_force[1] > ZC_ZMP_FEET_MIN_N) {
        const double fl = in->foot_force[0], fr = in->foot_force[1];
        const double tot = in->foot_force[0] + in->foot_force[1];
        zmx = (fl * (ankle[0] + in->foot_cop[0]) + fr * (ankle[1] + in->foot_cop[2])) / tot;
        zmy = (fl * (ankle[2] + in->foot_cop[1]) + fr * (ankle[3] + in->foot_cop[3])) / tot;
    }
    modify(s->dx, p->com_modification == 1 ? zmx - px : 0.0, p->kx, p->dcom_max_m);
    modify(s->dy, p->com_modification == 1 ? zmy - py : 0.0, p->ky, p->dcom_max_m);

    /* reference ring: the slot of sample k now holds sample k+N+1 */
    ref_at(p, s, k + n + 1, &s->bufx[h], &s->bufy[h]);
    s->head = h + 1 < mm ? h + 1 : 0;

    /* joint references and their velocity over [t_k, t_k+1) */
    targets(p, s, k + 1, s->cx[0] + s->dx[0], s->cy[0] + s->dy[0], pelvis, fx, fz, &support,
            &steps);
    leg_refs(p, pelvis, fx, fz, q_next, ankle);
    for (i = 0; i < ZC_N_JOINTS; i++) {
        o->qd_ref[i] = (q_next[i] - q_now[i]) / ZC_T_S;
        o->q_ref[i] = q_now[i];
    }
}

void zc_evaluate(const ZcParams *p, ZcState *s, double t, const ZcInputs *in, ZcOutputs *out)
{
    double last;
    int i;
    if (!s->started) {
        s->started = 1;
        s->t0 = t;
    }
    last = floor((t - s->t0) / ZC_T_S + ZC_SAMPLE_EPS);
    while ((double)s->next_sample <= last) {
        sample(p, s, s->next_sample, in);
        s->next_sample = s->next_sample + 1;
    }
    *out = s->last;
    for (i = 0; i < ZC_N_JOINTS; i++) {
        const int j = i % 6;
        double kp, kd, lim, x;
        if (j <= ZC_HEE) {
            kp = p->kp_hip;
            kd = p->kd_hip;
            lim = p->tau_max_hip;
        } else if (j == ZC_KFE) {
            kp = p->kp_knee;
            kd = p->kd_knee;
            lim = p->tau_max_knee;
        } else {
            kp = p->kp_ankle;
            kd = p->kd_ankle;
            lim = p->tau_max_ankle;
        }
        x = kp * (s->last.q_ref[i] - in->q[i]) + kd * (s->last.qd_ref[i] - in->qd[i]);
        if (p->ff_gain != 0.0) x = x + p->ff_gain * s->tau_ff[i];
        out->tau_cmd[i] = tl_clamp_torque(x, in->qd[i], lim, p->tau_max_backdrive);
    }
}
