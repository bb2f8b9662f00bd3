/* SPDX-License-Identifier: MIT */
/* Private helpers shared by kerb's source files. Not installed. */
#ifndef KERB_INTERNAL_H
#define KERB_INTERNAL_H

/* kerb is built without contraction so that every build gives the same
 * bits. Given FMA (-mfma, -march=native), GCC 12's vectorizers still fuse
 * pairs such as a*b - c*d, a*c + b*d into one fmaddsub, whatever
 * -ffp-contract says: that changed the replay's checksum, and made the
 * batch step differ from the single-car step. Without FMA they have nothing
 * to fuse with, so only builds that enable it go without them. The lane
 * files keep them: they are built for FMA in every build (x86-64-v3 and
 * v4), test_batch holds them to the scalar code's bits there, and their
 * loops over lanes rely on the vectorizers. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__FMA__) && !defined(KERB_LANES_FILE)
#pragma GCC optimize("no-tree-slp-vectorize", "no-tree-loop-vectorize")
#endif

#include <math.h>

#include "kerb/kerb.h"
#include "kerb_math.h"

#define KERB_PI 3.14159265358979323846
#define KERB_RPM_PER_RAD_S (60.0 / (2.0 * KERB_PI))
#define KERB_MODEL_MAGIC 0x6b65726du /* "kerm" */
#define KERB_CAR_MAGIC 0x6b657263u   /* "kerc" */

/* Speed below which slip ratios and slip angles use this floor for |v_long|,
 * so they stay finite at standstill (m/s). The implicit tyre solve makes the
 * result insensitive to its exact value. */
#define KERB_SLIP_SPEED_FLOOR 2.0

static inline double kerb_clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
static inline double kerb_min(double a, double b) { return a < b ? a : b; }
static inline double kerb_max(double a, double b) { return a > b ? a : b; }
static inline double kerb_sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
static inline int kerb_is_finite(double x) { return isfinite(x) != 0; }

/* kerb_gearbox_ratio(), inline: the lanes (built for a wider instruction
 * set) must not call out to it. */
static inline double kerb_gear_ratio(const kerb_gearbox_def *g, int gear) {
    if (gear == KERB_GEAR_REVERSE) return -g->reverse_ratio;
    if (gear >= 1 && gear <= g->gear_count) return g->gear_ratios[gear - 1];
    return 0.0;
}

static inline kerb_vec2 kerb_v2(double x, double y) {
    kerb_vec2 v;
    v.x = x;
    v.y = y;
    return v;
}
static inline kerb_vec2 kerb_v2_add(kerb_vec2 a, kerb_vec2 b) { return kerb_v2(a.x + b.x, a.y + b.y); }
static inline kerb_vec2 kerb_v2_scale(kerb_vec2 a, double s) { return kerb_v2(a.x * s, a.y * s); }
static inline double kerb_v2_length(kerb_vec2 a) { return sqrt(a.x * a.x + a.y * a.y); }
/* Rotates a by angle (rad) counter-clockwise. */
static inline kerb_vec2 kerb_v2_rotate(kerb_vec2 a, double c, double s) {
    return kerb_v2(c * a.x - s * a.y, s * a.x + c * a.y);
}
/* Rotates a by -angle, i.e. expresses a world vector in a frame at angle. */
static inline kerb_vec2 kerb_v2_unrotate(kerb_vec2 a, double c, double s) {
    return kerb_v2(c * a.x + s * a.y, -s * a.x + c * a.y);
}

/* Normalised slip curve shape for the simple tyre: 0 at 0, 1 at the peak
 * (x = 1), falling smoothly toward slide_ratio in a full slide. */
double kerb_tyre_simple_shape(double x, double slide_ratio);

/* Peak of a Pacejka curve: slip at which sin(C atan(Bx - E(Bx - atan Bx))) is
 * largest, searched over (0, x_max]. */
double kerb_tyre_pacejka_peak_slip(const kerb_pacejka_coefficients *p, double x_max);

/* Peak slip ratio and slip angle (rad) of a tyre's pure curves. */
void kerb_tyre_peaks(const kerb_tyre_def *tyre, double *ratio, double *angle);

/* Friction coefficient after load sensitivity, for a load (N). */
double kerb_tyre_effective_friction(const kerb_tyre_def *tyre, double load, double scale);

/* The tyre's combined force for normalised slips, used by the step. peak_ratio
 * and peak_angle come from the model. */
kerb_vec2 kerb_tyre_force_combined_peaks(const kerb_tyre_def *tyre, double slip_ratio, double slip_angle, double load,
                                         double friction_scale, double peak_ratio, double peak_angle);

/* The same with the slip angle given as its tangent (v_lat / |v_long|) and
 * the peak angle's tangent: the form the step uses, free of atan/tan pairs. */
kerb_vec2 kerb_tyre_force_combined_tan(const kerb_tyre_def *tyre, double slip_ratio, double tan_slip_angle, double load,
                                       double friction_scale, double peak_ratio, double tan_peak_angle);

/* 1 / the Pacejka curves' values at their peaks, along [0] and across [1]
 * (1 for the simple curve): the factor that makes the peak exactly mu*N. */
void kerb_tyre_peak_scales(const kerb_tyre_def *tyre, double peak_ratio, double peak_angle, double scale[2]);

/* The step's form of the combined curve: for normalised slips sx, sy (1 at
 * each direction's peak) the force per unit normalised slip, as a share of
 * mu*N: F_long = mu*N * gx * sx, F_lat = -mu*N * gy * sy. Both 0 at zero
 * slip. scale from kerb_tyre_peak_scales(); peak_angle in rad. */
void kerb_tyre_secant(const kerb_tyre_def *tyre, double sx, double sy, double peak_ratio, double peak_angle,
                      const double scale[2], double *gx, double *gy);

/* Integrates the rigid body over h with semi-implicit Euler (body.c). */
void kerb_body_integrate(kerb_body_state *body, double mass, double yaw_inertia, kerb_vec2 force, double torque,
                         double h);

/* Brakes (brakes.c): torque on each wheel from pedal and handbrake (N*m). */
void kerb_brakes_wheel_torques(const kerb_brakes_def *brakes, double pedal, double handbrake,
                               double torque[KERB_WHEEL_COUNT]);

/* Assists (assists.c). ABS and traction control share one idea: limit a
 * wheel's brake or drive torque to what its tyre can pass on at its peak
 * (grip torque), plus what the wheel's own spin change takes while the car
 * accelerates at `accel` (m/s^2). The factor blends by strength 0..1. */
double kerb_assist_grip_torque(double peak_force, double radius, double inertia, double accel, int past_peak);
double kerb_assist_torque_factor(double strength, double torque, double grip_torque);
double kerb_assist_stability_torque(const kerb_car_model *model, double strength, double v_long, double yaw_rate,
                                    double steer_angle, double friction, double h);

/* Driveline (driveline.c). */
typedef struct kerb_engine_coupling {
    double rpm;               /* engine speed after this step (rpm) */
    double engine_torque;     /* net engine torque (N*m) */
    double axle_torque;       /* total torque at the driven wheels (N*m), signed */
    double clutch_slip;       /* 1 slipping, 0 locked */
    double reflected_inertia; /* engine inertia seen at the driven wheels (kg*m^2), 0 if slipping */
} kerb_engine_coupling;

void kerb_driveline_engine(const kerb_car_model *model, int gear, int engaged, double driven_spin, double throttle,
                           double engine_rpm, double h, kerb_engine_coupling *out);

typedef struct kerb_wheel_solve_in {
    const kerb_tyre_def *tyre;
    double peak_ratio, peak_angle, tan_peak_angle; /* from the model (angle in rad) */
    double inv_peak_ratio, inv_tan_peak_angle;
    const double *peak_scale;    /* the model's tyre_peak_scale of the wheel's axle */
    double mu_n;                 /* friction after load sensitivity and surface, times load (N) */
    int telemetry;               /* also compute the slip angle in radians */
    double spin;                 /* rad/s at the start of the step */
    double inertia;              /* the wheel's own (kg*m^2) */
    double drive_weight;         /* share of the engine's speed this wheel makes: share of its axle / 2 */
    double drive_torque;         /* N*m */
    double brake_torque;         /* N*m, >= 0 */
    double v_long0, v_lat0;      /* contact-patch velocity in wheel axes now (m/s): the slip the tyre has */
    double v_long, v_lat;        /* the same at the end of the step before the tyre forces act (m/s) */
    double load;                 /* N */
    kerb_vec2 offset;            /* contact patch from the centre of mass, car axes (m) */
    double cos_steer, sin_steer; /* the wheel's direction in car axes */
} kerb_wheel_solve_in;

/* The fields of a wheel's solve input that come from its axle in the model. */
static inline void kerb_wheel_solve_in_model(kerb_wheel_solve_in *wn, const kerb_car_model *m, int axle) {
    const kerb_tyre_def *tyre = axle == 0 ? &m->def.front_tyre : &m->def.rear_tyre;
    wn->tyre = tyre;
    wn->peak_ratio = m->peak_slip_ratio[axle];
    wn->peak_angle = m->peak_slip_angle[axle];
    wn->tan_peak_angle = m->tan_peak_slip_angle[axle];
    wn->inv_peak_ratio = m->inv_peak_slip_ratio[axle];
    wn->inv_tan_peak_angle = m->inv_tan_peak_slip_angle[axle];
    wn->peak_scale = m->tyre_peak_scale[axle];
    wn->inertia = tyre->wheel_inertia;
    wn->drive_weight = 0.5 * m->axle_drive_share[axle];
}

typedef struct kerb_wheel_solve_out {
    double spin, force_long, force_lat, slip_ratio, slip_angle;
    int held;
} kerb_wheel_solve_out;

typedef struct kerb_wheels_params {
    double mass, yaw_inertia; /* the body (kg, kg*m^2) */
    double h;                 /* step (s) */
    int axle_locked[2];       /* front, rear: both wheels share one spin */
    int axle_lockable[2];     /* front, rear: the differential can lock (locked or limited-slip, driven) */
    double engine_inertia;    /* engine inertia seen at the wheels, I * ratio^2 (kg*m^2); 0 if the clutch is open */
} kerb_wheels_params;

/* All four wheels' spin and tyre forces over one step, solved together and
 * implicitly (see driveline.c). transfer[a] is the torque a locked axle's
 * differential moves to its left wheel (N*m), 0 otherwise. */
void kerb_wheels_solve(const kerb_wheel_solve_in in[KERB_WHEEL_COUNT], const kerb_wheels_params *par,
                       kerb_wheel_solve_out out[KERB_WHEEL_COUNT], double transfer[2]);

/* The widest lanes of the batch step (batch.c): a chunk of cars. */
#define KERB_LANES_MAX 8

/* The wheel solve's inputs that change every sub-step, for the cars of a
 * chunk that set up in SIMD lanes (car_lanes.c): a row of lanes per field,
 * so that the set-up stores and the lane solve loads whole vectors. A
 * sub-step whose lanes_in points here keeps these fields here instead of
 * in its wi, until kerb_substep_take_inputs() moves them there. */
typedef struct kerb_lanes_inputs {
    double mu_n[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double spin[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double drive_torque[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double brake_torque[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double v_long0[KERB_WHEEL_COUNT][KERB_LANES_MAX], v_lat0[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double v_long[KERB_WHEEL_COUNT][KERB_LANES_MAX], v_lat[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double load[KERB_WHEEL_COUNT][KERB_LANES_MAX];
    double cos_steer[KERB_WHEEL_COUNT][KERB_LANES_MAX], sin_steer[KERB_WHEEL_COUNT][KERB_LANES_MAX];
} kerb_lanes_inputs;

/* One sub-step of a car, in three phases so that many cars can share the
 * middle one (batch.c): kerb_substep_begin() runs the model up to the wheel
 * solve (steering, resistance, loads, gearbox, engine, assists, brakes) and
 * fills st; the caller then solves st->wi / st->par into st->wo and
 * st->transfer (kerb_wheels_solve, or several cars at once) and settles
 * the limited-slip differential, solving again if it slips or holds after
 * all (kerb_substep_settle_differential, or several cars at once); and
 * kerb_substep_end() stores the wheels' states and writes the forces for
 * the body. */
typedef struct kerb_substep {
    double h;                                                    /* the sub-step (s) */
    int telemetry;                                               /* fill the telemetry fields */
    double heading_c, heading_s;                                 /* cos and sin of the heading at the start */
    kerb_vec2 v_local;                                           /* velocity in car axes at the start (m/s) */
    kerb_vec2 res_local;                                         /* drag and rolling resistance, car axes (N) */
    double steer[KERB_WHEEL_COUNT];                              /* each wheel's steer angle (rad) */
    double wheel_c[KERB_WHEEL_COUNT], wheel_s[KERB_WHEEL_COUNT]; /* its cos and sin */
    double load[KERB_WHEEL_COUNT];                               /* N */
    double friction_avg, surface_grip_avg;                       /* for the stability assist */
    kerb_wheel_solve_in wi[KERB_WHEEL_COUNT];
    const kerb_car_model *wi_model; /* the model whose constants wi holds (the batch keeps them) */
    kerb_lanes_inputs *lanes_in;    /* NULL, or where wi's per-sub-step fields are, in lane `lane` */
    int lane;
    kerb_wheels_params par;
    kerb_wheel_solve_out wo[KERB_WHEEL_COUNT];
    double transfer[2];
    int lsd;               /* the differential is limited-slip */
    double lsd_limit[2];   /* its torque limit per axle (N*m) */
    int slip_dir[2];       /* each limited-slip axle: held (0), slipping with the right
                                              wheel faster (+1) or the left (-1) */
    int lsd_axle[2];       /* a limited-slip axle that can lock (driven) */
    int lsd_held_tried[2]; /* held was tried this sub-step */
    int lsd_solves_left;   /* solves its checks may still ask for: a guard, as each
                                              axle changes state twice at most */
} kerb_substep;

void kerb_substep_begin(kerb_car *car, const kerb_car_input *raw, const kerb_surface_contact *surf, double h,
                        int telemetry, kerb_substep *st);
/* A per-sub-step field of a wheel's solve input, wherever it is (wi, or
 * the lanes' rows), as an lvalue. */
#define KERB_SUBSTEP_INPUT(st, field, wheel)                                                                           \
    (*((st)->lanes_in ? &(st)->lanes_in->field[wheel][(st)->lane] : &(st)->wi[wheel].field))
/* Moves the fields kept in the lanes' rows into st->wi (nothing if they
 * are there already), for code that reads wi whole. */
void kerb_substep_take_inputs(kerb_substep *st);
void kerb_substep_end(kerb_car *car, kerb_substep *st, kerb_car_forces *out);

/* Pieces of the sub-step that both kerb_substep_begin()/_end() and the
 * lanes (car_lanes.c) run, car by car:
 * - the input with every control clamped to its range;
 * - the gearbox's update (alone, or with the engine's coupling to the
 *   wheels);
 * - traction control's cut of the engine's torque (from each tyre's peak
 *   force left after cornering, and the driven ones' sum), and the engine's
 *   new state stored in the car;
 * - the solve's parameters in st (h, telemetry, the stability assist's
 *   friction) and the limited-slip differential's first trial;
 * - the wheels' and the differential's new states stored in the car. */
kerb_car_input kerb_input_clamped(const kerb_car_input *raw);
void kerb_car_update_gearbox(kerb_car *car, const kerb_car_input *in, double v_forward, double h);
void kerb_car_couple_engine(kerb_car *car, const kerb_car_input *in, double v_forward, double h,
                            kerb_engine_coupling *eng);
void kerb_car_engine_settle(kerb_car *car, kerb_engine_coupling *eng, const double peak[KERB_WHEEL_COUNT],
                            double driven_peak);
void kerb_substep_set_solve(const kerb_car *car, double h, int telemetry, const kerb_engine_coupling *eng,
                            kerb_substep *st);
/* After a solve, the limited-slip differentials' check: returns 1 if an
 * axle's clutch state did not fit the result and st is set up to solve
 * again with the state the result points to (a held axle past its limit
 * slips, even the way it slipped before; a slipping one whose wheels
 * crossed is held, unless holding was tried already this sub-step). kerb_substep_settle_differential() runs
 * the checks and the solves car by car: two more at most per axle. */
int kerb_substep_differential_retry(kerb_substep *st);
void kerb_substep_settle_differential(kerb_substep *st);
void kerb_substep_store_wheels(kerb_car *car, const kerb_substep *st);

/* The parts of kerb_car_step_on() that the batch step shares: the checks
 * of its arguments (KERB_OK or the error), the number of sub-steps dt
 * splits into, and whether the state a step left is valid. */
kerb_result kerb_car_step_check(const kerb_car *car, const kerb_car_input *input, const kerb_surface_contact *surfaces,
                                double dt);
int kerb_car_substeps(const kerb_car *car, double dt);
kerb_result kerb_car_step_outcome(const kerb_car *car);
/* The same for kerb_car_compute_forces(): its arguments, and whether the
 * forces and the state it left are valid. */
kerb_result kerb_car_forces_check(const kerb_car *car, const kerb_body_state *body, const kerb_car_input *input,
                                  const kerb_surface_contact *surfaces, double dt, const kerb_car_forces *out);
kerb_result kerb_car_forces_outcome(const kerb_car *car, const kerb_car_forces *f);

#endif
