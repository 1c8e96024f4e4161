/* Walk plan of zmp_com (see zmp_com_plan.h; Python twin controller/zmp_com.py). */
#include "zmp_com_plan.h"

long long zc_plan_end(const ZcPlan *pl)
{
    return 2 * pl->n_tr + pl->n_eff * pl->n_ss + (pl->n_eff - 1) * pl->n_ds;
}

static int swing_leg(const ZcPlan *pl, long long j) { return (int)((pl->first_swing + j) % 2); }

double zc_landing_x(const ZcPlan *pl, const ZcParams *p, long long j)
{
    if (j < 0) return pl->origin_x;
    if (j < pl->n_eff - 1) return pl->origin_x + (double)(j + 1) * p->step_length_m;
    return pl->origin_x + (double)(pl->n_eff - 1) * p->step_length_m;
}

/* x of foot `leg` before the swing of step k (after steps 0 .. k-1) */
static double foot_x_before(const ZcPlan *pl, const ZcParams *p, int leg, long long k)
{
    if (k < 1) return pl->origin_x;
    if (swing_leg(pl, k - 1) == leg) return zc_landing_x(pl, p, k - 1);
    return zc_landing_x(pl, p, k - 2);
}

double zc_leg_y(const ZcParams *p, int leg)
{
    return leg == 0 ? p->hip_half_width_m : -p->hip_half_width_m;
}

int zc_plan_segment(const ZcPlan *pl, long long n, long long *k, long long *j)
{
    const long long last = pl->n_eff - 1;
    const long long per = pl->n_ss + pl->n_ds;
    long long e_ss, m, r;
    *k = 0;
    *j = n;
    if (n < 0) return ZC_SEG_LEAD;
    if (n < pl->n_tr) return ZC_SEG_TRANSFER_IN;
    e_ss = pl->n_tr + last * per + pl->n_ss;
    if (n >= e_ss) {
        *k = last;
        *j = n - e_ss;
        return *j < pl->n_tr ? ZC_SEG_TRANSFER_OUT : ZC_SEG_DONE;
    }
    m = n - pl->n_tr;
    *k = m / per; /* m >= 0: C and Python floor division agree */
    r = m - *k * per;
    if (r < pl->n_ss) {
        *j = r;
        return ZC_SEG_SINGLE;
    }
    *j = r - pl->n_ss;
    return ZC_SEG_DOUBLE;
}

void zc_stand_zmp(const ZcParams *p, double origin_x, double *zx, double *zy)
{
    *zx = origin_x + p->sole_offset_x_m + p->com_offset_x_m;
    *zy = p->com_offset_y_m;
}

static double lerp(double a, double b, long long j, long long n)
{
    return a + (b - a) * ((double)j / (double)n);
}

void zc_plan_zmp(const ZcPlan *pl, const ZcParams *p, long long n, double *zx, double *zy)
{
    long long k, j;
    const int kind = zc_plan_segment(pl, n, &k, &j);
    double ax, ay, bx, by;
    int st, sw;
    if (kind == ZC_SEG_LEAD) {
        zc_stand_zmp(p, pl->origin_x, zx, zy);
        return;
    }
    if (kind == ZC_SEG_SINGLE) {
        st = 1 - swing_leg(pl, k);
        *zx = foot_x_before(pl, p, st, k) + p->sole_offset_x_m;
        *zy = zc_leg_y(p, st);
        return;
    }
    if (kind == ZC_SEG_DOUBLE) {
        st = 1 - swing_leg(pl, k);
        sw = swing_leg(pl, k);
        ax = foot_x_before(pl, p, st, k) + p->sole_offset_x_m;
        ay = zc_leg_y(p, st);
        bx = zc_landing_x(pl, p, k) + p->sole_offset_x_m;
        by = zc_leg_y(p, sw);
        *zx = lerp(ax, bx, j, pl->n_ds);
        *zy = lerp(ay, by, j, pl->n_ds);
        return;
    }
    if (kind == ZC_SEG_TRANSFER_IN) {
        st = 1 - swing_leg(pl, 0);
        zc_stand_zmp(p, pl->origin_x, &ax, &ay);
        bx = pl->origin_x + p->sole_offset_x_m;
        by = zc_leg_y(p, st);
        *zx = lerp(ax, bx, j, pl->n_tr);
        *zy = lerp(ay, by, j, pl->n_tr);
        return;
    }
    zc_stand_zmp(p, zc_landing_x(pl, p, pl->n_eff - 1), &bx, &by);
    if (kind == ZC_SEG_DONE) {
        *zx = bx;
        *zy = by;
        return;
    }
    st = 1 - swing_leg(pl, k);
    ax = foot_x_before(pl, p, st, k) + p->sole_offset_x_m;
    ay = zc_leg_y(p, st);
    *zx = lerp(ax, bx, j, pl->n_tr);
    *zy = lerp(ay, by, j, pl->n_tr);
}

void zc_plan_feet(const ZcPlan *pl, const ZcParams *p, long long n, double x[2], double z[2],
                  int *support, long long *steps)
{
    long long k, j, kk;
    const int kind = zc_plan_segment(pl, n, &k, &j);
    z[0] = 0.0;
    z[1] = 0.0;
    if (kind == ZC_SEG_SINGLE) {
        const int sw = swing_leg(pl, k);
        const int st = 1 - sw;
        const double s = (double)j / (double)pl->n_ss;
        const double x0 = foot_x_before(pl, p, sw, k);
        const double x1 = zc_landing_x(pl, p, k);
        const double om = 1.0 - s;
        x[st] = foot_x_before(pl, p, st, k);
        x[sw] = x0 + (x1 - x0) * (s * s * s * (10.0 - 15.0 * s + 6.0 * s * s));
        z[sw] = p->step_height_m * (64.0 * (s * s * s) * (om * om * om));
        *support = st == 0 ? 1 : 2;
        *steps = k;
        return;
    }
    if (kind == ZC_SEG_LEAD || kind == ZC_SEG_TRANSFER_IN)
        kk = 0;
    else if (kind == ZC_SEG_DOUBLE)
        kk = k + 1;
    else
        kk = pl->n_eff;
    x[0] = foot_x_before(pl, p, 0, kk);
    x[1] = foot_x_before(pl, p, 1, kk);
    *support = 0;
    *steps = kk;
}

double zc_gait_phase(const ZcPlan *pl, long long n)
{
    long long k, j, per, r;
    const int kind = zc_plan_segment(pl, n, &k, &j);
    if (kind != ZC_SEG_SINGLE && kind != ZC_SEG_DOUBLE) return 0.0;
    if ((k | 1) >= pl->n_eff - 1) return 0.0; /* the stride's second step is the last */
    per = pl->n_ss + pl->n_ds;
    r = kind == ZC_SEG_SINGLE ? j : pl->n_ss + j;
    return (double)((k & 1) * per + r) / (double)(2 * per);
}
