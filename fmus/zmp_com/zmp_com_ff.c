/*
 * Static feedforward of zmp_com (zmp_com_ff.h): the C twin of controller/zmp_com.py
 * static_leg_torques / support_load.
 */
#include "zmp_com_ff.h"

#include <math.h>

typedef double M3[3][3];

static void rx(double a, M3 r)
{
    const double c = cos(a), s = sin(a);
    r[0][0] = 1.0, r[0][1] = 0.0, r[0][2] = 0.0;
    r[1][0] = 0.0, r[1][1] = c, r[1][2] = -s;
    r[2][0] = 0.0, r[2][1] = s, r[2][2] = c;
}

static void ry(double a, M3 r)
{
    const double c = cos(a), s = sin(a);
    r[0][0] = c, r[0][1] = 0.0, r[0][2] = s;
    r[1][0] = 0.0, r[1][1] = 1.0, r[1][2] = 0.0;
    r[2][0] = -s, r[2][1] = 0.0, r[2][2] = c;
}

static void rz(double a, M3 r)
{
    const double c = cos(a), s = sin(a);
    r[0][0] = c, r[0][1] = -s, r[0][2] = 0.0;
    r[1][0] = s, r[1][1] = c, r[1][2] = 0.0;
    r[2][0] = 0.0, r[2][1] = 0.0, r[2][2] = 1.0;
}

/* out = a b (each element summed left to right; out may not alias a or b) */
static void mul3(M3 a, M3 b, M3 out)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
}

static void rot3(M3 a, double v0, double v1, double v2, double out[3])
{
    int i;
    for (i = 0; i < 3; i++) out[i] = a[i][0] * v0 + a[i][1] * v1 + a[i][2] * v2;
}

void zc_static_leg_torques(const ZcParams *p, const double q6[6], double side, double f_z,
                           const double cop[3], double tau[6])
{
    const double haa = q6[0], hfe = q6[1], hee = q6[2], kfe = q6[3], aie = q6[4], adp = q6[5];
    const double l1 = p->thigh_length_m, l2 = p->shank_length_m, g = -ZC_G;
    M3 r0, r1, rt, rs, ra, rf, t;
    double knee[3], d_s[3], ankle[3], c_t[3], d_c[3], c_s[3], d_f[3], c_f[3];
    double e[6][3], pt[6][3], mass[4], com[4][3];
    static const int first[6] = {0, 0, 0, 1, 3, 2}; /* first distal body per joint */
    int i, j, b;

    rz(side * hee, r0);
    rx(side * haa, t);
    mul3(r0, t, r1);
    ry(-hfe, t);
    mul3(r1, t, rt);
    ry(kfe, t);
    mul3(rt, t, rs);
    ry(-adp, t);
    mul3(rs, t, ra);
    rx(side * aie, t);
    mul3(ra, t, rf);
    rot3(rt, 0.0, 0.0, -l1, knee);
    rot3(rs, 0.0, 0.0, -l2, d_s);
    for (i = 0; i < 3; i++) ankle[i] = knee[i] + d_s[i];
    rot3(rt, 0.0, 0.0, -p->ff_thigh_com * l1, c_t);
    rot3(rs, 0.0, 0.0, -p->ff_shank_com * l2, d_c);
    for (i = 0; i < 3; i++) c_s[i] = knee[i] + d_c[i];
    rot3(rf, p->ff_foot_com_x_m, 0.0, p->ff_foot_com_z_m, d_f);
    for (i = 0; i < 3; i++) c_f[i] = ankle[i] + d_f[i];
    mass[0] = p->ff_thigh_kg, mass[1] = p->ff_shank_kg, mass[2] = p->ff_ankle_kg;
    mass[3] = p->ff_foot_kg;
    for (i = 0; i < 3; i++) {
        com[0][i] = c_t[i], com[1][i] = c_s[i], com[2][i] = ankle[i], com[3][i] = c_f[i];
        pt[0][i] = pt[1][i] = pt[2][i] = 0.0; /* HAA, HFE, HEE at the hip centre */
        pt[3][i] = knee[i];
        pt[4][i] = pt[5][i] = ankle[i];
    }
    rot3(r0, side, 0.0, 0.0, e[0]);  /* HAA */
    rot3(r1, 0.0, -1.0, 0.0, e[1]);  /* HFE */
    e[2][0] = 0.0, e[2][1] = 0.0, e[2][2] = side; /* HEE */
    rot3(rt, 0.0, 1.0, 0.0, e[3]);   /* KFE */
    rot3(ra, side, 0.0, 0.0, e[4]);  /* AIE */
    rot3(rs, 0.0, -1.0, 0.0, e[5]);  /* ADP */
    for (j = 0; j < 6; j++) {
        double sx = 0.0, sy = 0.0, sm = 0.0, mx, my, fz;
        for (b = first[j]; b < 4; b++) {
            sx = sx + mass[b] * com[b][0];
            sy = sy + mass[b] * com[b][1];
            sm = sm + mass[b];
        }
        mx = sy * g + cop[1] * f_z;
        my = -(sx * g) - cop[0] * f_z;
        fz = sm * g + f_z;
        tau[j] = -(e[j][0] * (mx - pt[j][1] * fz) + e[j][1] * (my + pt[j][0] * fz));
    }
}

void zc_support_load(const ZcParams *p, double zx, double zy, const double ax[2],
                     const double ay[2], int support, double f[2], double cop[4])
{
    const double w = p->ff_total_mass_kg * ZC_G;
    const double c0x = ax[0] + p->sole_offset_x_m, c1x = ax[1] + p->sole_offset_x_m;
    double cx, cy, lo, hi;
    int leg;
    if (support == 0) {
        const double dx = c0x - c1x, dy = ay[0] - ay[1];
        double a = ((zx - c1x) * dx + (zy - ay[1]) * dy) / (dx * dx + dy * dy);
        a = a > 1.0 ? 1.0 : (a < 0.0 ? 0.0 : a);
        f[0] = a * w;
        f[1] = (1.0 - a) * w;
        cop[0] = c0x, cop[1] = ay[0], cop[2] = c1x, cop[3] = ay[1];
        return;
    }
    leg = support == 1 ? 0 : 1;
    cx = zx, lo = ax[leg] + p->ff_cop_x_min_m, hi = ax[leg] + p->ff_cop_x_max_m;
    cx = cx < lo ? lo : (cx > hi ? hi : cx);
    cy = zy, lo = ay[leg] - p->ff_cop_half_width_m, hi = ay[leg] + p->ff_cop_half_width_m;
    cy = cy < lo ? lo : (cy > hi ? hi : cy);
    f[0] = leg == 0 ? w : 0.0;
    f[1] = leg == 0 ? 0.0 : w;
    if (leg == 0)
        cop[0] = cx, cop[1] = cy, cop[2] = c1x, cop[3] = ay[1];
    else
        cop[0] = c0x, cop[1] = ay[0], cop[2] = cx, cop[3] = cy;
}
