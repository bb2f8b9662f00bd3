/* Driveline: clutch and engine coupling, drive torque at the wheels, wheel
 * spin against the tyre's reaction and the brakes, differential (seed 2.1-2.3). */
#include "kerb_internal.h"

void kerb_driveline_engine(const kerb_car_model *model, int gear, int engaged, double driven_spin,
                           double throttle, double engine_rpm, double h, kerb_engine_coupling *out) {
    const kerb_engine_def *e = &model->def.engine;
    const kerb_gearbox_def *g = &model->def.gearbox;
    const double ratio = kerb_gearbox_ratio(g, gear) * g->final_drive_ratio;
    throttle = kerb_clamp(throttle, 0.0, 1.0);

    if (!engaged || ratio == 0.0) {
        /* Neutral or mid-shift: the engine revs freely against its own inertia. */
        const double torque = kerb_engine_torque(e, engine_rpm, throttle);
        double rpm = engine_rpm + h * torque / e->inertia * KERB_RPM_PER_RAD_S;
        out->rpm = kerb_clamp(rpm, e->idle_rpm, e->limiter_rpm);
        out->engine_torque = torque;
        out->axle_torque = 0.0;
        out->clutch_slip = 1.0;
        out->reflected_inertia = 0.0;
        return;
    }

    /* Engine speed the wheels impose through the closed clutch (seed 2.1). */
    const double wheel_rpm = driven_spin * ratio * KERB_RPM_PER_RAD_S;
    /* Below this the clutch slips: the driver feeds it in at a speed that
     * rises with the throttle, so a launch from rest works and the engine
     * never stalls below idle. */
    const double slip_rpm = e->idle_rpm + throttle * (e->launch_rpm - e->idle_rpm);
    double torque;
    if (wheel_rpm >= slip_rpm) {
        out->rpm = wheel_rpm;
        torque = kerb_engine_torque(e, wheel_rpm, throttle);
        out->clutch_slip = 0.0;
        /* A locked clutch adds the engine's inertia at the wheels: I * ratio^2. */
        out->reflected_inertia = e->inertia * ratio * ratio;
    } else {
        out->rpm = slip_rpm;
        /* A slipping clutch can only pass torque from the faster side (the
         * engine) to the slower: never engine braking, so no creep or stall. */
        torque = kerb_max(0.0, kerb_engine_torque(e, slip_rpm, throttle));
        out->clutch_slip = 1.0;
        out->reflected_inertia = 0.0;
    }
    out->engine_torque = torque;
    out->axle_torque = torque * ratio * g->efficiency;
}

void kerb_wheel_solve(const kerb_wheel_solve_in *in, kerb_wheel_solve_out *out) {
    const double h = in->h, I = in->inertia, R = in->tyre->radius;

    /* 1. Drive torque spins the wheel up (seed 2.3). */
    double spin = in->spin + h * in->drive_torque / I;

    /* 2. Brakes are friction: they slow the wheel toward zero but never past
     *    it. If they can stop it this step, the wheel is held (locked) and the
     *    brake keeps `reserve` of its torque to resist the tyre. */
    const double brake_dw = h * in->brake_torque / I;
    int locked = 0;
    double reserve = 0.0;
    if (fabs(spin) <= brake_dw && in->brake_torque > 0.0) {
        reserve = in->brake_torque - fabs(spin) * I / h;
        spin = 0.0;
        locked = 1;
    } else {
        spin -= kerb_sign(spin) * brake_dw;
    }

    /* 3. Tyre force, implicitly. The force is F = K * s, with s the slip
     *    velocity (w*R - v) and K the tyre's secant stiffness at the slip the
     *    wheel had at the start of the step (curve force / slip). Applying F
     *    for h changes the slip by -k*F, where k = h * (R^2/I + 1/m) is the
     *    step's compliance (wheel and body both respond). Solving
     *    F = K * (s_pred - k*F) gives F = K s_pred / (1 + K k): it equals the
     *    curve at steady slip, can never overshoot the slip past zero (so no
     *    jitter at standstill and no instability at 60 Hz), and becomes the
     *    rolling constraint when the tyre is stiff relative to the step. */
    const double vden = kerb_max(fabs(in->v_long), KERB_SLIP_SPEED_FLOOR);
    const double slip_long0 = in->spin * R - in->v_long;
    const double slip_long = spin * R - in->v_long;
    const double kappa0 = slip_long0 / vden;
    const double tan_alpha0 = in->v_lat / vden;

    /* Evaluate the curve a hair away from zero so the secant is the curve's
     * initial slope there. */
    const double eps_k = 1e-4 * in->peak_ratio, eps_a = 1e-4 * in->tan_peak_angle;
    const double ke = fabs(kappa0) > eps_k ? kappa0 : (kappa0 < 0.0 ? -eps_k : eps_k);
    const double ae = fabs(tan_alpha0) > eps_a ? tan_alpha0 : (tan_alpha0 < 0.0 ? -eps_a : eps_a);
    const kerb_vec2 f0 = kerb_tyre_force_combined_tan(in->tyre, ke, ae, in->load, in->friction_scale,
                                                      in->peak_ratio, in->tan_peak_angle);
    const double stiff_long = f0.x / (ke * vden);  /* N per m/s of slip, >= 0 */
    const double stiff_lat = -f0.y / (ae * vden);  /* N per m/s of side velocity, >= 0 */

    const double k_long = h * (1.0 / in->mass_share + (locked ? 0.0 : R * R / I));
    const double k_lat = h / in->mass_share_lat;
    double fx = stiff_long * slip_long / (1.0 + stiff_long * k_long);
    double fy = -stiff_lat * in->v_lat / (1.0 + stiff_lat * k_lat);

    /* The friction ellipse bounds the sum (combined slip). */
    const double mu_n = kerb_tyre_effective_friction(in->tyre, in->load, in->friction_scale) * in->load;
    const double mag = sqrt(fx * fx + fy * fy);
    if (mag > mu_n) {
        const double s = mu_n / mag;
        fx *= s;
        fy *= s;
    }

    /* 4. The tyre's reaction torque -F*R on the wheel (seed 2.3). A held wheel
     *    stays held while the brake's reserve covers it. */
    if (locked) {
        const double tyre_torque = -fx * R;
        if (fabs(tyre_torque) > reserve) {
            spin = h * (tyre_torque - kerb_sign(tyre_torque) * reserve) / I;
            locked = 0;
        }
    } else {
        spin -= h * fx * R / I;
    }

    out->spin = spin;
    out->force_long = fx;
    out->force_lat = fy;
    /* Slip after the step, for telemetry and the assists. */
    out->slip_ratio = (slip_long - k_long * fx) / vden;
    out->slip_angle = in->telemetry ? atan(tan_alpha0) : 0.0;
    out->locked = locked;
}

void kerb_differential_couple(kerb_differential_type type, double lsd_max_torque, double inertia,
                              double h, double *spin_left, double *spin_right) {
    if (type == KERB_DIFF_OPEN) return; /* equal torque already; spins are free */
    /* Torque that would equalise both spins within this step. */
    double transfer = 0.5 * inertia * (*spin_left - *spin_right) / h;
    if (type == KERB_DIFF_LIMITED_SLIP) transfer = kerb_clamp(transfer, -lsd_max_torque, lsd_max_torque);
    *spin_left -= h * transfer / inertia;
    *spin_right += h * transfer / inertia;
}
