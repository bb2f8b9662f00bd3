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
#define MAX_RANK 5 /* body x, y, yaw, and one shared spin per axle */

/* Solves the symmetric positive-definite r x r system c z = b in place
 * (Cholesky, r <= MAX_RANK; c is overwritten). */
static void solve_small_spd(int r, double c[MAX_RANK][MAX_RANK], double b[MAX_RANK]) {
    for (int j = 0; j < r; ++j) {
        double d = c[j][j];
        for (int k = 0; k < j; ++k) d -= c[j][k] * c[j][k];
        d = sqrt(kerb_max(d, 1e-300));
        c[j][j] = d;
        for (int i = j + 1; i < r; ++i) {
            double v = c[i][j];
            for (int k = 0; k < j; ++k) v -= c[i][k] * c[j][k];
            c[i][j] = v / d;
        }
    }
    for (int i = 0; i < r; ++i) {
        double v = b[i];
        for (int k = 0; k < i; ++k) v -= c[i][k] * b[k];
        b[i] = v / c[i][i];
    }
    for (int i = r - 1; i >= 0; --i) {
        double v = b[i];
        for (int k = i + 1; k < r; ++k) v -= c[k][i] * b[k];
        b[i] = v / c[i][i];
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
    /* The compliance A is a diagonal (each free wheel's own spin, h R^2 / I)
     * plus a few rank-one terms: the body's two translations (h / m), its
     * yaw (h / I_z) and each shared axle spin. So (1/K + A) = D + U W U^T
     * with D diagonal and U only 8 x r (r <= 5), and the Woodbury identity
     * solves it through an r x r system: cheap, and exact. */
    double u[MAX_RANK][N_FORCES], w[MAX_RANK], diag[N_FORCES], spin_c[N_FORCES], f[N_FORCES], slip[N_FORCES];
    int rank = 3;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_vec2 r = in[i].offset;
        const double c = in[i].cos_steer, sn = in[i].sin_steer;
        const int kl = 2 * i, kt = 2 * i + 1; /* along and across the wheel */
        u[0][kl] = c;
        u[1][kl] = sn;
        u[0][kt] = -sn;
        u[1][kt] = c;
        u[2][kl] = r.x * sn - r.y * c; /* moment arm of a unit force along the wheel */
        u[2][kt] = r.x * c + r.y * sn;
        slip[kl] = p[i].spin * in[i].tyre->radius - in[i].v_long;
        slip[kt] = -in[i].v_lat;
        const double R = in[i].tyre->radius;
        spin_c[kl] = (p[i].held || shared[i / 2]) ? 0.0 : h * R * R / in[i].inertia;
        spin_c[kt] = 0.0;
        /* A tyre without stiffness (a lifted wheel) gets a huge compliance:
         * its force comes out zero. */
        diag[kl] = 1.0 / kerb_max(p[i].stiff_long, 1e-9) + spin_c[kl];
        diag[kt] = 1.0 / kerb_max(p[i].stiff_lat, 1e-9);
    }
    w[0] = w[1] = h / par->mass;
    w[2] = h / par->yaw_inertia;
    for (int a = 0; a < 2; ++a) {
        if (!shared[a]) continue;
        for (int k = 0; k < N_FORCES; ++k) u[rank][k] = 0.0;
        u[rank][4 * a] = in[2 * a].tyre->radius;
        u[rank][4 * a + 2] = in[2 * a + 1].tyre->radius;
        w[rank] = h / (in[2 * a].inertia + in[2 * a + 1].inertia);
        ++rank;
    }
    /* y = D^-1 s;  c = W^-1 + U^T D^-1 U;  z = c^-1 U^T y;  F = y - D^-1 U z. */
    double inv_d[N_FORCES], y[N_FORCES], cm[MAX_RANK][MAX_RANK], z[MAX_RANK];
    for (int k = 0; k < N_FORCES; ++k) {
        inv_d[k] = 1.0 / diag[k];
        y[k] = slip[k] * inv_d[k];
    }
    for (int a = 0; a < rank; ++a) {
        for (int b2 = 0; b2 <= a; ++b2) {
            double v = 0.0;
            for (int k = 0; k < N_FORCES; ++k) v += u[a][k] * inv_d[k] * u[b2][k];
            cm[a][b2] = cm[b2][a] = v;
        }
        cm[a][a] += 1.0 / w[a];
        double v = 0.0;
        for (int k = 0; k < N_FORCES; ++k) v += u[a][k] * y[k];
        z[a] = v;
    }
    solve_small_spd(rank, cm, z);
    for (int k = 0; k < N_FORCES; ++k) {
        double v = 0.0;
        for (int a = 0; a < rank; ++a) v += u[a][k] * z[a];
        f[k] = y[k] - inv_d[k] * v;
    }

    /* The friction ellipse bounds each tyre's force (combined slip). */
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const double mag = sqrt(f[2 * i] * f[2 * i] + f[2 * i + 1] * f[2 * i + 1]);
        if (mag > p[i].mu_n) {
            const double sc = p[i].mu_n / mag;
            f[2 * i] *= sc;
            f[2 * i + 1] *= sc;
        }
    }
    /* How much the (bounded) forces change each slip: A F. */
    double a_f[N_FORCES], uf[MAX_RANK];
    for (int a = 0; a < rank; ++a) {
        double v = 0.0;
        for (int k = 0; k < N_FORCES; ++k) v += u[a][k] * f[k];
        uf[a] = w[a] * v;
    }
    for (int k = 0; k < N_FORCES; ++k) {
        double v = spin_c[k] * f[k];
        for (int a = 0; a < rank; ++a) v += u[a][k] * uf[a];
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
