/* SPDX-License-Identifier: MIT */
/* The car: one step of the whole model, in the order of the data flow
 * (steering -> contact velocities -> loads -> drivetrain and brakes -> tyres
 * -> resistance -> forces), and kerb's own integrator loop. */
#include <string.h>

#include "kerb_internal.h"

/* Accessors answer 0 for a NULL or uninitialised car rather than crash:
 * they are called from drawing code that may run before a car exists. */
static int car_ok(const kerb_car *car) {
    return car && car->magic == KERB_CAR_MAGIC && car->model && car->model->magic == KERB_MODEL_MAGIC;
}

kerb_car_input kerb_default_input(void) {
    kerb_car_input in;
    in.throttle = 0.0;
    in.brake = 0.0;
    in.steer = 0.0;
    in.handbrake = 0.0;
    in.gear = KERB_GEAR_AUTOMATIC;
    return in;
}

int kerb_car_sequential_gear(const kerb_car *car, int direction) {
    if (!car_ok(car)) return KERB_GEAR_NEUTRAL;
    const int count = car->model->def.gearbox.gear_count;
    const int from = car->shift_timer > 0.0 ? car->target_gear : car->gear;
    const int to = from + (direction > 0 ? 1 : (direction < 0 ? -1 : 0));
    return to < KERB_GEAR_REVERSE ? KERB_GEAR_REVERSE : (to > count ? count : to);
}

kerb_vec2 kerb_model_wheel_offset(const kerb_car_model *model, int wheel) {
    if (!model || wheel < 0 || wheel >= KERB_WHEEL_COUNT) return kerb_v2(0.0, 0.0);
    const kerb_body_def *b = &model->def.body;
    const int front = wheel < 2;
    const int left = (wheel & 1) == 0;
    const double x = front ? b->cg_to_front_axle : -b->cg_to_rear_axle;
    const double half = 0.5 * (front ? b->track_front : b->track_rear);
    return kerb_v2(x, left ? half : -half);
}

kerb_result kerb_car_init(kerb_car *car, const kerb_car_model *model, kerb_vec2 position, double heading) {
    if (!car || !model) return KERB_ERROR_NULL_ARGUMENT;
    if (model->magic != KERB_MODEL_MAGIC) return KERB_ERROR_UNINITIALIZED;
    if (!kerb_is_finite(position.x) || !kerb_is_finite(position.y) || !kerb_is_finite(heading))
        return KERB_ERROR_INVALID_STATE;
    memset(car, 0, sizeof *car);
    car->model = model;
    car->body.position = position;
    car->body.heading = heading;
    car->engine_rpm = model->def.engine.idle_rpm;
    car->gear = 1;
    car->target_gear = 1;
    car->clutch_slip = 1.0;
    double load[2] = {0.5 * model->static_axle_load_front, 0.5 * model->static_axle_load_rear};
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        car->wheels[i].load = load[i / 2];
        car->wheels[i].surface_grip = 1.0;
        car->wheels[i].surface_rolling = 1.0;
    }
    car->magic = KERB_CAR_MAGIC;
    return KERB_OK;
}

/* Rolling radius of the driven wheels, weighted by their torque share (m). */
static double drive_radius(const kerb_car_model *m) {
    return m->axle_drive_share[0] * m->def.front_tyre.radius + m->axle_drive_share[1] * m->def.rear_tyre.radius;
}

kerb_result kerb_car_set_rolling(kerb_car *car, double speed) {
    if (!car) return KERB_ERROR_NULL_ARGUMENT;
    if (car->magic != KERB_CAR_MAGIC || !car->model || car->model->magic != KERB_MODEL_MAGIC)
        return KERB_ERROR_UNINITIALIZED;
    if (!kerb_is_finite(speed)) return KERB_ERROR_INVALID_STATE;
    const kerb_car_model *m = car->model;
    double c, s;
    kerb_sincos(car->body.heading, &s, &c);
    car->body.velocity = kerb_v2(speed * c, speed * s);
    car->body.yaw_rate = 0.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const double r = i < 2 ? m->def.front_tyre.radius : m->def.rear_tyre.radius;
        car->wheels[i].spin = speed / r;
        car->wheels[i].slip_ratio = 0.0;
        car->wheels[i].slip_angle = 0.0;
    }
    const kerb_gearbox_def *g = &m->def.gearbox;
    const double radius = drive_radius(m);
    int gear = speed < 0.0 ? KERB_GEAR_REVERSE : 1;
    if (gear == 1)
        for (int k = 0; k < g->gear_count; ++k)
            gear = kerb_gearbox_automatic_gear(
                g, gear, kerb_rpm_from_wheel_spin(speed / radius, kerb_gearbox_ratio(g, gear), g->final_drive_ratio));
    car->gear = car->target_gear = gear;
    car->shift_timer = 0.0;
    car->engine_rpm =
        kerb_clamp(kerb_rpm_from_wheel_spin(speed / radius, kerb_gearbox_ratio(g, gear), g->final_drive_ratio),
                   m->def.engine.idle_rpm, m->def.engine.limiter_rpm);
    car->acceleration_local = kerb_v2(0.0, 0.0);
    return KERB_OK;
}

static kerb_result check_input(const kerb_car_input *in) {
    if (!kerb_is_finite(in->throttle) || !kerb_is_finite(in->brake) || !kerb_is_finite(in->steer) ||
        !kerb_is_finite(in->handbrake))
        return KERB_ERROR_INVALID_INPUT;
    return KERB_OK;
}

/* x - x is +0 for a finite x and NaN for an infinite or NaN one, and a
 * NaN survives any sum: many values are tested with one comparison, and
 * no branch per value. */
static double not_finite_sum(double x) { return x - x; }

static kerb_result check_body(const kerb_body_state *b) {
    const double sum = not_finite_sum(b->position.x) + not_finite_sum(b->position.y) + not_finite_sum(b->heading) +
                       not_finite_sum(b->velocity.x) + not_finite_sum(b->velocity.y) + not_finite_sum(b->yaw_rate);
    return sum == 0.0 ? KERB_OK : KERB_ERROR_INVALID_STATE;
}

static kerb_result check_common(const kerb_car *car, const kerb_car_input *input, double dt) {
    if (!car || !input) return KERB_ERROR_NULL_ARGUMENT;
    if (car->magic != KERB_CAR_MAGIC || !car->model || car->model->magic != KERB_MODEL_MAGIC)
        return KERB_ERROR_UNINITIALIZED;
    if (!kerb_is_finite(dt) || dt <= 0.0 || dt > KERB_MAX_DT) return KERB_ERROR_INVALID_DT;
    return check_input(input);
}

/* The internal states a step writes, all finite. */
static int car_state_finite(const kerb_car *c) {
    double sum = not_finite_sum(c->engine_rpm) + not_finite_sum(c->acceleration_local.x) +
                 not_finite_sum(c->acceleration_local.y) + not_finite_sum(c->steer_angle);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
        sum += not_finite_sum(c->wheels[i].spin) + not_finite_sum(c->wheels[i].force_long) +
               not_finite_sum(c->wheels[i].force_lat) + not_finite_sum(c->wheels[i].rotation);
    return sum == 0.0;
}

static kerb_result check_surfaces(const kerb_surface_contact *s) {
    if (!s) return KERB_OK;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
        if (!kerb_is_finite(s->grip[i]) || s->grip[i] < 0.0 || !kerb_is_finite(s->rolling[i]) || s->rolling[i] < 0.0)
            return KERB_ERROR_INVALID_INPUT;
    return KERB_OK;
}

/* Gear requests, the automatic box and the shift timer. */
void kerb_car_update_gearbox(kerb_car *car, const kerb_car_input *in, double v_forward, double h) {
    const kerb_gearbox_def *g = &car->model->def.gearbox;
    if (car->shift_timer > 0.0) {
        car->shift_timer -= h;
        /* The shift ends at the step boundary nearest its true end. Waiting
         * until the timer has run out instead makes every shift up to a step
         * longer at coarse steps (0.2 s took 13 steps at 60 Hz). */
        if (car->shift_timer <= 0.5 * h) {
            car->shift_timer = 0.0;
            car->gear = car->target_gear;
        }
        return;
    }
    int want;
    if (in->gear == KERB_GEAR_AUTOMATIC) {
        const double ratio = kerb_gearbox_ratio(g, car->gear) * g->final_drive_ratio;
        const kerb_car_model *m = car->model;
        /* Decide on road speed, not wheel spin: a spinning wheel must not
         * make the box shift up and then straight back down. But shift up
         * on the engine's own speed too (the tyres' driving slip lets it run
         * a little ahead of the road), as long as the next gear's road
         * speed stays clear of the downshift point. */
        double rpm = v_forward / drive_radius(m) * ratio * KERB_RPM_PER_RAD_S;
        /* Decide on the speeds at mid-step, ahead of now by half a step at
         * the current acceleration: the box then catches a crossing within
         * the step as often early as late. Deciding on the speeds at the
         * step's start always shifted late, which at 60 Hz held each gear
         * about 8 ms too long and added to the speed at every shift. */
        const double ahead = 0.5 * h * car->acceleration_local.x / drive_radius(m) * ratio * KERB_RPM_PER_RAD_S;
        rpm += ahead;
        if (car->gear >= 1 && car->gear < g->gear_count && car->clutch_slip == 0.0 && car->engine_rpm + ahead > rpm) {
            const double next_rpm = rpm * g->gear_ratios[car->gear] / g->gear_ratios[car->gear - 1];
            if (next_rpm > g->downshift_rpm + g->auto_hysteresis_rpm) rpm = car->engine_rpm + ahead;
        }
        want = kerb_gearbox_automatic_gear(g, car->gear, rpm);
    } else {
        want = in->gear < KERB_GEAR_REVERSE ? KERB_GEAR_REVERSE : (in->gear > g->gear_count ? g->gear_count : in->gear);
        /* The box refuses a gear the road speed would over-rev (a missed
         * downshift), or turn backwards past idle (reverse while rolling
         * forward, or first while rolling back): the request waits until the
         * speed allows it. */
        if (want != KERB_GEAR_NEUTRAL && want != car->gear) {
            const double rpm = kerb_rpm_from_wheel_spin(v_forward / drive_radius(car->model),
                                                        kerb_gearbox_ratio(g, want), g->final_drive_ratio);
            if (rpm > car->model->def.engine.limiter_rpm || rpm < -car->model->def.engine.idle_rpm) want = car->gear;
        }
    }
    if (want != car->gear) {
        car->target_gear = want;
        /* Rounded to whole steps like the shift's end: a shift shorter than
         * half a step takes none. */
        if (g->shift_time > 0.5 * h) {
            car->shift_timer = g->shift_time;
        } else {
            car->gear = want;
        }
    }
}

/* The factor traction control leaves of the engine's torque (1 when off),
 * from each tyre's peak force left after cornering and the driven ones' sum. */
static double traction_cut(const kerb_car *car, const kerb_engine_coupling *eng, const double peak[KERB_WHEEL_COUNT],
                           double driven_peak) {
    const kerb_car_model *m = car->model;
    const kerb_car_def *d = &m->def;
    const kerb_body_def *bd = &d->body;
    if (!(d->assists.traction_control > 0.0 && eng->axle_torque != 0.0)) return 1.0;
    /* Traction control trims engine torque to what each driven axle can
     * pass on: with an open differential, twice its weaker tyre (equal
     * torque); locked, both tyres together; limited-slip, the weaker
     * tyre plus what the differential can move to the stronger one. */
    double cut = 1.0;
    for (int axle = 0; axle < 2; ++axle) {
        const double share = m->axle_drive_share[axle];
        if (share <= 0.0) continue;
        const kerb_tyre_def *tyre = axle == 0 ? &d->front_tyre : &d->rear_tyre;
        const double inertia = tyre->wheel_inertia + eng->reflected_inertia * 0.5 * share;
        double grip[2];
        for (int j = 0; j < 2; ++j) {
            const int i = 2 * axle + j;
            const int past = fabs(car->wheels[i].slip_ratio) > 1.5 * m->peak_slip_ratio[axle];
            grip[j] = kerb_assist_grip_torque(peak[i], tyre->radius, inertia, driven_peak / bd->mass, past);
        }
        const double weaker = kerb_min(grip[0], grip[1]);
        double axle_grip = 2.0 * weaker;
        if (d->driveline.differential == KERB_DIFF_LOCKED)
            axle_grip = grip[0] + grip[1];
        else if (d->driveline.differential == KERB_DIFF_LIMITED_SLIP) {
            const double limit =
                kerb_min(d->driveline.lsd_max_torque_nm,
                         d->driveline.lsd_preload_nm + d->driveline.lsd_locking * fabs(eng->axle_torque) * share);
            axle_grip = kerb_min(grip[0] + grip[1], 2.0 * (weaker + limit));
        }
        cut = kerb_min(
            cut, kerb_assist_torque_factor(d->assists.traction_control, fabs(eng->axle_torque) * share, axle_grip));
    }
    return cut;
}

/* A limited-slip axle's clutch is held (0) or slips one way (+1: the right
 * wheel turns faster, and the limit's torque goes to the left one; -1 the
 * other way). Each solve tries one state per axle. (The engine's clutch is
 * another matter: kerb_engine_coupling.) */

/* Sets an axle's clutch state for the next solve: the limit torque moved
 * between its wheels, or the axle turning as one. */
static void lsd_set_state(kerb_substep *st, int axle, int state) {
    const double moved = (double)(state - st->slip_dir[axle]) * st->lsd_limit[axle];
    if (moved != 0.0) {
        KERB_SUBSTEP_INPUT(st, drive_torque, 2 * axle) += moved;
        KERB_SUBSTEP_INPUT(st, drive_torque, 2 * axle + 1) -= moved;
    }
    st->slip_dir[axle] = state;
    st->par.axle_locked[axle] = state == 0;
    st->lsd_held_tried[axle] |= state == 0;
}

/* A limited-slip axle's limit, and its first trial: held, unless bringing
 * its wheels together takes more than the limit, or it slipped the way they
 * still part when the last step ended. Sets st->lsd, lsd_limit, lsd_axle,
 * slip_dir, lsd_held_tried, lsd_solves_left and adjusts st->wi and st->par.
 * Needs st->wi, st->par and st->h. */
static void differential_trial(const kerb_car *car, double axle_torque_total, kerb_substep *st) {
    const kerb_car_model *m = car->model;
    const kerb_car_def *d = &m->def;
    st->lsd_limit[0] = st->lsd_limit[1] = 0.0;
    st->slip_dir[0] = st->slip_dir[1] = 0;
    st->lsd_axle[0] = st->lsd_axle[1] = st->lsd_held_tried[0] = st->lsd_held_tried[1] = 0;
    st->lsd_solves_left = 0;
    st->lsd = d->driveline.differential == KERB_DIFF_LIMITED_SLIP;
    if (!st->lsd) return;
    for (int axle = 0; axle < 2; ++axle) {
        if (!st->par.axle_locked[axle]) continue;
        const double axle_torque = fabs(axle_torque_total) * m->axle_drive_share[axle];
        st->lsd_limit[axle] = kerb_min(d->driveline.lsd_max_torque_nm,
                                       d->driveline.lsd_preload_nm + d->driveline.lsd_locking * axle_torque);
        /* Bringing two wheels that turn apart back together within the
         * step takes torque too: if that alone is past the limit, the
         * axle stays apart this step. (i0 i1 / (i0 + i1) |gap| / h > limit,
         * multiplied out.) */
        const double i0 = st->wi[2 * axle].inertia, i1 = st->wi[2 * axle + 1].inertia;
        const double gap = KERB_SUBSTEP_INPUT(st, spin, 2 * axle + 1) - KERB_SUBSTEP_INPUT(st, spin, 2 * axle);
        const int last = car->differential_slip[axle];
        int state = 0;
        if (i0 * i1 * fabs(gap) > st->lsd_limit[axle] * st->h * (i0 + i1))
            state = gap > 0.0 ? 1 : -1;
        else if (last != 0 && gap * last > 0.0)
            state = last;
        st->lsd_axle[axle] = 1;
        lsd_set_state(st, axle, state);
        /* Each axle changes state twice at most (+-1 to 0 to +-1, or 0 to
         * +-1), so each brings two solves more at most. */
        st->lsd_solves_left += 2;
    }
}

kerb_car_input kerb_input_clamped(const kerb_car_input *raw) {
    kerb_car_input in = *raw;
    in.throttle = kerb_clamp(in.throttle, 0.0, 1.0);
    in.brake = kerb_clamp(in.brake, 0.0, 1.0);
    in.steer = kerb_clamp(in.steer, -1.0, 1.0);
    in.handbrake = kerb_clamp(in.handbrake, 0.0, 1.0);
    return in;
}

void kerb_car_couple_engine(kerb_car *car, const kerb_car_input *in, double v_forward, double h,
                            kerb_engine_coupling *eng) {
    const kerb_car_model *m = car->model;
    kerb_car_update_gearbox(car, in, v_forward, h);
    const int engaged = car->shift_timer <= 0.0 && car->gear != KERB_GEAR_NEUTRAL;
    const double driven_spin = m->axle_drive_share[0] * 0.5 * (car->wheels[0].spin + car->wheels[1].spin) +
                               m->axle_drive_share[1] * 0.5 * (car->wheels[2].spin + car->wheels[3].spin);
    kerb_driveline_engine(m, car->gear, engaged, driven_spin, in->throttle, car->engine_rpm, h, eng);
}

void kerb_car_engine_settle(kerb_car *car, kerb_engine_coupling *eng, const double peak[KERB_WHEEL_COUNT],
                            double driven_peak) {
    eng->axle_torque *= traction_cut(car, eng, peak, driven_peak);
    car->engine_rpm = eng->rpm;
    car->engine_torque = eng->engine_torque;
    car->clutch_slip = eng->clutch_slip;
}

void kerb_substep_set_solve(const kerb_car *car, double h, int telemetry, const kerb_engine_coupling *eng,
                            kerb_substep *st) {
    const kerb_car_model *m = car->model;
    const kerb_car_def *d = &m->def;
    /* Solve the tyres, all four together. A driven axle with a locked
     * differential turns as one piece; a limited-slip one too, while the
     * torque it moves between the wheels stays within its limit; past it the
     * wheels turn apart with the limit's torque moved to the gripping side. */
    kerb_wheels_params *const par = &st->par;
    par->mass = d->body.mass;
    par->yaw_inertia = d->body.yaw_inertia;
    par->h = h;
    par->engine_inertia = eng->reflected_inertia;
    for (int axle = 0; axle < 2; ++axle)
        par->axle_locked[axle] = par->axle_lockable[axle] =
            m->axle_drive_share[axle] > 0.0 && d->driveline.differential != KERB_DIFF_OPEN;
    st->h = h;
    st->telemetry = telemetry;
    st->friction_avg = 0.5 * (d->front_tyre.friction + d->rear_tyre.friction);
    /* A limited-slip axle is a clutch: held together while the torque it
     * must move stays within its limit, slipping with the limit's torque
     * moved to the slower wheel past it. Which of the two holds is found by
     * trying one and checking it: first the state the last step ended in
     * (an axle slipping through a long corner is tried slipping, and stays
     * so while its wheels keep turning apart the same way), else held. */
    differential_trial(car, eng->axle_torque, st);
}

void kerb_substep_begin(kerb_car *car, const kerb_car_input *raw, const kerb_surface_contact *surf, double h,
                        int telemetry, kerb_substep *st) {
    const kerb_car_model *m = car->model;
    const kerb_car_def *d = &m->def;
    const kerb_body_def *bd = &d->body;

    const kerb_car_input in = kerb_input_clamped(raw);
    st->lanes_in = NULL; /* its inputs go to wi */

    double c, s;
    kerb_sincos(car->body.heading, &s, &c);
    const kerb_vec2 v_local = kerb_v2_unrotate(car->body.velocity, c, s);
    const double speed = kerb_v2_length(v_local);

    /* Steering: rate-limited toward the speed-dependent lock (seed 2.4). */
    const double target = in.steer * kerb_steering_lock(&d->steering, speed);
    const double max_change = d->steering.rate * h;
    const double previous_angle = car->steer_angle;
    car->steer_angle += kerb_clamp(target - car->steer_angle, -max_change, max_change);
    double *const steer = st->steer;
    steer[0] = car->wheels[0].steer_angle;
    steer[1] = car->wheels[1].steer_angle;
    steer[2] = steer[3] = 0.0;
    /* The Ackermann split costs three trigonometric calls: only redo it when
     * the steering moved (a new car's wheels start straight, as its angle). */
    if (car->steer_angle != previous_angle)
        kerb_steering_ackermann(&d->steering, m->wheelbase, bd->track_front, car->steer_angle,
                                &steer[KERB_WHEEL_FRONT_LEFT], &steer[KERB_WHEEL_FRONT_RIGHT]);

    /* Resistance (seed 1.2, 1.3) first: it is applied at the CG and limited so
     * that it can stop the car but never push it backwards. */
    double rolling_scale = 0.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) rolling_scale += 0.25 * (surf ? surf->rolling[i] : 1.0);
    kerb_vec2 res_local = kerb_v2_add(
        kerb_drag_force(m->drag_constant, v_local),
        kerb_v2_add(kerb_rolling_resistance_force(d->resistance.rolling_resistance * rolling_scale, v_local),
                    kerb_rolling_constant_force(d->resistance.rolling_coefficient * rolling_scale,
                                                bd->mass * bd->gravity, v_local)));
    const double res_mag = kerb_v2_length(res_local);
    if (res_mag * h > bd->mass * speed && res_mag > 0.0)
        res_local = kerb_v2_scale(res_local, bd->mass * speed / (res_mag * h));
    /* The velocity the tyres will see at the end of the step, before their
     * own forces, in the car's axes as they will be then: the car turns by
     * yaw_rate * h meanwhile, so in its own axes a straight-moving velocity
     * swings the other way. Leaving this out makes the tyres miss the
     * centripetal part of the slip in every step, an error proportional to
     * the step that biases cornering. (Small-angle rotation, to third order.) */
    const kerb_vec2 v_after = kerb_v2_add(v_local, kerb_v2_scale(res_local, h / bd->mass));
    const double turn = car->body.yaw_rate * h;
    const double turn_c = 1.0 - 0.5 * turn * turn, turn_s = turn - turn * turn * turn / 6.0;
    const kerb_vec2 v_pred = kerb_v2_unrotate(v_after, turn_c, turn_s);

    /* Loads (seed 1.9): static axle loads plus longitudinal and lateral
     * transfer from the filtered acceleration. */
    const double ax = car->acceleration_local.x, ay = car->acceleration_local.y;
    const double transfer_long = kerb_load_longitudinal_transfer(bd->mass, ax, bd->cg_height, m->wheelbase);
    /* Transfers are bounded so that no axle or wheel carries less than
     * nothing: a lifted wheel hands its load to the other, and the four
     * loads always add up to the car's weight. */
    const double weight = m->static_axle_load_front + m->static_axle_load_rear;
    const double axle_front = kerb_clamp(m->static_axle_load_front - transfer_long, 0.0, weight);
    const double axle_rear = weight - axle_front;
    const double roll = bd->mass * ay * bd->cg_height;
    const double lat_front =
        kerb_clamp(roll * bd->roll_stiffness_front_share / bd->track_front, -0.5 * axle_front, 0.5 * axle_front);
    const double lat_rear =
        kerb_clamp(roll * (1.0 - bd->roll_stiffness_front_share) / bd->track_rear, -0.5 * axle_rear, 0.5 * axle_rear);
    double *const load = st->load;
    /* A left (positive) acceleration loads the right-hand wheels. */
    load[KERB_WHEEL_FRONT_LEFT] = 0.5 * axle_front - lat_front;
    load[KERB_WHEEL_FRONT_RIGHT] = 0.5 * axle_front + lat_front;
    load[KERB_WHEEL_REAR_LEFT] = 0.5 * axle_rear - lat_rear;
    load[KERB_WHEEL_REAR_RIGHT] = 0.5 * axle_rear + lat_rear;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) load[i] = kerb_max(load[i], 0.0); /* a lifted wheel carries nothing */

    /* Gearbox and engine. */
    kerb_engine_coupling eng;
    kerb_car_couple_engine(car, &in, v_local.x, h, &eng);
    /* Peak force of each tyre now, for the assists. */
    double peak[KERB_WHEEL_COUNT], friction_load[KERB_WHEEL_COUNT], driven_peak = 0.0, all_peak = 0.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_tyre_def *tyre = i < 2 ? &d->front_tyre : &d->rear_tyre;
        const double grip = d->assists.grip_multiplier * (surf ? surf->grip[i] : 1.0);
        const double mu_n = kerb_tyre_effective_friction(tyre, load[i], grip) * load[i];
        friction_load[i] = mu_n;
        /* What the friction circle leaves for braking or driving once the
         * cornering force of the last step is served: assists that keep a
         * cornering car on its line. */
        const double fy = car->wheels[i].force_lat;
        peak[i] = sqrt(kerb_max(mu_n * mu_n - fy * fy, 0.1 * mu_n * mu_n));
        all_peak += peak[i];
        if (m->axle_drive_share[i / 2] > 0.0) driven_peak += peak[i];
    }
    kerb_car_engine_settle(car, &eng, peak, driven_peak);

    double brake[KERB_WHEEL_COUNT];
    kerb_brakes_wheel_torques(&d->brakes, in.brake, in.handbrake, brake);

    /* Tyres and wheel spin, wheel by wheel. */
    st->surface_grip_avg = 0.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) st->surface_grip_avg += 0.25 * (surf ? surf->grip[i] : 1.0);
    kerb_wheel_solve_in *const wi = st->wi;
    double *const wheel_c = st->wheel_c, *const wheel_s = st->wheel_s;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const int axle = i / 2;
        kerb_wheel_state *w = &car->wheels[i];
        const kerb_tyre_def *tyre = axle == 0 ? &d->front_tyre : &d->rear_tyre;
        const kerb_vec2 r = m->wheel_offset[i];
        /* Contact-patch velocity: v + omega x r, in car axes, then wheel
         * axes; now (the tyre's slip) and predicted for the step's end. */
        double cw = 1.0, sw = 0.0;
        if (steer[i] != 0.0) kerb_sincos(steer[i], &sw, &cw);
        wheel_c[i] = cw;
        wheel_s[i] = sw;
        const kerb_vec2 vp = kerb_v2(v_pred.x - car->body.yaw_rate * r.y, v_pred.y + car->body.yaw_rate * r.x);
        const kerb_vec2 vw = kerb_v2_unrotate(vp, cw, sw);
        const kerb_vec2 vp0 = kerb_v2(v_local.x - car->body.yaw_rate * r.y, v_local.y + car->body.yaw_rate * r.x);
        const kerb_vec2 vw0 = kerb_v2_unrotate(vp0, cw, sw);

        const double share = m->axle_drive_share[axle];
        kerb_wheel_solve_in *wn = &wi[i];
        kerb_wheel_solve_in_model(wn, m, axle);
        wn->mu_n = friction_load[i];
        wn->telemetry = telemetry;
        wn->spin = w->spin;
        wn->drive_torque = eng.axle_torque * 0.5 * share;
        /* For the assists' estimate: the wheel with its share of the engine. */
        const double effective_inertia = tyre->wheel_inertia + eng.reflected_inertia * 0.5 * share;
        wn->brake_torque = brake[i];
        if (d->assists.abs > 0.0 && brake[i] > 0.0) {
            /* ABS holds each wheel's brake to what its tyre can take. */
            const int past = w->slip_ratio < -1.5 * m->peak_slip_ratio[axle];
            const double grip =
                kerb_assist_grip_torque(peak[i], tyre->radius, effective_inertia, all_peak / bd->mass, past);
            wn->brake_torque *= kerb_assist_torque_factor(d->assists.abs, brake[i], grip);
        }
        wn->v_long0 = vw0.x;
        wn->v_lat0 = vw0.y;
        wn->v_long = vw.x;
        wn->v_lat = vw.y;
        wn->load = load[i];
        w->surface_grip = surf ? surf->grip[i] : 1.0;
        w->surface_rolling = surf ? surf->rolling[i] : 1.0;
        wn->offset = r;
        st->wi_model = m;
        wn->cos_steer = cw;
        wn->sin_steer = sw;
    }

    /* Solve the tyres, all four together. A driven axle with a locked
     * differential turns as one piece; a limited-slip one too, while the
     * torque it moves between the wheels stays within its limit; past it the
     * wheels turn apart with the limit's torque moved to the gripping side. */
    kerb_substep_set_solve(car, h, telemetry, &eng, st);
    st->heading_c = c;
    st->heading_s = s;
    st->v_local = v_local;
    st->res_local = res_local;
}

void kerb_substep_take_inputs(kerb_substep *st) {
    const kerb_lanes_inputs *in = st->lanes_in;
    if (!in) return;
    const int l = st->lane;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        kerb_wheel_solve_in *wn = &st->wi[i];
        wn->mu_n = in->mu_n[i][l];
        wn->spin = in->spin[i][l];
        wn->drive_torque = in->drive_torque[i][l];
        wn->brake_torque = in->brake_torque[i][l];
        wn->v_long0 = in->v_long0[i][l];
        wn->v_lat0 = in->v_lat0[i][l];
        wn->v_long = in->v_long[i][l];
        wn->v_lat = in->v_lat[i][l];
        wn->load = in->load[i][l];
        wn->cos_steer = in->cos_steer[i][l];
        wn->sin_steer = in->sin_steer[i][l];
    }
    st->lanes_in = NULL;
}

int kerb_substep_differential_retry(kerb_substep *st) {
    int resolve = 0;
    for (int axle = 0; st->lsd && st->lsd_solves_left > 0 && axle < 2; ++axle) {
        if (!st->lsd_axle[axle]) continue;
        /* The state the solve points to. A held axle that needs more than
         * its limit slips the way it needs, whatever was tried: the limit
         * is never passed. A slipping one whose wheels crossed within the
         * step was held by the clutch, unless holding was tried already
         * (then neither fits, the tyres or brakes being past a threshold,
         * and it stays slipping: a step's crossing rather than a torque
         * past the limit). */
        const int state = st->slip_dir[axle];
        int next = state;
        if (state == 0) {
            const double transfer = st->transfer[axle];
            if (fabs(transfer) > st->lsd_limit[axle]) next = transfer > 0.0 ? 1 : -1;
        } else if ((st->wo[2 * axle + 1].spin - st->wo[2 * axle].spin) * state < 0.0 && !st->lsd_held_tried[axle]) {
            next = 0;
        }
        if (next == state) continue;
        lsd_set_state(st, axle, next);
        resolve = 1;
    }
    st->lsd_solves_left -= resolve;
    return resolve;
}

void kerb_substep_settle_differential(kerb_substep *st) {
    /* Each solve's result is checked, and the state it points to solved:
     * one solve more than the first per change of state, two per axle. */
    while (kerb_substep_differential_retry(st)) kerb_wheels_solve(st->wi, &st->par, st->wo, st->transfer);
}

void kerb_substep_store_wheels(kerb_car *car, const kerb_substep *st) {
    for (int axle = 0; axle < 2; ++axle) car->differential_slip[axle] = st->slip_dir[axle];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        kerb_wheel_state *w = &car->wheels[i];
        const kerb_wheel_solve_out *o = &st->wo[i];
        w->spin = o->spin;
        w->force_long = o->force_long;
        w->force_lat = o->force_lat;
        w->slip_ratio = o->slip_ratio;
        w->slip_angle = o->slip_angle;
        w->locked = o->held;
        w->load = st->load[i];
        w->steer_angle = st->steer[i];
        w->drive_torque = KERB_SUBSTEP_INPUT(st, drive_torque, i);
        w->brake_torque = KERB_SUBSTEP_INPUT(st, brake_torque, i);
        w->rotation += st->h * w->spin;
        if (w->rotation >= 2.0 * KERB_PI || w->rotation < 0.0) {
            /* Back into [0, 2 pi): a turn or two per step at most. */
            w->rotation -= 2.0 * KERB_PI * floor(w->rotation * (0.5 / KERB_PI));
            if (!(w->rotation >= 0.0 && w->rotation < 2.0 * KERB_PI)) w->rotation = 0.0;
        }
    }
}

void kerb_substep_end(kerb_car *car, kerb_substep *st, kerb_car_forces *out) {
    const kerb_car_model *m = car->model;
    const kerb_car_def *d = &m->def;
    const kerb_body_def *bd = &d->body;
    const double h = st->h, c = st->heading_c, s = st->heading_s;
    const kerb_vec2 v_local = st->v_local, res_local = st->res_local;
    const kerb_wheel_solve_out *const wo = st->wo;
    kerb_substep_store_wheels(car, st);

    kerb_vec2 total_force = kerb_v2(0.0, 0.0), wheel_force_local[KERB_WHEEL_COUNT];
    double total_torque = 0.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_vec2 r = m->wheel_offset[i];
        /* Force in car axes, its moment about the CG, then world axes. */
        const kerb_vec2 f_local =
            kerb_v2_rotate(kerb_v2(wo[i].force_long, wo[i].force_lat), st->wheel_c[i], st->wheel_s[i]);
        total_torque += r.x * f_local.y - r.y * f_local.x;
        wheel_force_local[i] = f_local;
        total_force = kerb_v2_add(total_force, f_local);
    }

    /* Stability assist: a yaw torque toward the steered path. */
    const double yaw_assist =
        kerb_assist_stability_torque(m, d->assists.stability, v_local.x, car->body.yaw_rate, car->steer_angle,
                                     st->friction_avg * d->assists.grip_multiplier * st->surface_grip_avg, h);
    total_torque += yaw_assist;

    total_force = kerb_v2_add(total_force, res_local);
    /* Filtered acceleration drives the load transfer (suspension lag). */
    const kerb_vec2 acc = kerb_v2_scale(total_force, 1.0 / bd->mass);
    const double blend = kerb_min(1.0, h / bd->load_transfer_time);
    car->acceleration_local.x += blend * (acc.x - car->acceleration_local.x);
    car->acceleration_local.y += blend * (acc.y - car->acceleration_local.y);

    /* World axes at the middle of the step: the car turns while the forces
     * act, and their mean direction is the mid-step heading (the yaw rate
     * after this step's torque, as the integrator turns the car with it).
     * Taking the start's heading instead tilts a cornering force forward by
     * half a step's turn, a spurious thrust of m v omega^2 h / 2 that made
     * a car in a steady turn faster at coarse steps. */
    double turn_s_mid, turn_c_mid;
    kerb_sincos(0.5 * h * (car->body.yaw_rate + h * total_torque / bd->yaw_inertia), &turn_s_mid, &turn_c_mid);
    const double c_mid = c * turn_c_mid - s * turn_s_mid, s_mid = s * turn_c_mid + c * turn_s_mid;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        /* The patch turned the same way, so each force's moment stays the
         * one summed in car axes. */
        out->wheel_force[i] = kerb_v2_rotate(wheel_force_local[i], c_mid, s_mid);
        out->wheel_point[i] = kerb_v2_add(car->body.position, kerb_v2_rotate(m->wheel_offset[i], c_mid, s_mid));
    }
    out->resistance_force = kerb_v2_rotate(res_local, c_mid, s_mid);
    out->yaw_torque = yaw_assist;
    out->total_force = kerb_v2_rotate(total_force, c_mid, s_mid);
    out->total_torque = total_torque;
    car->time += h;
}

/* One step of the force model over h; advances the car's internal states and
 * writes the forces for the body (which the caller integrates). */
static void car_substep(kerb_car *car, const kerb_car_input *raw, const kerb_surface_contact *surf, double h,
                        int telemetry, kerb_car_forces *out) {
    kerb_substep st;
    kerb_substep_begin(car, raw, surf, h, telemetry, &st);
    kerb_wheels_solve(st.wi, &st.par, st.wo, st.transfer);
    kerb_substep_settle_differential(&st);
    kerb_substep_end(car, &st, out);
}

kerb_result kerb_car_forces_check(const kerb_car *car, const kerb_body_state *body, const kerb_car_input *input,
                                  const kerb_surface_contact *surfaces, double dt, const kerb_car_forces *out) {
    kerb_result r = check_common(car, input, dt);
    if (r != KERB_OK) return r;
    if (!body || !out) return KERB_ERROR_NULL_ARGUMENT;
    if ((r = check_body(body)) != KERB_OK) return r;
    return check_surfaces(surfaces);
}

kerb_result kerb_car_forces_outcome(const kerb_car *car, const kerb_car_forces *f) {
    /* A body state that is finite but absurd (say 1e160 m/s) can still
     * overflow the forces: refuse it rather than store NaN. */
    if (!kerb_is_finite(f->total_force.x) || !kerb_is_finite(f->total_force.y) || !kerb_is_finite(f->total_torque) ||
        !car_state_finite(car))
        return KERB_ERROR_INVALID_STATE;
    return KERB_OK;
}

kerb_result kerb_car_compute_forces(kerb_car *car, const kerb_body_state *body, const kerb_car_input *input,
                                    const kerb_surface_contact *surfaces, double dt, kerb_car_forces *out) {
    const kerb_result r = kerb_car_forces_check(car, body, input, surfaces, dt, out);
    if (r != KERB_OK) return r;
    /* Stepped in place; the copy puts the car back if the step fails. */
    const kerb_car before = *car;
    car->body = *body;
    kerb_car_forces f;
    car_substep(car, input, surfaces, dt, 1, &f);
    if (kerb_car_forces_outcome(car, &f) != KERB_OK) {
        *car = before;
        return KERB_ERROR_INVALID_STATE;
    }
    *out = f;
    return KERB_OK;
}

kerb_result kerb_car_step_check(const kerb_car *car, const kerb_car_input *input, const kerb_surface_contact *surfaces,
                                double dt) {
    const kerb_result r = check_common(car, input, dt);
    return r != KERB_OK ? r : check_surfaces(surfaces);
}

int kerb_car_substeps(const kerb_car *car, double dt) {
    /* Equal sub-steps no longer than max_substep: the same dt always splits
     * the same way, so runs stay bit-identical. */
    const int n = (int)ceil(dt / car->model->def.max_substep - 1e-9);
    return n < 1 ? 1 : n;
}

kerb_result kerb_car_step_outcome(const kerb_car *car) {
    return check_body(&car->body) == KERB_OK && car_state_finite(car) ? KERB_OK : KERB_ERROR_INVALID_STATE;
}

kerb_result kerb_car_step_on(kerb_car *car, const kerb_car_input *input, const kerb_surface_contact *surfaces,
                             double dt) {
    const kerb_result r = kerb_car_step_check(car, input, surfaces, dt);
    if (r != KERB_OK) return r;
    const kerb_car_def *d = &car->model->def;
    const int n = kerb_car_substeps(car, dt);
    const double h = dt / n;
    /* Stepped in place; the copy puts the car back if the step fails. */
    const kerb_car before = *car;
    for (int i = 0; i < n; ++i) {
        kerb_car_forces f;
        car_substep(car, input, surfaces, h, i == n - 1, &f);
        kerb_body_integrate(&car->body, d->body.mass, d->body.yaw_inertia, f.total_force, f.total_torque, h);
    }
    if (kerb_car_step_outcome(car) != KERB_OK) {
        *car = before;
        return KERB_ERROR_INVALID_STATE;
    }
    return KERB_OK;
}

kerb_result kerb_car_step(kerb_car *car, const kerb_car_input *input, double dt) {
    return kerb_car_step_on(car, input, NULL, dt);
}

kerb_vec2 kerb_car_wheel_position(const kerb_car *car, int wheel) {
    if (!car_ok(car) || wheel < 0 || wheel >= KERB_WHEEL_COUNT) return kerb_v2(0.0, 0.0);
    const kerb_vec2 r = car->model->wheel_offset[wheel];
    double c, s;
    kerb_sincos(car->body.heading, &s, &c);
    return kerb_v2_add(car->body.position, kerb_v2_rotate(r, c, s));
}

double kerb_car_speed(const kerb_car *car) { return car ? kerb_v2_length(car->body.velocity) : 0.0; }

kerb_vec2 kerb_car_local_velocity(const kerb_car *car) {
    if (!car) return kerb_v2(0.0, 0.0);
    double c, s;
    kerb_sincos(car->body.heading, &s, &c);
    return kerb_v2_unrotate(car->body.velocity, c, s);
}

double kerb_car_sideslip(const kerb_car *car) {
    const kerb_vec2 v = kerb_car_local_velocity(car);
    if (v.x == 0.0 && v.y == 0.0) return 0.0;
    return kerb_atan2(v.y, v.x);
}

static uint64_t fnv(uint64_t h, const void *data, size_t n) {
    const unsigned char *p = (const unsigned char *)data;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

uint64_t kerb_car_checksum(const kerb_car *car) {
    uint64_t h = 14695981039346656037ull;
    if (!car) return h;
    /* Field by field (no padding bytes): everything the next step reads. */
    h = fnv(h, &car->body, sizeof car->body);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_wheel_state *w = &car->wheels[i];
        const double fields[] = {w->spin,         w->rotation,     w->steer_angle,  w->load,
                                 w->slip_ratio,   w->slip_angle,   w->force_long,   w->force_lat,
                                 w->drive_torque, w->brake_torque, w->surface_grip, w->surface_rolling};
        h = fnv(h, fields, sizeof fields);
        h = fnv(h, &w->locked, sizeof w->locked);
    }
    const double scalars[] = {car->engine_rpm,  car->engine_torque,        car->clutch_slip,          car->shift_timer,
                              car->steer_angle, car->acceleration_local.x, car->acceleration_local.y, car->time};
    h = fnv(h, scalars, sizeof scalars);
    h = fnv(h, &car->gear, sizeof car->gear);
    h = fnv(h, car->differential_slip, sizeof car->differential_slip);
    h = fnv(h, &car->target_gear, sizeof car->target_gear);
    return h;
}
