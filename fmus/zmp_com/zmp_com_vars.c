/*
 * zmp_com FMU: the model interface of the shared FMI layers (fmus/common/fmu_model.h):
 * identity, instance data (= the FMU state: plain data, so FMU state get/set is a copy;
 * about 60 kB with the preview gains and the reference ring), variable table and the
 * callbacks into the core (zmp_com_core.[ch]).
 *
 * The tables must agree with modelDescription.xml (FMI 2.0) and modelDescription_fmi3.xml
 * (FMI 3.0), which fmus/zmp_com/gen_model_descriptions.py writes from the variable lists of
 * controller/zmp_com.py; tests/controller/test_zmp_com.py checks both against each other
 * and reads every start value back through the FMU.
 *
 * Value references (Float64 the same in FMI 2 and FMI 3): inputs q 0-11, qd 12-23,
 * tau_meas 24-35, zmp_x 36, zmp_y 37, foot_force 38-39, foot_cop 40-43; outputs from 100
 * in zmp_com.py OUTPUTS order; Real parameters 200-250.  Integers: FMI 2 mode 0, n_joints
 * 1, n_steps 2, first_swing 3, com_modification 4, zmp_feet 5; FMI 3 the same + 60 (unique
 * across types), time 1000.
 */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "fmu_model.h"
#include "zmp_com_core.h"

/* Must equal the guid attribute in modelDescription.xml (fmus/tools/pack_fmu.py checks). */
#define MODEL_GUID "{b284885b-0f6d-414c-b10e-4068e57016c8}"
/* Must equal instantiationToken in modelDescription_fmi3.xml (fmus/tools/pack_fmu.py
 * checks).  Deliberately not the FMI 2 guid: the two model descriptions differ. */
#define MODEL_TOKEN "{a3c86ae0-7594-4811-92b3-f7edca76527d}"

/* FMU-state tags: "ZMC2" of the FMI 2 build, "ZMC3" of the FMI 3 build. */
#define STATE_MAGIC2 0x5A4D4332u
#define STATE_MAGIC3 0x5A4D4333u

#define VR3_INT_OFFSET 60u /* FMI 3 value reference of an integer = FMI 2 one + 60 */
#define VR3_TIME 1000u

typedef struct {
    ZcParams p;
    ZcInputs in;
    ZcOutputs out;
    ZcState s;
    int n_joints;
} ModelData;

#define VAR(vr, field, kind) {vr, vr, offsetof(ModelData, field), kind}
#define VAR2(vr, f, kind) VAR((vr), f[0], kind), VAR((vr) + 1, f[1], kind)
#define VAR12(vr, f, kind)                                                                    \
    VAR((vr), f[0], kind), VAR((vr) + 1, f[1], kind), VAR((vr) + 2, f[2], kind),              \
        VAR((vr) + 3, f[3], kind), VAR((vr) + 4, f[4], kind), VAR((vr) + 5, f[5], kind),      \
        VAR((vr) + 6, f[6], kind), VAR((vr) + 7, f[7], kind), VAR((vr) + 8, f[8], kind),      \
        VAR((vr) + 9, f[9], kind), VAR((vr) + 10, f[10], kind), VAR((vr) + 11, f[11], kind)

static const FmuVarDef FLOAT_VARS[] = {
    VAR12(0, in.q, K_INPUT),
    VAR12(12, in.qd, K_INPUT),
    VAR12(24, in.tau_meas, K_INPUT),
    VAR(36, in.zmp_x, K_INPUT),
    VAR(37, in.zmp_y, K_INPUT),
    VAR(38, in.foot_force[0], K_INPUT),
    VAR(39, in.foot_force[1], K_INPUT),
    VAR(40, in.foot_cop[0], K_INPUT),
    VAR(41, in.foot_cop[1], K_INPUT),
    VAR(42, in.foot_cop[2], K_INPUT),
    VAR(43, in.foot_cop[3], K_INPUT),
    VAR12(100, out.tau_cmd, K_OUTPUT),
    VAR12(112, out.q_ref, K_OUTPUT),
    VAR12(124, out.qd_ref, K_OUTPUT),
    VAR(136, out.zmp_ref_x, K_OUTPUT),
    VAR(137, out.zmp_ref_y, K_OUTPUT),
    VAR(138, out.zmp_plan_x, K_OUTPUT),
    VAR(139, out.zmp_plan_y, K_OUTPUT),
    VAR(140, out.com_ref_x, K_OUTPUT),
    VAR(141, out.com_ref_y, K_OUTPUT),
    VAR(142, out.com_cmd_x, K_OUTPUT),
    VAR(143, out.com_cmd_y, K_OUTPUT),
    VAR(144, out.dcom_x, K_OUTPUT),
    VAR(145, out.dcom_y, K_OUTPUT),
    VAR(146, out.support, K_OUTPUT),
    VAR(147, out.step_count, K_OUTPUT),
    VAR(148, out.gait_state, K_OUTPUT),
    VAR(149, out.pelvis_z, K_OUTPUT),
    VAR2(150, out.ankle_x, K_OUTPUT),
    VAR2(152, out.ankle_y, K_OUTPUT),
    VAR2(154, out.ankle_z, K_OUTPUT),
    VAR(156, out.ik_clamped, K_OUTPUT),
    VAR(157, out.phase, K_OUTPUT),
    VAR(200, p.step_length_m, K_PARAM_FIXED),
    VAR(201, p.hip_half_width_m, K_PARAM_FIXED),
    VAR(202, p.t_single_s, K_PARAM_FIXED),
    VAR(203, p.t_double_s, K_PARAM_FIXED),
    VAR(204, p.t_transfer_s, K_PARAM_FIXED),
    VAR(205, p.step_height_m, K_PARAM_FIXED),
    VAR(206, p.sole_offset_x_m, K_PARAM_FIXED),
    VAR(207, p.com_offset_x_m, K_PARAM_TUNABLE),
    VAR(208, p.com_offset_y_m, K_PARAM_TUNABLE),
    VAR(209, p.pelvis_height_m, K_PARAM_FIXED),
    VAR(210, p.pelvis_offset_x_m, K_PARAM_FIXED),
    VAR(211, p.thigh_length_m, K_PARAM_FIXED),
    VAR(212, p.shank_length_m, K_PARAM_FIXED),
    VAR(213, p.ankle_height_m, K_PARAM_FIXED),
    VAR(214, p.z_com_m, K_PARAM_FIXED),
    VAR(215, p.preview_s, K_PARAM_FIXED),
    VAR(216, p.preview_qe, K_PARAM_FIXED),
    VAR(217, p.preview_r, K_PARAM_FIXED),
    VAR(218, p.kx[0], K_PARAM_TUNABLE),
    VAR(219, p.kx[1], K_PARAM_TUNABLE),
    VAR(220, p.kx[2], K_PARAM_TUNABLE),
    VAR(221, p.ky[0], K_PARAM_TUNABLE),
    VAR(222, p.ky[1], K_PARAM_TUNABLE),
    VAR(223, p.ky[2], K_PARAM_TUNABLE),
    VAR(224, p.dcom_max_m, K_PARAM_TUNABLE),
    VAR(225, p.squat_depth_m, K_PARAM_FIXED),
    VAR(226, p.squat_period_s, K_PARAM_FIXED),
    VAR(227, p.kp_hip, K_PARAM_TUNABLE),
    VAR(228, p.kd_hip, K_PARAM_TUNABLE),
    VAR(229, p.kp_knee, K_PARAM_TUNABLE),
    VAR(230, p.kd_knee, K_PARAM_TUNABLE),
    VAR(231, p.kp_ankle, K_PARAM_TUNABLE),
    VAR(232, p.kd_ankle, K_PARAM_TUNABLE),
    VAR(233, p.tau_max_hip, K_PARAM_TUNABLE),
    VAR(234, p.tau_max_knee, K_PARAM_TUNABLE),
    VAR(235, p.tau_max_ankle, K_PARAM_TUNABLE),
    VAR(236, p.tau_max_backdrive, K_PARAM_TUNABLE),
    VAR(237, p.leg_mass_fraction, K_PARAM_FIXED),
    VAR(238, p.ff_gain, K_PARAM_TUNABLE),
    VAR(239, p.ff_total_mass_kg, K_PARAM_FIXED),
    VAR(240, p.ff_thigh_kg, K_PARAM_FIXED),
    VAR(241, p.ff_shank_kg, K_PARAM_FIXED),
    VAR(242, p.ff_ankle_kg, K_PARAM_FIXED),
    VAR(243, p.ff_foot_kg, K_PARAM_FIXED),
    VAR(244, p.ff_thigh_com, K_PARAM_FIXED),
    VAR(245, p.ff_shank_com, K_PARAM_FIXED),
    VAR(246, p.ff_foot_com_x_m, K_PARAM_FIXED),
    VAR(247, p.ff_foot_com_z_m, K_PARAM_FIXED),
    VAR(248, p.ff_cop_x_min_m, K_PARAM_FIXED),
    VAR(249, p.ff_cop_x_max_m, K_PARAM_FIXED),
    VAR(250, p.ff_cop_half_width_m, K_PARAM_FIXED),
};
#undef VAR

#define IVAR(vr, field, kind) {vr, (vr) + VR3_INT_OFFSET, offsetof(ModelData, field), kind}
static const FmuVarDef INT_VARS[] = {
    IVAR(0u, in.mode, K_INPUT),
    IVAR(1u, n_joints, K_PARAM_FIXED),
    IVAR(2u, p.n_steps, K_PARAM_FIXED),
    IVAR(3u, p.first_swing, K_PARAM_FIXED),
    IVAR(4u, p.com_modification, K_PARAM_TUNABLE),
    IVAR(5u, p.zmp_feet, K_PARAM_TUNABLE),
};
#undef IVAR

static void set_defaults(void *data)
{
    ModelData *m = (ModelData *)data;
    memset(m, 0, sizeof *m); /* gains_valid = 0: computed at the first reset */
    zc_default_params(&m->p);
    m->in.mode = ZC_MODE_WALK; /* start value of `mode` in the model descriptions */
    m->n_joints = ZC_N_JOINTS;
}

static const char *check_params(const void *data)
{
    return zc_check_params(&((const ModelData *)data)->p);
}

static void reset_state(void *data)
{
    ModelData *m = (ModelData *)data;
    zc_reset_state(&m->p, &m->s);
}

static const char *evaluate(void *data, double t)
{
    static const char *const names[] = {"stand", "walk", "squat"};
    ModelData *m = (ModelData *)data;
    const int before = m->s.started ? m->s.state : -1;
    zc_evaluate(&m->p, &m->s, t, &m->in, &m->out);
    if (before == -1 || m->s.state == before) return NULL;
    return names[m->s.state];
}

static void update_init_outputs(void *data, double start_time)
{
    ModelData *m = (ModelData *)data;
    ZcState tmp; /* evaluated without committing the sample clock or the state machine */
    if (zc_check_params(&m->p) != NULL) return; /* reported at exit of initialisation */
    zc_ensure_gains(&m->p, &m->s);              /* a cache: no state is committed */
    tmp = m->s;
    zc_reset_state(&m->p, &tmp);
    zc_evaluate(&m->p, &tmp, start_time, &m->in, &m->out);
}

static const char *int_value_problem(const FmuVarDef *v, int value, char *buf, size_t size)
{
    const size_t field = v->offset;
    if (field == offsetof(ModelData, in.mode) && (value < 0 || value > 2)) {
        snprintf(buf, size, "mode = %d is invalid (0 = stand, 1 = walk, 2 = squat)", value);
        return buf;
    }
    if (field == offsetof(ModelData, n_joints) && value != ZC_N_JOINTS) {
        snprintf(buf, size, "n_joints = %d is not supported (this controller drives %d joints)",
                 value, ZC_N_JOINTS);
        return buf;
    }
    if (field == offsetof(ModelData, p.first_swing) && value != 0 && value != 1) {
        snprintf(buf, size, "first_swing = %d is invalid (0 = left, 1 = right)", value);
        return buf;
    }
    if (field == offsetof(ModelData, p.com_modification) && value != 0 && value != 1) {
        snprintf(buf, size, "com_modification = %d is invalid (0 = off, 1 = on)", value);
        return buf;
    }
    if (field == offsetof(ModelData, p.zmp_feet) && value != 0 && value != 1) {
        snprintf(buf, size, "zmp_feet = %d is invalid (0 = zmp inputs, 1 = the feet)", value);
        return buf;
    }
    /* n_steps is range-checked with the other parameters at exit of initialisation */
    return NULL;
}

const FmuModel FMU_MODEL = {
    "zmp_com",
    MODEL_GUID,
    MODEL_TOKEN,
    STATE_MAGIC2,
    STATE_MAGIC3,
    sizeof(ModelData),
    offsetof(ModelData, p),
    sizeof(ZcParams),
    FLOAT_VARS,
    sizeof(FLOAT_VARS) / sizeof(FLOAT_VARS[0]),
    INT_VARS,
    sizeof(INT_VARS) / sizeof(INT_VARS[0]),
    VR3_TIME,
    set_defaults,
    check_params,
    reset_state,
    evaluate,
    update_init_outputs,
    int_value_problem,
};
