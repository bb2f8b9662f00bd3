/* Driveline: clutch and engine coupling, drive torque at the wheels, wheel
 * spin against the tyre's reaction and the brakes, differential (seed 2.1-2.3). */
#include <string.h>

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

/* What one wheel brings to the solve: its spin after drive torque and
 * brakes, and its tyre's stiffness at the slip it has now. */
typedef struct wheel_prep {
    double spin;       /* after drive torque and brakes (rad/s) */
    double reserve;    /* brake torque left over on a held wheel (N*m) */
    int held;          /* held still by its brake */
    double vden;       /* |v_long| floored (m/s) */
    double tan_alpha0; /* tangent of the slip angle now */
    double stiff_long, stiff_lat; /* secant stiffness (N per m/s of slip) */
    double mu_n;       /* friction times load (N) */
} wheel_prep;

static void wheel_prepare(const kerb_wheel_solve_in *in, double h, wheel_prep *p) {
    const double I = in->inertia, R = in->tyre->radius;

    /* 1. Drive torque spins the wheel up (seed 2.3). */
    double spin = in->spin + h * in->drive_torque / I;

    /* 2. Brakes are friction: they slow the wheel toward zero but never past
     *    it. If they can stop it this step, the wheel is held and the brake
     *    keeps `reserve` of its torque to resist the tyre. */
    const double brake_dw = h * in->brake_torque / I;
    p->held = 0;
    p->reserve = 0.0;
    if (fabs(spin) <= brake_dw && in->brake_torque > 0.0) {
        p->reserve = in->brake_torque - fabs(spin) * I / h;
        spin = 0.0;
        p->held = 1;
    } else {
        spin -= kerb_sign(spin) * brake_dw;
    }
    p->spin = spin;

    /* 3. The tyre's secant stiffness K = curve force / slip at the slip the
     *    wheel has now, evaluated a hair away from zero so that at zero slip
     *    it is the curve's initial slope. */
    p->vden = kerb_max(fabs(in->v_long0), KERB_SLIP_SPEED_FLOOR);
    const double kappa0 = (in->spin * R - in->v_long0) / p->vden;
    p->tan_alpha0 = in->v_lat0 / p->vden;
    const double eps_k = 1e-4 * in->peak_ratio, eps_a = 1e-4 * in->tan_peak_angle;
    const double ke = fabs(kappa0) > eps_k ? kappa0 : (kappa0 < 0.0 ? -eps_k : eps_k);
    const double ae = fabs(p->tan_alpha0) > eps_a ? p->tan_alpha0 : (p->tan_alpha0 < 0.0 ? -eps_a : eps_a);
    const kerb_vec2 f0 = kerb_tyre_force_combined_tan(in->tyre, ke, ae, in->load, in->friction_scale,
                                                      in->peak_ratio, in->tan_peak_angle);
    p->stiff_long = f0.x / (ke * p->vden);
    p->stiff_lat = -f0.y / (ae * p->vden);
    p->mu_n = kerb_tyre_effective_friction(in->tyre, in->load, in->friction_scale) * in->load;
}

#define N_FORCES (2 * KERB_WHEEL_COUNT)

/* Solves the symmetric positive-definite system m x = b in place
 * (Cholesky; m is overwritten by its factor). */
static void solve_spd(double m[N_FORCES][N_FORCES], double b[N_FORCES]) {
    for (int j = 0; j < N_FORCES; ++j) {
        double d = m[j][j];
        for (int k = 0; k < j; ++k) d -= m[j][k] * m[j][k];
        d = sqrt(kerb_max(d, 1e-300));
        m[j][j] = d;
        for (int i = j + 1; i < N_FORCES; ++i) {
            double v = m[i][j];
            for (int k = 0; k < j; ++k) v -= m[i][k] * m[j][k];
            m[i][j] = v / d;
        }
    }
    for (int i = 0; i < N_FORCES; ++i) {
        double v = b[i];
        for (int k = 0; k < i; ++k) v -= m[i][k] * b[k];
        b[i] = v / m[i][i];
    }
    for (int i = N_FORCES - 1; i >= 0; --i) {
        double v = b[i];
        for (int k = i + 1; k < N_FORCES; ++k) v -= m[k][i] * b[k];
        b[i] = v / m[i][i];
    }
}

void kerb_wheels_solve(const kerb_wheel_solve_in in[KERB_WHEEL_COUNT], const kerb_wheels_params *par,
                       kerb_wheel_solve_out out[KERB_WHEEL_COUNT], double transfer[2]) {
    const double h = par->h;
    wheel_prep p[KERB_WHEEL_COUNT];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) wheel_prepare(&in[i], h, &p[i]);

    /* An axle with a locked differential turns as one: both wheels share a
     * spin (their inertia-weighted mean), unless a brake holds one. */
    int shared[2];
    for (int a = 0; a < 2; ++a) {
        shared[a] = par->axle_locked[a] && !p[2 * a].held && !p[2 * a + 1].held;
        if (shared[a]) {
            const double i0 = in[2 * a].inertia, i1 = in[2 * a + 1].inertia;
            const double spin = (p[2 * a].spin * i0 + p[2 * a + 1].spin * i1) / (i0 + i1);
            p[2 * a].spin = p[2 * a + 1].spin = spin;
        }
    }

    /* Unknowns: each wheel's force along (2i) and across (2i+1) itself. Each
     * force is its tyre's stiffness times the slip velocity at the step's end:
     *   F = K * (s - A F),
     * where s is the slip before the tyre forces act (the wheel's spin minus
     * the patch's predicted velocity along the wheel, or minus its sideways
     * velocity) and A F how all four forces change every slip over the step,
     * through the body (mass and yaw inertia) and the wheels' own spin. So
     * (1/K + A) F = s, a symmetric positive-definite 8 x 8 system solved
     * exactly. The result equals the tyre curve at steady slip, cannot push
     * any slip past zero (no jitter at rest, stable at 60 Hz), acts as the
     * rolling constraint when the tyres are stiff compared with the step (low
     * speed, where the car follows its wheels), and needs no guess about how
     * the four tyres share the body's response. */
    double dir[N_FORCES][2], arm[N_FORCES], m[N_FORCES][N_FORCES], f[N_FORCES], slip[N_FORCES];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_vec2 r = in[i].offset;
        const double c = in[i].cos_steer, sn = in[i].sin_steer;
        dir[2 * i][0] = c;
        dir[2 * i][1] = sn;
        dir[2 * i + 1][0] = -sn;
        dir[2 * i + 1][1] = c;
        for (int k = 2 * i; k <= 2 * i + 1; ++k) arm[k] = r.x * dir[k][1] - r.y * dir[k][0];
        slip[2 * i] = p[i].spin * in[i].tyre->radius - in[i].v_long;
        slip[2 * i + 1] = -in[i].v_lat;
    }
    for (int k = 0; k < N_FORCES; ++k)
        for (int l = 0; l < N_FORCES; ++l)
            m[k][l] = h * ((dir[k][0] * dir[l][0] + dir[k][1] * dir[l][1]) / par->mass +
                           arm[k] * arm[l] / par->yaw_inertia);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        if (p[i].held) continue; /* a held wheel does not turn */
        const int a = i / 2;
        const double R = in[i].tyre->radius;
        if (shared[a]) {
            const double inertia = in[2 * a].inertia + in[2 * a + 1].inertia;
            m[2 * i][4 * a] += h * R * in[2 * a].tyre->radius / inertia;
            m[2 * i][4 * a + 2] += h * R * in[2 * a + 1].tyre->radius / inertia;
        } else {
            m[2 * i][2 * i] += h * R * R / in[i].inertia;
        }
    }
    double a_f[N_FORCES];
    double compliance[N_FORCES][N_FORCES];
    memcpy(compliance, m, sizeof m);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        /* A tyre without stiffness (a lifted wheel) gets a huge compliance:
         * its force comes out zero. */
        m[2 * i][2 * i] += 1.0 / kerb_max(p[i].stiff_long, 1e-9);
        m[2 * i + 1][2 * i + 1] += 1.0 / kerb_max(p[i].stiff_lat, 1e-9);
    }
    memcpy(f, slip, sizeof f);
    solve_spd(m, f);

    /* The friction ellipse bounds each tyre's force (combined slip). */
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const double mag = sqrt(f[2 * i] * f[2 * i] + f[2 * i + 1] * f[2 * i + 1]);
        if (mag > p[i].mu_n) {
            const double sc = p[i].mu_n / mag;
            f[2 * i] *= sc;
            f[2 * i + 1] *= sc;
        }
    }
    for (int k = 0; k < N_FORCES; ++k) {
        double v = 0.0;
        for (int l = 0; l < N_FORCES; ++l) v += compliance[k][l] * f[l];
        a_f[k] = v;
    }

    /* 4. The tyres' reaction torque -F*R on the wheels (seed 2.3). A held
     *    wheel stays held while its brake's reserve covers it. */
    for (int a = 0; a < 2; ++a) {
        transfer[a] = 0.0;
        if (shared[a]) {
            const double R0 = in[2 * a].tyre->radius, R1 = in[2 * a + 1].tyre->radius;
            const double inertia = in[2 * a].inertia + in[2 * a + 1].inertia;
            const double spin = p[2 * a].spin - h * (R0 * f[4 * a] + R1 * f[4 * a + 2]) / inertia;
            out[2 * a].spin = out[2 * a + 1].spin = spin;
            out[2 * a].held = out[2 * a + 1].held = 0;
            /* The torque the differential moves to the left wheel. */
            transfer[a] = 0.5 * (R0 * f[4 * a] - R1 * f[4 * a + 2]);
            continue;
        }
        for (int i = 2 * a; i <= 2 * a + 1; ++i) {
            const double R = in[i].tyre->radius, I = in[i].inertia;
            double spin = p[i].spin;
            int held = p[i].held;
            if (held) {
                const double tyre_torque = -f[2 * i] * R;
                if (fabs(tyre_torque) > p[i].reserve) {
                    spin = h * (tyre_torque - kerb_sign(tyre_torque) * p[i].reserve) / I;
                    held = 0;
                }
            } else {
                spin -= h * f[2 * i] * R / I;
            }
            out[i].spin = spin;
            out[i].held = held;
        }
    }
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        out[i].force_long = f[2 * i];
        out[i].force_lat = f[2 * i + 1];
        /* Slip ratio after the step, for telemetry and the assists. */
        out[i].slip_ratio = (slip[2 * i] - a_f[2 * i]) / p[i].vden;
        out[i].slip_angle = in[i].telemetry ? atan(p[i].tan_alpha0) : 0.0;
    }
}
