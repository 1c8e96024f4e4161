/*
 * odom FMU: the model interface of the shared FMI layers (fmus/common/fmu_model.h):
 * identity, instance data (= the FMU state: plain data), variable table and the callbacks
 * into the core (odom_core.[ch]).
 *
 * The value references must agree with fmus/odom/variables.py, which generates both model
 * descriptions; tests/controller/test_odom_fmu.py reads every start value back through the
 * FMI 2 and FMI 3 builds.
 */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "fmu_model.h"
#include "odom_core.h"

/* Must equal guid / instantiationToken in the model descriptions (pack_fmu.py checks). */
#define MODEL_GUID "{6f0b7f5e-2a8c-4d39-9a51-0d7c3e1b9a21}"
#define MODEL_TOKEN "{b3c1e8d2-7f45-4e0a-8c6b-5a9d2f1e4c73}"

/* FMU-state tags: "ODM2" (FMI 2 build), "ODM3" (FMI 3 build). */
#define STATE_MAGIC2 0x4F444D32u
#define STATE_MAGIC3 0x4F444D33u
#define VR3_TIME 1000u

typedef struct {
    OdmParams p;
    OdmInputs in;
    OdmOutputs out;
    OdmState s;
    int n_joints;
} ModelData;

#define VAR(vr, field, kind) {vr, vr, offsetof(ModelData, field), kind}

static const FmuVarDef FLOAT_VARS[] = {
    VAR(0, in.q[0], K_INPUT), VAR(1, in.q[1], K_INPUT),
    VAR(2, in.q[2], K_INPUT), VAR(3, in.q[3], K_INPUT),
    VAR(4, in.qd[0], K_INPUT), VAR(5, in.qd[1], K_INPUT),
    VAR(6, in.qd[2], K_INPUT), VAR(7, in.qd[3], K_INPUT),
    VAR(8, in.tau_meas[0], K_INPUT), VAR(9, in.tau_meas[1], K_INPUT),
    VAR(10, in.tau_meas[2], K_INPUT), VAR(11, in.tau_meas[3], K_INPUT),
    VAR(12, in.foot_x[0], K_INPUT), VAR(13, in.foot_x[1], K_INPUT),
    VAR(14, in.crutch_x, K_INPUT), VAR(15, in.cop_x, K_INPUT),
    VAR(20, out.tau_cmd[0], K_OUTPUT), VAR(21, out.tau_cmd[1], K_OUTPUT),
    VAR(22, out.tau_cmd[2], K_OUTPUT), VAR(23, out.tau_cmd[3], K_OUTPUT),
    VAR(24, out.q_ref[0], K_OUTPUT), VAR(25, out.q_ref[1], K_OUTPUT),
    VAR(26, out.q_ref[2], K_OUTPUT), VAR(27, out.q_ref[3], K_OUTPUT),
    VAR(28, out.qd_ref[0], K_OUTPUT), VAR(29, out.qd_ref[1], K_OUTPUT),
    VAR(30, out.qd_ref[2], K_OUTPUT), VAR(31, out.qd_ref[3], K_OUTPUT),
    VAR(32, out.phase, K_OUTPUT), VAR(33, out.support, K_OUTPUT),
    VAR(34, out.cop_fraction, K_OUTPUT), VAR(35, out.cop_error_m, K_OUTPUT),
    VAR(36, out.phi_target[0], K_OUTPUT), VAR(37, out.phi_target[1], K_OUTPUT),
    VAR(38, out.phi[0], K_OUTPUT), VAR(39, out.phi[1], K_OUTPUT),
    VAR(40, out.odom_saturated, K_OUTPUT), VAR(41, out.cop_outside, K_OUTPUT),
    /* parameters: the order of variables.py P (value references 100 + index) */
    VAR(100, p.step_period_s, K_PARAM_FIXED),
    VAR(101, p.swing_start, K_PARAM_FIXED),
    VAR(102, p.knee_flex_end, K_PARAM_FIXED),
    VAR(103, p.swing_end, K_PARAM_FIXED),
    VAR(104, p.swing_hip_peak_rad, K_PARAM_FIXED),
    VAR(105, p.swing_knee_peak_rad, K_PARAM_FIXED),
    VAR(106, p.swing_end_hip_rad, K_PARAM_FIXED),
    VAR(107, p.swing_end_knee_rad, K_PARAM_FIXED),
    VAR(108, p.rear_hip_rad, K_PARAM_FIXED),
    VAR(109, p.ramp_s, K_PARAM_FIXED),
    VAR(110, p.odom_period_s, K_PARAM_FIXED),
    VAR(111, p.k1, K_PARAM_TUNABLE),
    VAR(112, p.k2, K_PARAM_TUNABLE),
    VAR(113, p.slsp_area_low, K_PARAM_TUNABLE),
    VAR(114, p.slsp_area_high, K_PARAM_TUNABLE),
    VAR(115, p.dlsp_area_low, K_PARAM_TUNABLE),
    VAR(116, p.dlsp_area_high, K_PARAM_TUNABLE),
    VAR(117, p.p_kgm, K_PARAM_TUNABLE),
    VAR(118, p.r_kgm, K_PARAM_TUNABLE),
    VAR(119, p.q_kg, K_PARAM_TUNABLE),
    VAR(120, p.phi_max_rad, K_PARAM_TUNABLE),
    VAR(121, p.phi_rate_radps, K_PARAM_TUNABLE),
    VAR(122, p.kp_hip, K_PARAM_TUNABLE),
    VAR(123, p.kd_hip, K_PARAM_TUNABLE),
    VAR(124, p.kp_knee, K_PARAM_TUNABLE),
    VAR(125, p.kd_knee, K_PARAM_TUNABLE),
    VAR(126, p.tau_max_hip, K_PARAM_TUNABLE),
    VAR(127, p.tau_max_knee, K_PARAM_TUNABLE),
};
#undef VAR

static const FmuVarDef INT_VARS[] = {
    {0, 16, offsetof(ModelData, in.mode), K_INPUT},
    {1, 200, offsetof(ModelData, n_joints), K_PARAM_FIXED},
    {2, 201, offsetof(ModelData, p.first_swing), K_PARAM_FIXED},
    {3, 202, offsetof(ModelData, p.odom_enable), K_PARAM_TUNABLE},
};

static void set_defaults(void *data)
{
    ModelData *m = (ModelData *)data;
    memset(m, 0, sizeof *m);
    odm_default_params(&m->p);
    odm_reset_state(&m->s);
    m->in.mode = ODM_MODE_WALK; /* start values of the model descriptions */
    m->in.crutch_x = 0.3;
    m->n_joints = ODM_N_JOINTS;
}

static const char *check_params(const void *data)
{
    return odm_check_params(&((const ModelData *)data)->p);
}

static void reset_state(void *data) { odm_reset_state(&((ModelData *)data)->s); }

static const char *evaluate(void *data, double t)
{
    ModelData *m = (ModelData *)data;
    const int was_walking = m->s.walking;
    odm_evaluate(&m->p, &m->s, t, &m->in, &m->out);
    if (m->s.walking == was_walking) return NULL;
    return m->s.walking ? "walk (gait clock and ramp restart)" : "stand";
}

static void update_init_outputs(void *data, double start_time)
{
    ModelData *m = (ModelData *)data;
    OdmState tmp; /* evaluated without committing any state */
    odm_reset_state(&tmp);
    odm_evaluate(&m->p, &tmp, start_time, &m->in, &m->out);
}

static const char *int_value_problem(const FmuVarDef *v, int value, char *buf, size_t size)
{
    const size_t field = v->offset;
    if (field == offsetof(ModelData, in.mode) && value != ODM_MODE_STAND &&
        value != ODM_MODE_WALK) {
        snprintf(buf, size, "mode = %d is invalid (0 = stand, 1 = walk)", value);
        return buf;
    }
    if (field == offsetof(ModelData, n_joints) && value != ODM_N_JOINTS) {
        snprintf(buf, size, "n_joints = %d is not supported (this controller drives %d joints)",
                 value, ODM_N_JOINTS);
        return buf;
    }
    if ((field == offsetof(ModelData, p.first_swing) ||
         field == offsetof(ModelData, p.odom_enable)) &&
        value != 0 && value != 1) {
        snprintf(buf, size, "value %d is invalid (0 or 1)", value);
        return buf;
    }
    return NULL;
}

const FmuModel FMU_MODEL = {
    "odom",
    MODEL_GUID,
    MODEL_TOKEN,
    STATE_MAGIC2,
    STATE_MAGIC3,
    sizeof(ModelData),
    offsetof(ModelData, p),
    sizeof(OdmParams),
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
