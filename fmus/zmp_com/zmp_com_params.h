/*
 * zmp_com parameters and constants (AutoLEE-II self-balancing walking controller, see
 * zmp_com_core.h).  Names, start values and checks equal controller/zmp_com.py
 * (ZmpComParams, check_params); sources of the values there and in the model descriptions.
 */
#ifndef ZMP_COM_PARAMS_H
#define ZMP_COM_PARAMS_H

#define ZC_T_S 0.001          /* control step [s] (AutoLEE-II: EtherCAT at 1 kHz) */
#define ZC_N_LEGS 2
#define ZC_N_JOINTS 12        /* index 6 * leg + j, leg 0 left; j: HAA HFE HEE KFE AIE ADP */
#define ZC_MAX_PREVIEW 2500   /* longest preview horizon [samples]: fixed arrays */
#define ZC_MAX_STEPS 100000   /* most steps of one walk plan */
#define ZC_REACH_TOL_M 1e-9   /* hip-ankle distance slack before a target counts out of reach */
#define ZC_SAMPLE_EPS 1e-6    /* slack of the sample index against round-off in t [samples] */
#define ZC_ZMP_FEET_MIN_N 1.0 /* zmp_feet: below this total foot force the zmp inputs [N] */
#define ZC_G 9.81             /* [m/s^2] (controller/lipm.py G) */
#define ZC_PI 3.14159265358979323846

enum { ZC_HAA, ZC_HFE, ZC_HEE, ZC_KFE, ZC_AIE, ZC_ADP };

typedef struct {
    /* gait plan */
    int n_steps;              /* steps of one walk plan, 1 .. ZC_MAX_STEPS (fixed) */
    int first_swing;          /* 0 = left, 1 = right (fixed) */
    double step_length_m;     /* footstep advance per step [m] */
    double hip_half_width_m;  /* lateral hip centre and foot position [m] */
    double t_single_s;        /* single support [s] */
    double t_double_s;        /* double support between steps [s] */
    double t_transfer_s;      /* initial and final double support [s] */
    double step_height_m;     /* swing clearance at mid swing [m] */
    double sole_offset_x_m;   /* sole centre ahead of the ankle [m] */
    double com_offset_x_m;    /* stand: CoM/ZMP shift forward (tunable) [m] */
    double com_offset_y_m;    /* stand: CoM/ZMP shift left (tunable) [m] */
    double pelvis_height_m;   /* hip centre height standing [m] */
    double pelvis_offset_x_m; /* hip centres ahead of the commanded CoM [m] */
    double leg_mass_fraction; /* legs' share b of the CoM: pelvis = (c - b sum feet)/(1-2b) */
    double thigh_length_m;    /* [m] */
    double shank_length_m;    /* [m] */
    double ankle_height_m;    /* ankle centre above the sole [m] */
    /* preview control */
    double z_com_m;           /* LIPM CoM height [m] */
    double preview_s;         /* preview horizon [s] */
    double preview_qe;        /* weight of the ZMP error */
    double preview_r;         /* weight of the jerk */
    /* CoM modification (tunable) */
    double kx[3];             /* K_x on [dx_zmp, dx_com, dx_com'] */
    double ky[3];             /* K_y */
    int com_modification;     /* 1 on, 0 off */
    int zmp_feet;             /* measured ZMP: 0 the zmp inputs, 1 the feet at the plan */
    double dcom_max_m;        /* |dx|, |dy| bound [m] */
    /* squat */
    double squat_depth_m;     /* [m] */
    double squat_period_s;    /* [s] */
    /* joint PD (tunable) */
    double kp_hip, kd_hip, kp_knee, kd_knee, kp_ankle, kd_ankle;
    double tau_max_hip, tau_max_knee, tau_max_ankle; /* [N*m] */
    double tau_max_backdrive;                        /* [N*m], 0 = off */
    /* static feedforward (zmp_com_ff.[ch]); ff_gain tunable, 0 = off */
    double ff_gain;
    double ff_total_mass_kg;  /* mass the feet carry [kg] */
    double ff_thigh_kg, ff_shank_kg, ff_ankle_kg, ff_foot_kg; /* per leg [kg] */
    double ff_thigh_com, ff_shank_com;                        /* COM / link length */
    double ff_foot_com_x_m, ff_foot_com_z_m;                  /* foot COM from the ankle [m] */
    double ff_cop_x_min_m, ff_cop_x_max_m, ff_cop_half_width_m; /* single-support COP clamp */
} ZcParams;

/* Start values of the parameters (= the model description start values). */
void zc_default_params(ZcParams *p);

/* NULL if the parameters are usable, else a static message naming the bad parameter. */
const char *zc_check_params(const ZcParams *p);

/* Duration in control samples, rounded to nearest (controller/zmp_com.py n_samples). */
long long zc_n_samples(double duration_s);

#endif /* ZMP_COM_PARAMS_H */
