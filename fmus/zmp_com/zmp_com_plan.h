/*
 * Walk plan of zmp_com: footsteps, swing-foot trajectory and reference ZMP as functions of
 * the plan sample.  The C twin of controller/zmp_com.py (Plan, plan_segment, plan_zmp,
 * plan_feet, landing_x, ...): same integer segment arithmetic and the same floating-point
 * operations in the same order.  Plan and timing: that module's docstring, step 1.
 */
#ifndef ZMP_COM_PLAN_H
#define ZMP_COM_PLAN_H

#include "zmp_com_params.h"

typedef struct {
    double origin_x;  /* both feet at x = origin_x when the plan starts [m] */
    long long n_eff;  /* steps of this plan (n_steps, less after a stop request) */
    int first_swing;  /* 0 = left, 1 = right */
    long long n_ss;   /* single support [samples] */
    long long n_ds;   /* double support between steps [samples] */
    long long n_tr;   /* initial / final transfer [samples] */
} ZcPlan;

/* plan segments (zmp_com.py SEG_*) */
enum { ZC_SEG_LEAD, ZC_SEG_TRANSFER_IN, ZC_SEG_SINGLE, ZC_SEG_DOUBLE, ZC_SEG_TRANSFER_OUT,
       ZC_SEG_DONE };

/* First plan sample after the plan (standing at the end). */
long long zc_plan_end(const ZcPlan *pl);

/* Segment kind at plan sample n; *k = step index, *j = samples into the segment. */
int zc_plan_segment(const ZcPlan *pl, long long n, long long *k, long long *j);

/* Where step j puts its swing foot (j < 0: the start position) [m]. */
double zc_landing_x(const ZcPlan *pl, const ZcParams *p, long long j);

/* Reference ZMP with the feet side by side at origin_x (support centre + offsets). */
void zc_stand_zmp(const ZcParams *p, double origin_x, double *zx, double *zy);

/* Reference ZMP at plan sample n. */
void zc_plan_zmp(const ZcPlan *pl, const ZcParams *p, long long n, double *zx, double *zy);

/* Feet at plan sample n: sole x[2], sole height z[2] (0 left, 1 right), *support (0 double,
 * 1 left stance, 2 right stance) and *steps (steps completed). */
void zc_plan_feet(const ZcPlan *pl, const ZcParams *p, long long n, double x[2], double z[2],
                  int *support, long long *steps);

/* Phase in the stride (two steps) at plan sample n, 0 outside complete strides
 * (zmp_com.py gait_phase). */
double zc_gait_phase(const ZcPlan *pl, long long n);

/* Lateral foot / hip offset of leg (0 left: +hip_half_width_m, 1 right: -) [m]. */
double zc_leg_y(const ZcParams *p, int leg);

#endif /* ZMP_COM_PLAN_H */
