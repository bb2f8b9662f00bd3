/* SPDX-License-Identifier: MIT */
/* kerb_substep_begin() and kerb_substep_end() of car.c for several cars of
 * one model at once, one car per SIMD lane, with the same sub-step;
 * lanes_avx512.c and lanes_avx2.c build it at KERB_LANES 8 and 4. The
 * arithmetic runs in lanes, operation for operation as car.c has it, so
 * each car's result is bit-identical to stepping it alone (test_batch);
 * the parts that branch on a car's own state (the gearbox, traction
 * control, the Ackermann split when the steering moved, the limited-slip
 * differential's first trial, the stability assist) call car.c's own
 * functions car by car. The differential's settling after the solve is
 * batch.c's. */
#include "kerb_batch.h"

/* Built only through lanes_avx512.c and lanes_avx2.c, which set KERB_LANES. */
#ifdef KERB_LANES

#include <float.h>
#include <stddef.h>

#include "kerb_internal.h"
#include "kerb_lanes.h"

#define CAR_FIELD(field) offsetof(kerb_car, field)
#define WHEEL_STATE(i, field)                                                                                          \
    (offsetof(kerb_car, wheels) + (size_t)(i) * sizeof(kerb_wheel_state) + offsetof(kerb_wheel_state, field))
#define SUBSTEP_FIELD(field) offsetof(kerb_substep, field)
#define WHEEL_IN(i, field)                                                                                             \
    (offsetof(kerb_substep, wi) + (size_t)(i) * sizeof(kerb_wheel_solve_in) + offsetof(kerb_wheel_solve_in, field))
#define WHEEL_OUT(i, field)                                                                                            \
    (offsetof(kerb_substep, wo) + (size_t)(i) * sizeof(kerb_wheel_solve_out) + offsetof(kerb_wheel_solve_out, field))

/* As kerb_clamp: x < lo ? lo : (x > hi ? hi : x). */
KERB_LANES_INLINE vd clamp(vd x, vd lo, vd hi) { return kerb_vsel(x < lo, lo, kerb_vsel(x > hi, hi, x)); }

KERB_LANES_INLINE vd gather(const void *const base[KERB_LANES], size_t offset) { return kerb_vgather(base, offset); }
/* A row of kerb_lanes_inputs, whole. */
KERB_LANES_INLINE void store_row(double row[KERB_LANES_MAX], vd v) { __builtin_memcpy(row, &v, sizeof v); }
KERB_LANES_INLINE void scatter(void *const base[KERB_LANES], int count, size_t offset, vd v) {
    for (int l = 0; l < count; ++l) *(double *)(void *)((char *)base[l] + offset) = v[l];
}
/* A surface factor per lane (every lane has surfaces: asphalt's where
 * the caller gave none). */
KERB_LANES_INLINE vd surface(const kerb_surface_contact *const surf[KERB_LANES], int rolling, int wheel) {
    return gather((const void *const *)surf, rolling ? offsetof(kerb_surface_contact, rolling[wheel])
                                                     : offsetof(kerb_surface_contact, grip[wheel]));
}

/* kerb_steering_ackermann() in lanes (with kerb_tan and kerb_atan2 as
 * they are). Returns the lanes it leaves to the scalar function: those
 * whose turn centre is out at infinity, which kerb_atan2 hands to libm. */
KERB_LANES_INLINE unsigned ackermann(const kerb_steering_def *steering, double wheelbase, double track, vd angle,
                                     vd *left, vd *right) {
    *left = *right = angle;
    if (!(steering->ackermann > 0.0)) return 0;
    const vd zero = kerb_vsplat(0.0);
    const vd magnitude = kerb_vabs(angle);
    vd s, c;
    kerb_vsincos(magnitude, &s, &c);
    const vd radius = wheelbase / (s / c);
    /* kerb_atan2(wheelbase, x) with wheelbase > 0: nearer the y axis it is
     * pi/2 - atan(x / wheelbase); else atan(wheelbase / x), plus pi for
     * x < 0. */
    const vd x = radius - 0.5 * track;
    const vm near_y = wheelbase > kerb_vabs(x);
    const vd q = kerb_vatan(kerb_vsel(near_y, x / wheelbase, wheelbase / x));
    const vd beyond = kerb_vsel(x > zero, q, (q + 2.0 * KERB_PIO2_LO) + 2.0 * KERB_PIO2_HI);
    const vd inner = kerb_vmin(kerb_vsel(near_y, KERB_PIO2_HI - (q - KERB_PIO2_LO), beyond), kerb_vsplat(1.5));
    const vd outer = kerb_vatan(wheelbase / (radius + 0.5 * track));
    const double a = steering->ackermann;
    const vd in = (1.0 - a) * magnitude + a * inner;
    const vd out = (1.0 - a) * magnitude + a * outer;
    const vm turning = angle != zero, leftward = angle > zero;
    *left = kerb_vsel(turning, kerb_vsel(leftward, in, -out), angle);
    *right = kerb_vsel(turning, kerb_vsel(leftward, out, -in), angle);
    return kerb_vbits(turning & ~(kerb_vabs(x) <= kerb_vsplat(DBL_MAX)));
}

/* What the lane parts of a sub-step's set-up pass on to each other. The
 * parts that call car.c's scalar functions run between them, outside the
 * vector code: a call from AVX code into code built for the baseline
 * would pay for the upper register halves on every instruction. */
typedef struct begin_state {
    vd c, s;                  /* heading */
    vd lx, ly, yaw;           /* velocity in car axes, yaw rate */
    vd previous, angle;       /* steering angle before and after */
    vd steer[2];              /* front wheels' angles */
    unsigned ackermann_alone; /* lanes whose Ackermann split is left to the scalar function */
    vd pedal, handbrake, steer_in;
    vd res_x, res_y, pred_x, pred_y;
    vd load[KERB_WHEEL_COUNT];
    vd peak[KERB_WHEEL_COUNT], friction_load[KERB_WHEEL_COUNT], driven_peak, all_peak;
    vd axle_torque, reflected; /* the engine's, after traction control */
} begin_state;

/* Clamped inputs, heading, local velocity, steering, resistance, loads. */
KERB_LANES_TARGETS
static void begin_motion(const kerb_car_model *m, kerb_car *const car[KERB_LANES], const kerb_car_input in[KERB_LANES],
                         const kerb_surface_contact *const surf[KERB_LANES], int count, double h, begin_state *b) {
    const kerb_car_def *d = &m->def;
    const kerb_body_def *bd = &d->body;
    const void *const *cars = (const void *const *)car;
    const vd zero = kerb_vsplat(0.0);
#define PEDAL_LANE(l) in[l].brake
#define HANDBRAKE_LANE(l) in[l].handbrake
#define STEER_LANE(l) in[l].steer
    b->pedal = (vd){KERB_EACH_LANE(PEDAL_LANE)};
    b->handbrake = (vd){KERB_EACH_LANE(HANDBRAKE_LANE)};
    b->steer_in = (vd){KERB_EACH_LANE(STEER_LANE)};
#undef PEDAL_LANE
#undef HANDBRAKE_LANE
#undef STEER_LANE
    vd c, s;
    kerb_vsincos(gather(cars, CAR_FIELD(body.heading)), &s, &c);
    const vd vx = gather(cars, CAR_FIELD(body.velocity.x)), vy = gather(cars, CAR_FIELD(body.velocity.y));
    const vd lx = c * vx + s * vy, ly = -s * vx + c * vy;
    const vd speed = kerb_vsqrt(lx * lx + ly * ly);
    b->c = c;
    b->s = s;
    b->lx = lx;
    b->ly = ly;
    b->yaw = gather(cars, CAR_FIELD(body.yaw_rate));

    /* Steering, toward the speed's lock at its rate. */
    const vd target = b->steer_in * (d->steering.max_angle / (1.0 + d->steering.speed_sensitivity * kerb_vabs(speed)));
    const double max_change = d->steering.rate * h;
    b->previous = gather(cars, CAR_FIELD(steer_angle));
    b->angle = b->previous + clamp(target - b->previous, kerb_vsplat(-max_change), kerb_vsplat(max_change));
    scatter((void *const *)car, count, CAR_FIELD(steer_angle), b->angle);
    /* The Ackermann split, only where the steering moved (a new car's
     * wheels start straight, as its angle). */
    vd left, right;
    const unsigned alone = ackermann(&d->steering, m->wheelbase, bd->track_front, b->angle, &left, &right);
    const vm moved = b->angle != b->previous;
    b->steer[0] = kerb_vsel(moved, left, gather(cars, WHEEL_STATE(0, steer_angle)));
    b->steer[1] = kerb_vsel(moved, right, gather(cars, WHEEL_STATE(1, steer_angle)));
    b->ackermann_alone = alone & kerb_vbits(moved);

    /* Resistance, limited so that it can stop the car but never reverse it. */
    vd rolling_scale = zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) rolling_scale += 0.25 * surface(surf, 1, i);
    const vd drag_k = -m->drag_constant * speed;
    const vd rolling_k = -(d->resistance.rolling_resistance * rolling_scale);
    const vd coefficient = d->resistance.rolling_coefficient * rolling_scale;
    const vm rolling = ~(speed <= zero);
    const vd constant_k = -coefficient * (bd->mass * bd->gravity) / speed;
    vd res_x = lx * drag_k + (lx * rolling_k + kerb_vsel(rolling, lx * constant_k, zero));
    vd res_y = ly * drag_k + (ly * rolling_k + kerb_vsel(rolling, ly * constant_k, zero));
    const vd res_mag = kerb_vsqrt(res_x * res_x + res_y * res_y);
    const vm limited = (res_mag * h > bd->mass * speed) & (res_mag > zero);
    const vd res_scale = bd->mass * speed / (res_mag * h);
    b->res_x = res_x = kerb_vsel(limited, res_x * res_scale, res_x);
    b->res_y = res_y = kerb_vsel(limited, res_y * res_scale, res_y);
    /* The velocity at the step's end before the tyres act, in the car's
     * axes as they will be then. */
    const double h_per_mass = h / bd->mass;
    const vd after_x = lx + res_x * h_per_mass, after_y = ly + res_y * h_per_mass;
    const vd turn = b->yaw * h;
    const vd turn_c = 1.0 - 0.5 * turn * turn, turn_s = turn - turn * turn * turn / 6.0;
    b->pred_x = turn_c * after_x + turn_s * after_y;
    b->pred_y = -turn_s * after_x + turn_c * after_y;

    /* Loads. */
    const vd ax = gather(cars, CAR_FIELD(acceleration_local.x)), ay = gather(cars, CAR_FIELD(acceleration_local.y));
    const vd transfer_long = bd->mass * ax * bd->cg_height / m->wheelbase;
    const double weight = m->static_axle_load_front + m->static_axle_load_rear;
    const vd axle_front = clamp(m->static_axle_load_front - transfer_long, zero, kerb_vsplat(weight));
    const vd axle_rear = weight - axle_front;
    const vd roll = bd->mass * ay * bd->cg_height;
    const vd lat_front =
        clamp(roll * bd->roll_stiffness_front_share / bd->track_front, -0.5 * axle_front, 0.5 * axle_front);
    const vd lat_rear =
        clamp(roll * (1.0 - bd->roll_stiffness_front_share) / bd->track_rear, -0.5 * axle_rear, 0.5 * axle_rear);
    b->load[0] = kerb_vmax(0.5 * axle_front - lat_front, zero);
    b->load[1] = kerb_vmax(0.5 * axle_front + lat_front, zero);
    b->load[2] = kerb_vmax(0.5 * axle_rear - lat_rear, zero);
    b->load[3] = kerb_vmax(0.5 * axle_rear + lat_rear, zero);
}

/* Each tyre's friction times load, and its peak force left after the
 * last step's cornering force, for the assists. */
KERB_LANES_TARGETS
static void begin_grip(const kerb_car_model *m, kerb_car *const car[KERB_LANES],
                       const kerb_surface_contact *const surf[KERB_LANES], begin_state *b) {
    const kerb_car_def *d = &m->def;
    const void *const *cars = (const void *const *)car;
    const vd zero = kerb_vsplat(0.0);
    b->driven_peak = b->all_peak = zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_tyre_def *tyre = i < 2 ? &d->front_tyre : &d->rear_tyre;
        const vd grip = d->assists.grip_multiplier * surface(surf, 0, i);
        const vd sens = 1.0 - tyre->load_sensitivity * (b->load[i] - tyre->nominal_load) / tyre->nominal_load;
        const vd mu_n = tyre->friction * grip * clamp(sens, kerb_vsplat(0.2), kerb_vsplat(2.0)) * b->load[i];
        b->friction_load[i] = mu_n;
        const vd fy = gather(cars, WHEEL_STATE(i, force_lat));
        b->peak[i] = kerb_vsqrt(kerb_vmax(mu_n * mu_n - fy * fy, 0.1 * mu_n * mu_n));
        b->all_peak += b->peak[i];
        if (m->axle_drive_share[i / 2] > 0.0) b->driven_peak += b->peak[i];
    }
}

/* Brakes, ABS and every wheel's solve input. */
KERB_LANES_TARGETS
static void begin_wheels(const kerb_car_model *m, kerb_car *const car[KERB_LANES],
                         const kerb_surface_contact *const surf[KERB_LANES], int count, int telemetry,
                         const begin_state *b, kerb_substep *const st[KERB_LANES], kerb_lanes_inputs *rows) {
    const kerb_car_def *d = &m->def;
    const kerb_body_def *bd = &d->body;
    const void *const *cars = (const void *const *)car;
    void *const *steps = (void *const *)st;
    const vd zero = kerb_vsplat(0.0), one = kerb_vsplat(1.0);

    /* kerb_brakes_wheel_torques(). */
    const kerb_brakes_def *br = &d->brakes;
    const vd total_brake = clamp(b->pedal, zero, one) * br->max_torque_nm;
    const vd front_brake = 0.5 * total_brake * br->front_bias;
    const vd rear_brake =
        0.5 * total_brake * (1.0 - br->front_bias) + clamp(b->handbrake, zero, one) * br->handbrake_torque_nm;
    const vd brake[KERB_WHEEL_COUNT] = {front_brake, front_brake, rear_brake, rear_brake};

    vd surface_grip_avg = zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) surface_grip_avg += 0.25 * surface(surf, 0, i);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const int axle = i / 2;
        const kerb_tyre_def *tyre = axle == 0 ? &d->front_tyre : &d->rear_tyre;
        const kerb_vec2 r = m->wheel_offset[i];
        vd cw = one, sw = zero, steer = zero;
        if (i < 2) {
            vd si, co;
            steer = b->steer[i];
            kerb_vsincos(steer, &si, &co);
            const vm steered = steer != zero;
            cw = kerb_vsel(steered, co, one);
            sw = kerb_vsel(steered, si, zero);
        }
        /* The contact patch's velocity in wheel axes, predicted and now. */
        const vd vpx = b->pred_x - b->yaw * r.y, vpy = b->pred_y + b->yaw * r.x;
        const vd v_long = cw * vpx + sw * vpy, v_lat = -sw * vpx + cw * vpy;
        const vd vpx0 = b->lx - b->yaw * r.y, vpy0 = b->ly + b->yaw * r.x;
        const vd v_long0 = cw * vpx0 + sw * vpy0, v_lat0 = -sw * vpx0 + cw * vpy0;
        const double share = m->axle_drive_share[axle];
        const vd drive_torque = b->axle_torque * 0.5 * share;
        const vd effective_inertia = tyre->wheel_inertia + b->reflected * 0.5 * share;
        vd brake_torque = brake[i];
        if (d->assists.abs > 0.0) {
            /* kerb_assist_grip_torque() and kerb_assist_torque_factor(). */
            const vd slip_ratio = gather(cars, WHEEL_STATE(i, slip_ratio));
            const vm past = slip_ratio < -1.5 * m->peak_slip_ratio[axle];
            const vd full =
                0.97 * (b->peak[i] * tyre->radius + effective_inertia * (b->all_peak / bd->mass) / tyre->radius);
            const vd grip = kerb_vsel(past, 0.6 * full, full);
            const double strength = d->assists.abs;
            const vm cut = (brake[i] > zero) & ~(brake[i] <= grip);
            if (kerb_vbits(cut)) { /* divide only where some lane brakes past its grip */
                const vd factor = 1.0 - strength + strength * grip / brake[i];
                brake_torque = kerb_vsel(cut, brake_torque * factor, brake_torque);
            }
        }
        /* The solve's inputs stay in lanes (kerb_lanes_inputs). */
        store_row(rows->mu_n[i], b->friction_load[i]);
        store_row(rows->spin[i], gather(cars, WHEEL_STATE(i, spin)));
        store_row(rows->drive_torque[i], drive_torque);
        store_row(rows->brake_torque[i], brake_torque);
        store_row(rows->v_long0[i], v_long0);
        store_row(rows->v_lat0[i], v_lat0);
        store_row(rows->v_long[i], v_long);
        store_row(rows->v_lat[i], v_lat);
        store_row(rows->load[i], b->load[i]);
        store_row(rows->cos_steer[i], cw);
        store_row(rows->sin_steer[i], sw);
        for (int l = 0; l < count; ++l) {
            kerb_wheel_solve_in *wn = &st[l]->wi[i];
            kerb_wheel_state *w = &car[l]->wheels[i];
            if (st[l]->wi_model != m) { /* the batch's sub-steps keep the model's part */
                kerb_wheel_solve_in_model(wn, m, axle);
                wn->offset = r;
            }
            wn->telemetry = telemetry;
            w->surface_grip = surf[l]->grip[i];
            w->surface_rolling = surf[l]->rolling[i];
        }
        scatter(steps, count, SUBSTEP_FIELD(steer) + (size_t)i * sizeof(double), steer);
        scatter(steps, count, SUBSTEP_FIELD(wheel_c) + (size_t)i * sizeof(double), cw);
        scatter(steps, count, SUBSTEP_FIELD(wheel_s) + (size_t)i * sizeof(double), sw);
        scatter(steps, count, SUBSTEP_FIELD(load) + (size_t)i * sizeof(double), b->load[i]);
    }
    for (int l = 0; l < count; ++l) {
        st[l]->wi_model = m;
        st[l]->lanes_in = rows;
        st[l]->lane = l;
    }
    scatter(steps, count, SUBSTEP_FIELD(heading_c), b->c);
    scatter(steps, count, SUBSTEP_FIELD(heading_s), b->s);
    scatter(steps, count, SUBSTEP_FIELD(v_local.x), b->lx);
    scatter(steps, count, SUBSTEP_FIELD(v_local.y), b->ly);
    scatter(steps, count, SUBSTEP_FIELD(res_local.x), b->res_x);
    scatter(steps, count, SUBSTEP_FIELD(res_local.y), b->res_y);
    scatter(steps, count, SUBSTEP_FIELD(surface_grip_avg), surface_grip_avg);
}

/* kerb_engine_max_torque() and kerb_engine_torque() at rpm. */
KERB_LANES_INLINE vd engine_torque(const kerb_engine_def *e, vd rpm, vd throttle) {
    const vd zero = kerb_vsplat(0.0), one = kerb_vsplat(1.0);
    const int n = e->torque_point_count;
    const double *x = e->torque_curve_rpm, *y = e->torque_curve_nm;
    vd full = zero;
    if (n > 0) {
        /* The curve's segment, as kerb_engine_max_torque()'s scan finds it
         * (its points rise strictly). */
        vm above = zero < zero;
        int64_t segment[KERB_LANES];
        vd count = one;
        for (int j = 1; j < n - 1; ++j) count += kerb_vsel(rpm > x[j], one, zero);
        for (int l = 0; l < KERB_LANES; ++l) segment[l] = (int64_t)count[l];
#define X0_LANE(l) x[segment[l] - 1]
#define X1_LANE(l) x[segment[l]]
#define Y0_LANE(l) y[segment[l] - 1]
#define Y1_LANE(l) y[segment[l]]
        const vd x0 = {KERB_EACH_LANE(X0_LANE)}, x1 = {KERB_EACH_LANE(X1_LANE)};
        const vd y0 = {KERB_EACH_LANE(Y0_LANE)}, y1 = {KERB_EACH_LANE(Y1_LANE)};
#undef X0_LANE
#undef X1_LANE
#undef Y0_LANE
#undef Y1_LANE
        const vd t = (rpm - x0) / (x1 - x0);
        above = rpm >= x[n - 1];
        full = kerb_vsel(rpm <= x[0], kerb_vsplat(y[0]), kerb_vsel(above, kerb_vsplat(y[n - 1]), y0 + t * (y1 - y0)));
    }
    throttle = clamp(throttle, zero, one);
    const vd cut = clamp((e->limiter_rpm - rpm) / e->limiter_band_rpm, zero, one);
    const vd drive = throttle * cut * full;
    const double span = e->limiter_rpm - e->idle_rpm;
    const vd braking_share = clamp((rpm - e->idle_rpm) / span, zero, kerb_vsplat(1.5));
    const vd braking = (1.0 - throttle) * e->engine_braking_nm * braking_share;
    return drive - braking;
}

/* The engine's coupling to the wheels (kerb_car_couple_engine() after the
 * gearbox's update), into eng[0..count-1]. */
KERB_LANES_TARGETS
static void couple_engine(const kerb_car_model *m, kerb_car *const car[KERB_LANES], const kerb_car_input in[KERB_LANES],
                          int count, double h, kerb_engine_coupling eng[KERB_LANES]) {
    const kerb_engine_def *e = &m->def.engine;
    const kerb_gearbox_def *g = &m->def.gearbox;
    const void *const *cars = (const void *const *)car;
    const vd zero = kerb_vsplat(0.0), one = kerb_vsplat(1.0);
    double ratio_of[KERB_LANES];
    int64_t engaged_of[KERB_LANES];
    for (int l = 0; l < KERB_LANES; ++l) {
        const int gear = car[l]->gear;
        ratio_of[l] = kerb_gear_ratio(g, gear) * g->final_drive_ratio;
        engaged_of[l] = car[l]->shift_timer <= 0.0 && gear != KERB_GEAR_NEUTRAL ? -1 : 0;
    }
#define RATIO_LANE(l) ratio_of[l]
#define ENGAGED_LANE(l) engaged_of[l]
#define THROTTLE_LANE(l) in[l].throttle
    const vd ratio = {KERB_EACH_LANE(RATIO_LANE)};
    const vm engaged = {KERB_EACH_LANE(ENGAGED_LANE)};
    const vd throttle = clamp((vd){KERB_EACH_LANE(THROTTLE_LANE)}, zero, one);
#undef RATIO_LANE
#undef ENGAGED_LANE
#undef THROTTLE_LANE
    const vd engine_rpm = gather(cars, CAR_FIELD(engine_rpm));
    const vd driven_spin =
        m->axle_drive_share[0] * 0.5 * (gather(cars, WHEEL_STATE(0, spin)) + gather(cars, WHEEL_STATE(1, spin))) +
        m->axle_drive_share[1] * 0.5 * (gather(cars, WHEEL_STATE(2, spin)) + gather(cars, WHEEL_STATE(3, spin)));
    /* kerb_driveline_engine(): free (neutral or mid-shift), clutch locked,
     * or clutch slipping; one torque evaluation each. */
    const vm free = ~engaged | (ratio == zero);
    const vd wheel_rpm = driven_spin * ratio * KERB_RPM_PER_RAD_S;
    const vd slip_rpm = e->idle_rpm + throttle * (e->launch_rpm - e->idle_rpm);
    const vm locked = ~free & (wheel_rpm >= slip_rpm);
    const vd at_rpm = kerb_vsel(free, engine_rpm, kerb_vsel(locked, wheel_rpm, slip_rpm));
    const vd curve = engine_torque(e, at_rpm, throttle);
    const vd torque = kerb_vsel(free | locked, curve, kerb_vmax(zero, curve));
    const vd free_rpm = clamp(engine_rpm + h * torque / e->inertia * KERB_RPM_PER_RAD_S, kerb_vsplat(e->idle_rpm),
                              kerb_vsplat(e->limiter_rpm));
    const vd rpm = kerb_vsel(free, free_rpm, at_rpm);
    const vd axle = kerb_vsel(free, zero, torque * ratio * g->efficiency);
    const vd slip = kerb_vsel(locked, zero, one);
    const vd reflected = kerb_vsel(locked, e->inertia * ratio * ratio, zero);
    for (int l = 0; l < count; ++l) {
        eng[l].rpm = rpm[l];
        eng[l].engine_torque = torque[l];
        eng[l].axle_torque = axle[l];
        eng[l].clutch_slip = slip[l];
        eng[l].reflected_inertia = reflected[l];
    }
}

void KERB_LANES_NAME(kerb_substep_begin_lanes)(kerb_car *const car[], const kerb_car_input *const raw[],
                                               const kerb_surface_contact *const surf_given[], int count, double h,
                                               int telemetry, kerb_substep *const st[], kerb_lanes_inputs *rows) {
    const kerb_car_model *m = car[0]->model;
    const kerb_car_def *d = &m->def;
    const kerb_body_def *bd = &d->body;
    kerb_car_input in[KERB_LANES];
    for (int l = 0; l < KERB_LANES; ++l) in[l] = kerb_input_clamped(raw[l]);
    /* A lane without surfaces is on asphalt (factors of 1), as car.c has it. */
    static const kerb_surface_contact asphalt = {{1.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0, 1.0}};
    const kerb_surface_contact *surf[KERB_LANES];
    for (int l = 0; l < KERB_LANES; ++l) surf[l] = surf_given[l] ? surf_given[l] : &asphalt;
    begin_state b;
    begin_motion(m, car, in, surf, count, h, &b);
    /* The Ackermann split the lanes left and the gearbox, car by car; then
     * the engine in lanes. */
    kerb_engine_coupling eng[KERB_LANES];
    for (int l = 0; l < count; ++l) {
        kerb_car *cl = car[l];
        if (b.ackermann_alone >> l & 1) {
            double left, right;
            kerb_steering_ackermann(&d->steering, m->wheelbase, bd->track_front, b.angle[l], &left, &right);
            b.steer[0][l] = left;
            b.steer[1][l] = right;
        }
        kerb_car_update_gearbox(cl, &in[l], b.lx[l], h);
    }
    couple_engine(m, car, in, count, h, eng);
    begin_grip(m, car, surf, &b);
    for (int l = 0; l < KERB_LANES; ++l) {
        if (l < count) {
            const double peak[KERB_WHEEL_COUNT] = {b.peak[0][l], b.peak[1][l], b.peak[2][l], b.peak[3][l]};
            kerb_car_engine_settle(car[l], &eng[l], peak, b.driven_peak[l]);
        }
        b.axle_torque[l] = eng[l < count ? l : 0].axle_torque;
        b.reflected[l] = eng[l < count ? l : 0].reflected_inertia;
    }
    begin_wheels(m, car, surf, count, telemetry, &b, st, rows);
    for (int l = 0; l < count; ++l) kerb_substep_set_solve(car[l], h, telemetry, &eng[l], st[l]);
}

/* What the end's two lane parts pass on: the stability assist runs car by
 * car between them. */
typedef struct end_state {
    vd force_x, force_y, torque, yaw;
    vd local_x[KERB_WHEEL_COUNT], local_y[KERB_WHEEL_COUNT];
    vd yaw_assist;
} end_state;

/* The tyre forces in car axes, summed with their moments. */
KERB_LANES_TARGETS
static void end_tyre_forces(const kerb_car_model *m, kerb_car *const car[KERB_LANES],
                            kerb_substep *const st[KERB_LANES], end_state *e) {
    const void *const *steps = (const void *const *)st;
    const vd zero = kerb_vsplat(0.0);
    e->force_x = e->force_y = e->torque = e->yaw_assist = zero;
    e->yaw = gather((const void *const *)car, CAR_FIELD(body.yaw_rate));
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_vec2 r = m->wheel_offset[i];
        const vd fl = gather(steps, WHEEL_OUT(i, force_long)), ft = gather(steps, WHEEL_OUT(i, force_lat));
        const vd wc = gather(steps, SUBSTEP_FIELD(wheel_c) + (size_t)i * sizeof(double));
        const vd ws = gather(steps, SUBSTEP_FIELD(wheel_s) + (size_t)i * sizeof(double));
        e->local_x[i] = wc * fl - ws * ft;
        e->local_y[i] = ws * fl + wc * ft;
        e->torque += r.x * e->local_y[i] - r.y * e->local_x[i];
        e->force_x += e->local_x[i];
        e->force_y += e->local_y[i];
    }
}

/* Resistance, the filtered acceleration, the forces in world axes at the
 * mid-step heading, and the body's integration. */
KERB_LANES_TARGETS
static void end_body(const kerb_car_model *m, kerb_car *const car[KERB_LANES], int count,
                     kerb_substep *const st[KERB_LANES], int integrate, kerb_car_forces *const out[KERB_LANES],
                     end_state *e) {
    const kerb_body_def *bd = &m->def.body;
    const void *const *cars = (const void *const *)car;
    void *const *cars_out = (void *const *)car;
    const void *const *steps = (const void *const *)st;
    const double h = st[0]->h;
    const vd yaw = e->yaw;
    vd torque = e->torque + e->yaw_assist;
    const vd res_x = gather(steps, SUBSTEP_FIELD(res_local.x)), res_y = gather(steps, SUBSTEP_FIELD(res_local.y));
    const vd force_x = e->force_x + res_x, force_y = e->force_y + res_y;
    const double inv_mass = 1.0 / bd->mass;
    const double blend = kerb_min(1.0, h / bd->load_transfer_time);
    const vd acc_x = gather(cars, CAR_FIELD(acceleration_local.x)),
             acc_y = gather(cars, CAR_FIELD(acceleration_local.y));
    scatter(cars_out, count, CAR_FIELD(acceleration_local.x), acc_x + blend * (force_x * inv_mass - acc_x));
    scatter(cars_out, count, CAR_FIELD(acceleration_local.y), acc_y + blend * (force_y * inv_mass - acc_y));

    vd turn_s, turn_c;
    kerb_vsincos(0.5 * h * (yaw + h * torque / bd->yaw_inertia), &turn_s, &turn_c);
    const vd c = gather(steps, SUBSTEP_FIELD(heading_c)), s = gather(steps, SUBSTEP_FIELD(heading_s));
    const vd c_mid = c * turn_c - s * turn_s, s_mid = s * turn_c + c * turn_s;
    const vd world_x = c_mid * force_x - s_mid * force_y, world_y = s_mid * force_x + c_mid * force_y;
    const vd time = gather(cars, CAR_FIELD(time)) + h;
    scatter(cars_out, count, CAR_FIELD(time), time);
    const vd px = gather(cars, CAR_FIELD(body.position.x)), py = gather(cars, CAR_FIELD(body.position.y));
    if (out) {
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            const kerb_vec2 r = m->wheel_offset[i];
            const vd fx = c_mid * e->local_x[i] - s_mid * e->local_y[i],
                     fy = s_mid * e->local_x[i] + c_mid * e->local_y[i];
            const vd wx = px + (c_mid * r.x - s_mid * r.y), wy = py + (s_mid * r.x + c_mid * r.y);
            for (int l = 0; l < count; ++l) {
                out[l]->wheel_force[i] = kerb_v2(fx[l], fy[l]);
                out[l]->wheel_point[i] = kerb_v2(wx[l], wy[l]);
            }
        }
        const vd rx = c_mid * res_x - s_mid * res_y, ry = s_mid * res_x + c_mid * res_y;
        for (int l = 0; l < count; ++l) {
            out[l]->resistance_force = kerb_v2(rx[l], ry[l]);
            out[l]->yaw_torque = e->yaw_assist[l];
            out[l]->total_force = kerb_v2(world_x[l], world_y[l]);
            out[l]->total_torque = torque[l];
        }
    }
    if (!integrate) return;
    /* kerb_body_integrate(). */
    const vd vx = gather(cars, CAR_FIELD(body.velocity.x)) + h * world_x / bd->mass;
    const vd vy = gather(cars, CAR_FIELD(body.velocity.y)) + h * world_y / bd->mass;
    const vd yaw_new = yaw + h * torque / bd->yaw_inertia;
    vd heading = gather(cars, CAR_FIELD(body.heading)) + h * yaw_new;
    const vm over = heading > KERB_PI, under = heading <= -KERB_PI;
    heading = kerb_vsel(over, heading - 2.0 * KERB_PI, kerb_vsel(under, heading + 2.0 * KERB_PI, heading));
    scatter(cars_out, count, CAR_FIELD(body.velocity.x), vx);
    scatter(cars_out, count, CAR_FIELD(body.velocity.y), vy);
    scatter(cars_out, count, CAR_FIELD(body.yaw_rate), yaw_new);
    scatter(cars_out, count, CAR_FIELD(body.position.x), px + h * vx);
    scatter(cars_out, count, CAR_FIELD(body.position.y), py + h * vy);
    scatter(cars_out, count, CAR_FIELD(body.heading), heading);
}

void KERB_LANES_NAME(kerb_substep_end_lanes)(kerb_car *const car[], int count, kerb_substep *const st[], int integrate,
                                             kerb_car_forces *const out[]) {
    const kerb_car_model *m = car[0]->model;
    const kerb_car_def *d = &m->def;
    const double h = st[0]->h;
    /* The wheels (and the differential) take their new states. */
    for (int l = 0; l < count; ++l) kerb_substep_store_wheels(car[l], st[l]);
    end_state e;
    end_tyre_forces(m, car, st, &e);
    /* The stability assist adds its torque whether on or not (0 when off),
     * as car.c does. */
    if (d->assists.stability > 0.0)
        for (int l = 0; l < count; ++l)
            e.yaw_assist[l] = kerb_assist_stability_torque(
                m, d->assists.stability, st[l]->v_local.x, e.yaw[l], car[l]->steer_angle,
                st[l]->friction_avg * d->assists.grip_multiplier * st[l]->surface_grip_avg, h);
    end_body(m, car, count, st, integrate, out, &e);
}

KERB_LANES_TARGETS
void KERB_LANES_NAME(kerb_cars_copy_lanes)(kerb_car *const dst[], kerb_car *const src[], int count) {
    for (int l = 0; l < count; ++l) *dst[l] = *src[l];
}

#undef CAR_FIELD
#undef WHEEL_STATE
#undef SUBSTEP_FIELD
#undef WHEEL_IN
#undef WHEEL_OUT

#endif
