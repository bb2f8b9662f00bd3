/* The wheel solve of driveline.c for several cars at once, one car per SIMD
 * lane; lanes_avx512.c and lanes_avx2.c build it at KERB_LANES 8 and 4.
 * Every car of a call has the same structure (the same axles locked, the
 * same driven wheels, the engine coupled or not, the seed's simple tyre
 * curve); which spins their brakes hold may differ, since held spins keep
 * their place in the layout. It follows kerb_wheels_solve() operation for
 * operation, so each lane's result is that function's, bit for bit
 * (test_batch checks it). */
#include "kerb_batch.h"

/* Built only through lanes_avx512.c and lanes_avx2.c, which set KERB_LANES. */
#ifdef KERB_LANES

#include <stddef.h>

#include "kerb_internal.h"
#include "kerb_lanes.h"

#define N_FORCES (2 * KERB_WHEEL_COUNT)
#define MAX_RANK 6

KERB_LANES_INLINE vd gather_substeps(kerb_substep *const st[], size_t offset) {
    return kerb_vgather((const void *const *)st, offset);
}
#define SUBSTEP_FIELD(field) offsetof(kerb_substep, field)
#define WHEEL_FIELD(i, field) \
    (offsetof(kerb_substep, wi) + (size_t)(i) * sizeof(kerb_wheel_solve_in) + offsetof(kerb_wheel_solve_in, field))

/* kerb_tyre_simple_shape(s, slide) / s, 0 where s is not positive, as
 * kerb_tyre_secant() has it for the simple curve. */
KERB_LANES_INLINE vd simple_secant(vd sx, vd sy, vd slide) {
    const vd zero = kerb_vsplat(0.0), one = kerb_vsplat(1.0);
    const vd s = kerb_vsqrt(sx * sx + sy * sy);
    const vd inv_s = one / s;
    const vd x = kerb_vabs(s);
    const vm rising = x <= one;
    vd shape = x * (2.0 - x);
    if (~kerb_vbits(rising) & ((1u << KERB_LANES) - 1u)) { /* past the peak in some lane: divide only then */
        const vd d = x - 1.0;
        shape = kerb_vsel(rising, shape, slide + (1.0 - slide) / (1.0 + 0.5 * d * d));
    }
    return kerb_vsel(s > zero, shape * inv_s, zero);
}

/* The spins' degrees of freedom, as driveline.c's spin_dofs: the layout is
 * the same in every lane, the values (and which spins are held) differ. */
typedef struct lane_dofs {
    int count;
    int of_wheel[KERB_WHEEL_COUNT];
    int shared[2]; /* the axle's wheels are one dof */
    int driven[KERB_WHEEL_COUNT]; /* per dof: its drive weight is positive */
    vd inertia[KERB_WHEEL_COUNT], inv_inertia[KERB_WHEEL_COUNT], weight[KERB_WHEEL_COUNT], g[KERB_WHEEL_COUNT];
    vd wheels_inertia[KERB_WHEEL_COUNT];
    vd beta;
    int engine_row; /* beta > 0: the engine couples several dofs */
} lane_dofs;

KERB_LANES_INLINE void apply_inverse(const lane_dofs *d, const vd *q, vd *x) {
    vd gq = kerb_vsplat(0.0);
    for (int k = 0; k < d->count; ++k) gq += d->g[k] * q[k];
    for (int k = 0; k < d->count; ++k) x[k] = q[k] * d->inv_inertia[k] - d->beta * d->g[k] * gq;
}

/* solve_small() of driveline.c in lanes; positive[j]: row j's weight is. */
KERB_LANES_INLINE void solve_small(int r, vd c[MAX_RANK][MAX_RANK], vd b[MAX_RANK], const vd w[MAX_RANK],
                                   const int positive[MAX_RANK]) {
    vd d[MAX_RANK];
    for (int j = 0; j < r; ++j) {
        vd dj = c[j][j];
        for (int k = 0; k < j; ++k) dj -= c[j][k] * c[j][k] * d[k];
        const vd floor = 1.0 / w[j];
        if (positive[j]) d[j] = kerb_vmax(dj, floor);
        else d[j] = kerb_vmin(kerb_vmax(dj, floor), 1e-12 * floor);
        const vd inv = 1.0 / d[j];
        for (int i = j + 1; i < r; ++i) {
            vd v = c[i][j];
            for (int k = 0; k < j; ++k) v -= c[i][k] * c[j][k] * d[k];
            c[i][j] = v * inv;
        }
    }
    for (int i = 1; i < r; ++i)
        for (int k = 0; k < i; ++k) b[i] -= c[i][k] * b[k];
    for (int i = 0; i < r; ++i) b[i] /= d[i];
    for (int i = r - 2; i >= 0; --i)
        for (int k = i + 1; k < r; ++k) b[i] -= c[k][i] * b[k];
}

KERB_LANES_TARGETS
void KERB_LANES_NAME(kerb_wheels_solve_lanes)(kerb_substep *const st[], int count) {
    const vd zero = kerb_vsplat(0.0);
    const vd h = gather_substeps(st, SUBSTEP_FIELD(par.h));
    const vd engine_inertia = gather_substeps(st, SUBSTEP_FIELD(par.engine_inertia));
    vd radius[KERB_WHEEL_COUNT], inertia[KERB_WHEEL_COUNT], weight[KERB_WHEEL_COUNT], spin0[KERB_WHEEL_COUNT];
    vd inv_vden[KERB_WHEEL_COUNT], tan_alpha0[KERB_WHEEL_COUNT], stiff_long[KERB_WHEEL_COUNT],
        stiff_lat[KERB_WHEEL_COUNT], mu_n[KERB_WHEEL_COUNT], sx0[KERB_WHEEL_COUNT], slide[KERB_WHEEL_COUNT];
    vd inv_peak_ratio[KERB_WHEEL_COUNT], inv_tan_peak_angle[KERB_WHEEL_COUNT];

    /* The tyres' secant stiffness at the slip they have now (tyre_prepare). */
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
#define RADIUS_LANE(l) st[l]->wi[i].tyre->radius
#define SLIDE_LANE(l) st[l]->wi[i].tyre->slide_friction_ratio
        radius[i] = (vd){KERB_EACH_LANE(RADIUS_LANE)};
        slide[i] = (vd){KERB_EACH_LANE(SLIDE_LANE)};
#undef RADIUS_LANE
#undef SLIDE_LANE
        inertia[i] = gather_substeps(st, WHEEL_FIELD(i, inertia));
        weight[i] = gather_substeps(st, WHEEL_FIELD(i, drive_weight));
        spin0[i] = gather_substeps(st, WHEEL_FIELD(i, spin));
        inv_peak_ratio[i] = gather_substeps(st, WHEEL_FIELD(i, inv_peak_ratio));
        inv_tan_peak_angle[i] = gather_substeps(st, WHEEL_FIELD(i, inv_tan_peak_angle));
        mu_n[i] = gather_substeps(st, WHEEL_FIELD(i, mu_n));
        const vd v_long0 = gather_substeps(st, WHEEL_FIELD(i, v_long0)), v_lat0 = gather_substeps(st, WHEEL_FIELD(i, v_lat0));
        const vd load = gather_substeps(st, WHEEL_FIELD(i, load));
        inv_vden[i] = 1.0 / kerb_vmax(kerb_vabs(v_long0), kerb_vsplat(KERB_SLIP_SPEED_FLOOR));
        const vd kappa0 = (spin0[i] * radius[i] - v_long0) * inv_vden[i];
        tan_alpha0[i] = v_lat0 * inv_vden[i];
        vd sx = kappa0 * inv_peak_ratio[i], sy = tan_alpha0[i] * inv_tan_peak_angle[i];
        const vd tiny = kerb_vsplat(1e-4), minus_tiny = kerb_vsplat(-1e-4);
        sx = kerb_vsel(kerb_vabs(sx) < tiny, kerb_vsel(sx < zero, minus_tiny, tiny), sx);
        sy = kerb_vsel(kerb_vabs(sy) < tiny, kerb_vsel(sy < zero, minus_tiny, tiny), sy);
        sx0[i] = sx;
        const vd g = simple_secant(sx, sy, slide[i]);
        const vd per_speed = kerb_vsel(load > zero, mu_n[i] * inv_vden[i], zero);
        stiff_long[i] = per_speed * g * inv_peak_ratio[i];
        stiff_lat[i] = per_speed * g * inv_tan_peak_angle[i];
    }

    /* 1. The spins as dofs (build_dofs, dofs_finish) and the drive torque. */
    const int key = kerb_wheels_lanes_key(st[0]);
    lane_dofs dofs;
    dofs.count = 0;
    for (int a = 0; a < 2; ++a) {
        const int i0 = 2 * a, i1 = 2 * a + 1;
        dofs.shared[a] = st[0]->par.axle_locked[a];
        if (dofs.shared[a]) {
            dofs.of_wheel[i0] = dofs.of_wheel[i1] = dofs.count;
            dofs.inertia[dofs.count] = dofs.wheels_inertia[dofs.count] = inertia[i0] + inertia[i1];
            dofs.weight[dofs.count] = weight[i0] + weight[i1];
            ++dofs.count;
            continue;
        }
        for (int i = i0; i <= i1; ++i) {
            dofs.of_wheel[i] = dofs.count;
            dofs.inertia[dofs.count] = dofs.wheels_inertia[dofs.count] = inertia[i];
            dofs.weight[dofs.count] = weight[i];
            ++dofs.count;
        }
    }
    int driven = 0, last = -1;
    for (int k = 0; k < dofs.count; ++k) {
        int weighted = 0;
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) weighted |= dofs.of_wheel[i] == k && (key >> (2 + i) & 1);
        dofs.driven[k] = weighted;
        if (weighted) {
            ++driven;
            last = k;
        }
    }
    vd coupled_inertia = engine_inertia;
    if (driven == 1) {
        dofs.inertia[last] += engine_inertia * dofs.weight[last] * dofs.weight[last];
        coupled_inertia = zero;
    }
    vd cg = zero;
    for (int k = 0; k < dofs.count; ++k) {
        dofs.inv_inertia[k] = 1.0 / dofs.inertia[k];
        dofs.g[k] = dofs.weight[k] * dofs.inv_inertia[k];
        cg += dofs.weight[k] * dofs.g[k];
    }
    dofs.engine_row = driven != 1 && (key >> 6 & 1);
    dofs.beta = dofs.engine_row ? coupled_inertia / (1.0 + coupled_inertia * cg) : zero;

    vd torque[KERB_WHEEL_COUNT] = {zero, zero, zero, zero}, dof_spin[KERB_WHEEL_COUNT] = {zero, zero, zero, zero};
    vd accel[KERB_WHEEL_COUNT], spin[KERB_WHEEL_COUNT], brake_torque[KERB_WHEEL_COUNT];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const int k = dofs.of_wheel[i];
        torque[k] += gather_substeps(st, WHEEL_FIELD(i, drive_torque));
        dof_spin[k] += spin0[i] * inertia[i] / dofs.wheels_inertia[k];
        brake_torque[i] = gather_substeps(st, WHEEL_FIELD(i, brake_torque));
    }
    apply_inverse(&dofs, torque, accel);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) spin[i] = dof_spin[dofs.of_wheel[i]] + h * accel[dofs.of_wheel[i]];

    /* 2. Every brake sliding, together through the coupled inertia
     *    (brakes_slide_together): it stands for every spin it does not stop
     *    or reverse within the step, unless one it does is coupled to the
     *    others through the engine. */
    vm braked = zero < zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) braked |= brake_torque[i] > zero;
    vd spin_braked[KERB_WHEEL_COUNT];
    vm alone[KERB_WHEEL_COUNT], coupled = zero < zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        spin_braked[i] = spin[i];
        alone[i] = coupled;
    }
    if (kerb_vbits(braked)) {
        vd brake[KERB_WHEEL_COUNT] = {zero, zero, zero, zero}, now[KERB_WHEEL_COUNT] = {zero, zero, zero, zero};
        vd brake_dof_torque[KERB_WHEEL_COUNT], change[KERB_WHEEL_COUNT];
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            brake[dofs.of_wheel[i]] += brake_torque[i];
            now[dofs.of_wheel[i]] = spin[i];
        }
        for (int k = 0; k < dofs.count; ++k) brake_dof_torque[k] = -kerb_vsign(now[k]) * brake[k];
        apply_inverse(&dofs, brake_dof_torque, change);
        for (int k = 0; k < dofs.count; ++k) {
            const vd next = now[k] + h * change[k];
            alone[k] = braked & (brake[k] > zero) & ((now[k] == zero) | (next * now[k] <= zero));
            coupled |= alone[k] & (dofs.beta > zero) & (dofs.g[k] != zero);
        }
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            const int k = dofs.of_wheel[i];
            spin_braked[i] = kerb_vsel(braked, now[k] + h * change[k], spin[i]);
        }
    }
    /*    The others are weighed alone, a locked axle as a whole, on the
     *    inertia the spin has with the engine attached (brake_spin). */
    vd braked_inertia[KERB_WHEEL_COUNT], hold_torque[KERB_WHEEL_COUNT], brake_of[KERB_WHEEL_COUNT],
        brake_inertia[KERB_WHEEL_COUNT], spin_alone[KERB_WHEEL_COUNT];
    vm held_alone[KERB_WHEEL_COUNT];
    for (int k = 0; k < dofs.count; ++k)
        braked_inertia[k] = 1.0 / (dofs.inv_inertia[k] - dofs.beta * dofs.g[k] * dofs.g[k]);
    for (int a = 0; a < 2; ++a) {
        const int i0 = 2 * a, i1 = 2 * a + 1;
        for (int i = i0; i <= i1; ++i) {
            const int k = dofs.of_wheel[i];
            if (dofs.shared[a] && i == i1) {
                brake_of[i1] = brake_of[i0];
                brake_inertia[i1] = brake_inertia[i0];
                hold_torque[i1] = hold_torque[i0];
                spin_alone[i1] = spin_alone[i0];
                continue;
            }
            brake_of[i] = dofs.shared[a] ? brake_torque[i0] + brake_torque[i1] : brake_torque[i];
            brake_inertia[i] = braked_inertia[k];
            const vd brake_dw = h * brake_of[i] / brake_inertia[i];
            hold_torque[i] = spin[i] * brake_inertia[i] / h;
            held_alone[k] = (brake_of[i] > zero) & (kerb_vabs(spin[i]) <= brake_dw);
            spin_alone[i] = kerb_vsel(held_alone[k], zero, spin[i] - kerb_vsign(spin[i]) * brake_dw);
        }
    }
    vm held[KERB_WHEEL_COUNT], any_held = zero < zero; /* per dof */
    for (int k = 0; k < dofs.count; ++k) {
        const vm weighed = coupled | alone[k];
        held[k] = weighed & held_alone[k];
        any_held |= held[k];
        alone[k] = weighed;
    }
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) spin[i] = kerb_vsel(alone[dofs.of_wheel[i]], spin_alone[i], spin_braked[i]);

    /*    Held spins drop out of the solve: zero inverse inertia, and the
     *    engine couples only the free driven ones (dofs_finish). */
    const int engine_slot = dofs.engine_row;
    if (kerb_vbits(any_held)) {
        vd free_driven = zero;
        vm later = zero < zero;
        vm last_free[KERB_WHEEL_COUNT];
        for (int k = dofs.count - 1; k >= 0; --k) {
            last_free[k] = zero < zero;
            if (!dofs.driven[k]) continue;
            const vm free = ~held[k];
            last_free[k] = free & ~later;
            later |= free;
            free_driven += kerb_vsel(free, kerb_vsplat(1.0), zero);
        }
        const vm one_driven = free_driven == 1.0;
        cg = zero;
        for (int k = 0; k < dofs.count; ++k) {
            dofs.inertia[k] = dofs.wheels_inertia[k];
            if (dofs.driven[k])
                dofs.inertia[k] += kerb_vsel(one_driven & last_free[k], engine_inertia * dofs.weight[k] * dofs.weight[k], zero);
            dofs.inv_inertia[k] = kerb_vsel(held[k], zero, 1.0 / dofs.inertia[k]);
            dofs.g[k] = dofs.weight[k] * dofs.inv_inertia[k];
            cg += dofs.weight[k] * dofs.g[k];
        }
        if (engine_slot) {
            const vd coupling = kerb_vsel(free_driven >= 2.0, engine_inertia, zero);
            dofs.beta = kerb_vsel(coupling > zero, coupling / (1.0 + coupling * cg), zero);
        }
    }

    /* 3. The tyres, all four together: (D + U W U^T) F = s by Woodbury. */
    vd u[MAX_RANK][N_FORCES], w[MAX_RANK], inv_d[N_FORCES], f[N_FORCES], slip[N_FORCES];
    vd v_long[KERB_WHEEL_COUNT];
    int positive[MAX_RANK] = {1, 1, 1, 1, 1, 1};
    int rank = 3;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const int kl = 2 * i, kt = 2 * i + 1;
        const vd c = gather_substeps(st, WHEEL_FIELD(i, cos_steer)), sn = gather_substeps(st, WHEEL_FIELD(i, sin_steer));
        const vd rx = gather_substeps(st, WHEEL_FIELD(i, offset.x)), ry = gather_substeps(st, WHEEL_FIELD(i, offset.y));
        v_long[i] = gather_substeps(st, WHEEL_FIELD(i, v_long));
        u[0][kl] = c;
        u[1][kl] = sn;
        u[0][kt] = -sn;
        u[1][kt] = c;
        u[2][kl] = rx * sn - ry * c;
        u[2][kt] = rx * c + ry * sn;
        slip[kl] = spin[i] * radius[i] - v_long[i];
        slip[kt] = -gather_substeps(st, WHEEL_FIELD(i, v_lat));
        const int k = dofs.of_wheel[i];
        const vd spin_c = dofs.shared[i / 2] ? zero : h * radius[i] * radius[i] * dofs.inv_inertia[k];
        const vd k_long = kerb_vmax(stiff_long[i], kerb_vsplat(1e-9));
        inv_d[kl] = k_long / (1.0 + k_long * spin_c);
        inv_d[kt] = kerb_vmax(stiff_lat[i], kerb_vsplat(1e-9));
    }
    const vd mass = gather_substeps(st, SUBSTEP_FIELD(par.mass)), yaw_inertia = gather_substeps(st, SUBSTEP_FIELD(par.yaw_inertia));
    w[0] = w[1] = h / mass;
    w[2] = h / yaw_inertia;
    for (int a = 0; a < 2; ++a) {
        const int i0 = 2 * a, i1 = 2 * a + 1;
        if (!dofs.shared[a]) continue;
        /* A held axle's row is inert: zeros, weight 1. */
        const vm axle_held = held[dofs.of_wheel[i0]];
        for (int m = 0; m < N_FORCES; ++m) u[rank][m] = zero;
        u[rank][2 * i0] = kerb_vsel(axle_held, zero, radius[i0]);
        u[rank][2 * i1] = kerb_vsel(axle_held, zero, radius[i1]);
        w[rank] = kerb_vsel(axle_held, kerb_vsplat(1.0), h * dofs.inv_inertia[dofs.of_wheel[i0]]);
        ++rank;
    }
    if (engine_slot) {
        /* Inert (zeros, weight -1) where the holds leave the engine fewer
         * than two free spins to couple. */
        const vm coupling = dofs.beta > zero;
        for (int m = 0; m < N_FORCES; ++m) u[rank][m] = zero;
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
            u[rank][2 * i] = kerb_vsel(coupling, radius[i] * dofs.g[dofs.of_wheel[i]], zero);
        w[rank] = kerb_vsel(coupling, -h * dofs.beta, kerb_vsplat(-1.0));
        positive[rank] = 0;
        ++rank;
    }
    vd y[N_FORCES], cm[MAX_RANK][MAX_RANK], z[MAX_RANK], ud[MAX_RANK][N_FORCES];
    for (int k = 0; k < N_FORCES; ++k) y[k] = slip[k] * inv_d[k];
    for (int a = 0; a < rank; ++a) {
        for (int k = 0; k < N_FORCES; ++k) ud[a][k] = u[a][k] * inv_d[k];
        vd v = zero;
        const int step = a < 3 ? 1 : 2; /* past the body's rows only forces along the wheels count */
        for (int b2 = 0; b2 <= a; ++b2) {
            vd c = zero;
            for (int k = 0; k < N_FORCES; k += step) c += ud[a][k] * u[b2][k];
            cm[a][b2] = c;
        }
        for (int k = 0; k < N_FORCES; k += step) v += u[a][k] * y[k];
        cm[a][a] += 1.0 / w[a];
        z[a] = v;
    }
    solve_small(rank, cm, z, w, positive);
    for (int k = 0; k < N_FORCES; ++k) {
        vd v = zero;
        for (int a = 0; a < rank; ++a) v += ud[a][k] * z[a];
        f[k] = y[k] - v;
    }

    /* The friction circle, and the curve at the end slip for a wheel past
     * its peak whose slip grows. */
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const vd fl = f[2 * i], ft = f[2 * i + 1];
        const vd mag = kerb_vsqrt(fl * fl + ft * ft);
        vd limit = mu_n[i];
        const vm past = kerb_vabs(sx0[i]) > 1.0;
        const vd sx = kerb_vsel(past, fl / kerb_vmax(stiff_long[i], kerb_vsplat(1e-9)) * inv_vden[i] * inv_peak_ratio[i],
                                zero);
        const vm grows = (kerb_vabs(sx) > kerb_vabs(sx0[i])) & (limit > zero);
        if (kerb_vbits(grows)) {
            const vd sy = -ft / kerb_vmax(stiff_lat[i], kerb_vsplat(1e-9)) * inv_vden[i] * inv_tan_peak_angle[i];
            const vd g = simple_secant(sx, sy, slide[i]);
            const vd cx = g * sx, cy = g * sy;
            limit = kerb_vsel(grows, kerb_vmin(limit, mu_n[i] * kerb_vsqrt(cx * cx + cy * cy)), limit);
        }
        const vm over = mag > limit;
        if (kerb_vbits(over)) {
            const vd sc = limit / mag;
            f[2 * i] = kerb_vsel(over, f[2 * i] * sc, f[2 * i]);
            f[2 * i + 1] = kerb_vsel(over, f[2 * i + 1] * sc, f[2 * i + 1]);
        }
    }

    /* The body's response, so each patch's velocity along its wheel after
     * the step. */
    vd body_response[3], v_long_after[KERB_WHEEL_COUNT];
    for (int a = 0; a < 3; ++a) {
        vd v = zero;
        for (int k = 0; k < N_FORCES; ++k) v += u[a][k] * f[k];
        body_response[a] = w[a] * v;
    }
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
        v_long_after[i] = v_long[i] + u[0][2 * i] * body_response[0] + u[1][2 * i] * body_response[1] +
                          u[2][2 * i] * body_response[2];

    /* 4. The tyres' reaction on the spins. */
    vd q[KERB_WHEEL_COUNT] = {zero, zero, zero, zero}, dw[KERB_WHEEL_COUNT];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) q[dofs.of_wheel[i]] += radius[i] * f[2 * i];
    apply_inverse(&dofs, q, dw);
    vd spin_out[KERB_WHEEL_COUNT], slip_ratio[KERB_WHEEL_COUNT], slip_angle[KERB_WHEEL_COUNT], transfer[2];
    /*    A held spin (a held locked axle as one) stays held while its
     *    brake covers the torque that stopping it takes plus the tyres'
     *    (release_spin). */
    vm held_out[KERB_WHEEL_COUNT];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        spin_out[i] = spin[i] - h * dw[dofs.of_wheel[i]];
        held_out[i] = zero < zero;
    }
    if (kerb_vbits(any_held)) {
        for (int a = 0; a < 2; ++a) {
            const int i0 = 2 * a, i1 = 2 * a + 1;
            for (int i = i0; i <= i1; ++i) {
                const vm was_held = held[dofs.of_wheel[i]];
                if (!kerb_vbits(was_held)) continue;
                vd tyre, road;
                if (dofs.shared[a]) {
                    if (i == i1) {
                        spin_out[i1] = spin_out[i0];
                        held_out[i1] = held_out[i0];
                        continue;
                    }
                    tyre = -(f[2 * i0] * radius[i0] + f[2 * i1] * radius[i1]);
                    road = 0.5 * (v_long_after[i0] / radius[i0] + v_long_after[i1] / radius[i1]);
                } else {
                    tyre = -f[2 * i] * radius[i];
                    road = v_long_after[i] / radius[i];
                }
                const vd net = hold_torque[i] + tyre;
                const vm stays = kerb_vabs(net) <= brake_of[i];
                const vd turns = h * (net - kerb_vsign(net) * brake_of[i]) / brake_inertia[i];
                const vd released = kerb_vsel(net > zero, kerb_vmin(turns, kerb_vmax(road, zero)),
                                              kerb_vmax(turns, kerb_vmin(road, zero)));
                spin_out[i] = kerb_vsel(was_held, kerb_vsel(stays, zero, released), spin_out[i]);
                held_out[i] = was_held & stays;
            }
        }
    }
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        slip_ratio[i] = (spin_out[i] * radius[i] - v_long_after[i]) * inv_vden[i];
        slip_angle[i] = kerb_vatan(tan_alpha0[i]); /* kept where a lane wants telemetry */
    }
    for (int a = 0; a < 2; ++a)
        transfer[a] = dofs.shared[a] ? kerb_vsel(held[dofs.of_wheel[2 * a]], zero,
                                                 0.5 * (radius[2 * a] * f[4 * a] - radius[2 * a + 1] * f[4 * a + 2]))
                                     : zero;

    for (int l = 0; l < count; ++l) {
        kerb_substep *s = st[l];
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            kerb_wheel_solve_out *o = &s->wo[i];
            o->spin = spin_out[i][l];
            o->held = held_out[i][l] != 0;
            o->force_long = f[2 * i][l];
            o->force_lat = f[2 * i + 1][l];
            o->slip_ratio = slip_ratio[i][l];
            o->slip_angle = s->wi[i].telemetry ? slip_angle[i][l] : 0.0;
        }
        s->transfer[0] = transfer[0][l];
        s->transfer[1] = transfer[1][l];
    }
}

#undef SUBSTEP_FIELD
#undef WHEEL_FIELD
#undef N_FORCES
#undef MAX_RANK

#endif
