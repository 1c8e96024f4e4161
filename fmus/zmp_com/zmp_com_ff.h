/*
 * Static feedforward of zmp_com: the joint torques that hold each leg in its reference
 * posture under the weight of its links and the planned support load.  The C twin of
 * controller/zmp_com.py static_leg_torques and support_load (same operations in the same
 * order; the statics and the load model are documented there).
 */
#ifndef ZMP_COM_FF_H
#define ZMP_COM_FF_H

#include "zmp_com_params.h"

/*
 * tau[0..5] (HAA, HFE, HEE, KFE, AIE, ADP) holding one leg in posture q6 (pelvis upright;
 * side +1 left, -1 right) with the vertical ground reaction f_z [N] at cop (x, y, z
 * relative to the hip centre [m]; f_z = 0: a swing leg).
 */
void zc_static_leg_torques(const ZcParams *p, const double q6[6], double side, double f_z,
                           const double cop[3], double tau[6]);

/*
 * Planned vertical ground reaction f[leg] [N] and its point cop[2 leg], cop[2 leg + 1]
 * (x, y, ground frame [m]) from the planned ZMP (zx, zy), the planned ankles ax[2], ay[2]
 * and the support (0 double, 1 left stance, 2 right stance).
 */
void zc_support_load(const ZcParams *p, double zx, double zy, const double ax[2],
                     const double ay[2], int support, double f[2], double cop[4]);

#endif /* ZMP_COM_FF_H */
