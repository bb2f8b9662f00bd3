/* SPDX-License-Identifier: MIT */
/* The wheel solve of driveline.c for several cars at once, one car per SIMD
 * lane; lanes_avx512.c and lanes_avx2.c build it at KERB_LANES 8 and 4.
 * Every car of a call has the same structure (the same axles able to lock,
 * the same driven wheels, the seed's simple tyre curve); which axles are
 * locked now, whether the clutch is closed and which spins the brakes hold
 * may differ from lane to lane, since the layout keeps a slot for every
 * wheel and a row for every axle that can lock and for the engine. It
 * follows kerb_wheels_solve() operation for operation, so each lane's
 * result is that function's, bit for bit (test_batch checks it). */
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
/* A field that comes from the car's model (and the sub-step, which cars of
 * one model share): one load when every lane has the same model. */
KERB_LANES_INLINE vd gather_model(kerb_substep *const st[], size_t offset, int one_model) {
    return one_model ? kerb_vsplat(*(const double *)(const void *)((const char *)st[0] + offset))
                     : gather_substeps(st, offset);
}
/* A per-sub-step input of the wheels': a row of `in` whole (at row_offset
 * into it), or gathered from each sub-step's wi (at offset). */
KERB_LANES_INLINE vd wheel_input(kerb_substep *const st[], const kerb_lanes_inputs *in, size_t row_offset,
                                 size_t offset) {
    if (!in) return gather_substeps(st, offset);
    vd v;
    __builtin_memcpy(&v, (const char *)in + row_offset, sizeof v);
    return v;
}
#define SUBSTEP_FIELD(field) offsetof(kerb_substep, field)
#define WHEEL_INPUT(i, field)                                                                                          \
    wheel_input(st, in, offsetof(kerb_lanes_inputs, field) + (size_t)(i)*KERB_LANES_MAX * sizeof(double),              \
                WHEEL_FIELD(i, field))
#define WHEEL_FIELD(i, field)                                                                                          \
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

/* The spins' slots, as driveline.c's spin_dofs: the layout (which axles
 * can lock, the engine's row) is the same in every lane; which axles are
 * locked, which slots are empty or held, and the values differ. */
#define N_DOFS KERB_WHEEL_COUNT
typedef struct lane_dofs {
    int lockable[2];
    int engine_row;
    vm locked[2];     /* per axle */
    vm inert[N_DOFS]; /* empty (a locked axle's second) or held */
    vd inertia[N_DOFS], inv_inertia[N_DOFS], weight[N_DOFS], g[N_DOFS];
    vd wheels_inertia[N_DOFS];
    vd beta;
} lane_dofs;

/* x[slot of wheel i]: a locked axle's second wheel turns with the first's. */
KERB_LANES_INLINE vd of_wheel(const lane_dofs *d, const vd *x, int i) {
    return (i & 1) && d->lockable[i / 2] ? kerb_vsel(d->locked[i / 2], x[i - 1], x[i]) : x[i];
}
KERB_LANES_INLINE vm mask_of_wheel(const lane_dofs *d, const vm *x, int i) {
    return (i & 1) && d->lockable[i / 2] ? (d->locked[i / 2] & x[i - 1]) | (~d->locked[i / 2] & x[i]) : x[i];
}
/* sum[slot of wheel i] += v, with the zeros the other lanes add exact. */
KERB_LANES_INLINE void add_to_wheel_slot(const lane_dofs *d, vd *sum, int i, vd v) {
    if ((i & 1) && d->lockable[i / 2]) {
        const vd zero = kerb_vsplat(0.0);
        sum[i - 1] += kerb_vsel(d->locked[i / 2], v, zero);
        sum[i] += kerb_vsel(d->locked[i / 2], zero, v);
    } else {
        sum[i] += v;
    }
}

/* dofs_finish() in lanes. */
KERB_LANES_INLINE void finish(lane_dofs *d, vd engine_inertia) {
    const vd zero = kerb_vsplat(0.0);
    vd free_driven = zero;
    vm later = zero < zero;
    vm last[N_DOFS];
    for (int k = N_DOFS - 1; k >= 0; --k) {
        const vm driving = ~d->inert[k] & (d->weight[k] > zero);
        last[k] = driving & ~later;
        later |= driving;
        free_driven += kerb_vsel(driving, kerb_vsplat(1.0), zero);
    }
    const vm one_driven = free_driven == 1.0;
    vd cg = zero;
    for (int k = 0; k < N_DOFS; ++k) {
        d->inertia[k] =
            d->wheels_inertia[k] + kerb_vsel(one_driven & last[k], engine_inertia * d->weight[k] * d->weight[k], zero);
        d->inv_inertia[k] = kerb_vsel(d->inert[k], zero, 1.0 / d->inertia[k]);
        d->g[k] = d->weight[k] * d->inv_inertia[k];
        cg += d->weight[k] * d->g[k];
    }
    d->beta = zero;
    if (d->engine_row) {
        const vd coupling = kerb_vsel(free_driven >= 2.0, engine_inertia, zero);
        d->beta = kerb_vsel(coupling > zero, coupling / (1.0 + coupling * cg), zero);
    }
}

KERB_LANES_INLINE void apply_inverse(const lane_dofs *d, const vd *q, vd *x) {
    vd gq = kerb_vsplat(0.0);
    for (int k = 0; k < N_DOFS; ++k) gq += d->g[k] * q[k];
    for (int k = 0; k < N_DOFS; ++k) x[k] = q[k] * d->inv_inertia[k] - d->beta * d->g[k] * gq;
}

/* solve_small() of driveline.c in lanes; positive[j]: row j's weight is. */
KERB_LANES_INLINE void solve_small(int r, vd c[MAX_RANK][MAX_RANK], vd b[MAX_RANK], const vd w[MAX_RANK],
                                   const int positive[MAX_RANK]) {
    vd d[MAX_RANK], inv_d[MAX_RANK];
    for (int j = 0; j < r; ++j) {
        vd dj = c[j][j];
        for (int k = 0; k < j; ++k) dj -= c[j][k] * c[j][k] * d[k];
        const vd floor = 1.0 / w[j];
        if (positive[j])
            d[j] = kerb_vmax(dj, floor);
        else
            d[j] = kerb_vmin(kerb_vmax(dj, floor), 1e-12 * floor);
        const vd inv = inv_d[j] = 1.0 / d[j];
        for (int i = j + 1; i < r; ++i) {
            vd v = c[i][j];
            for (int k = 0; k < j; ++k) v -= c[i][k] * c[j][k] * d[k];
            c[i][j] = v * inv;
        }
    }
    for (int i = 1; i < r; ++i)
        for (int k = 0; k < i; ++k) b[i] -= c[i][k] * b[k];
    for (int i = 0; i < r; ++i) b[i] *= inv_d[i];
    for (int i = r - 2; i >= 0; --i)
        for (int k = i + 1; k < r; ++k) b[i] -= c[k][i] * b[k];
}

KERB_LANES_TARGETS
void KERB_LANES_NAME(kerb_wheels_solve_lanes)(kerb_substep *const st[], int count, const kerb_lanes_inputs *in) {
    const vd zero = kerb_vsplat(0.0);
    /* A tyre is its model's: the same pointer in every lane, the same model. */
    int one_model = 1;
    for (int l = 1; l < KERB_LANES; ++l) one_model &= st[l]->wi[0].tyre == st[0]->wi[0].tyre;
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
        radius[i] = one_model ? kerb_vsplat(RADIUS_LANE(0)) : (vd){KERB_EACH_LANE(RADIUS_LANE)};
        slide[i] = one_model ? kerb_vsplat(SLIDE_LANE(0)) : (vd){KERB_EACH_LANE(SLIDE_LANE)};
#undef RADIUS_LANE
#undef SLIDE_LANE
        inertia[i] = gather_model(st, WHEEL_FIELD(i, inertia), one_model);
        weight[i] = gather_model(st, WHEEL_FIELD(i, drive_weight), one_model);
        spin0[i] = WHEEL_INPUT(i, spin);
        inv_peak_ratio[i] = gather_model(st, WHEEL_FIELD(i, inv_peak_ratio), one_model);
        inv_tan_peak_angle[i] = gather_model(st, WHEEL_FIELD(i, inv_tan_peak_angle), one_model);
        mu_n[i] = WHEEL_INPUT(i, mu_n);
        const vd v_long0 = WHEEL_INPUT(i, v_long0), v_lat0 = WHEEL_INPUT(i, v_lat0);
        const vd load = WHEEL_INPUT(i, load);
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

    /* 1. The spins' slots (build_dofs) and the drive torque. */
    const int key = kerb_wheels_lanes_key(st[0]);
    lane_dofs dofs;
    int driven_wheels = 0;
    for (int a = 0; a < 2; ++a) {
        const int i0 = 2 * a, i1 = 2 * a + 1;
        dofs.lockable[a] = key >> a & 1;
#define LOCKED_LANE(l) (st[l]->par.axle_locked[a] ? (int64_t)-1 : 0)
        dofs.locked[a] = dofs.lockable[a] ? (vm){KERB_EACH_LANE(LOCKED_LANE)} : zero < zero;
#undef LOCKED_LANE
        for (int i = i0; i <= i1; ++i) {
            dofs.inert[i] = zero < zero;
            dofs.wheels_inertia[i] = inertia[i];
            dofs.weight[i] = weight[i];
            driven_wheels += key >> (2 + i) & 1;
        }
        if (dofs.lockable[a]) {
            const vm locked = dofs.locked[a];
            dofs.inert[i1] = locked;
            dofs.wheels_inertia[i0] = kerb_vsel(locked, inertia[i0] + inertia[i1], inertia[i0]);
            dofs.weight[i0] = kerb_vsel(locked, weight[i0] + weight[i1], weight[i0]);
            dofs.weight[i1] = kerb_vsel(locked, zero, weight[i1]);
        }
    }
    dofs.engine_row = driven_wheels >= 2;
    finish(&dofs, engine_inertia);

    vd torque[N_DOFS] = {zero, zero, zero, zero}, dof_spin[N_DOFS] = {zero, zero, zero, zero};
    vd accel[N_DOFS], spin[KERB_WHEEL_COUNT], drive_torque[KERB_WHEEL_COUNT], brake_torque[KERB_WHEEL_COUNT];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        drive_torque[i] = WHEEL_INPUT(i, drive_torque);
        add_to_wheel_slot(&dofs, torque, i, drive_torque[i]);
        add_to_wheel_slot(&dofs, dof_spin, i, spin0[i] * inertia[i] / of_wheel(&dofs, dofs.wheels_inertia, i));
        brake_torque[i] = WHEEL_INPUT(i, brake_torque);
    }
    apply_inverse(&dofs, torque, accel);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const vd own = dof_spin[i] + h * accel[i];
        spin[i] = (i & 1) && dofs.lockable[i / 2] ? kerb_vsel(dofs.locked[i / 2], spin[i - 1], own) : own;
    }

    vd brake_sign[2] = {kerb_vsign(spin[0]), kerb_vsign(spin[2])}; /* as the brakes bite, or let go */

    /* 2. Every brake sliding, together through the coupled inertia
     *    (brakes_slide_together): it stands for every spin it does not stop
     *    or reverse within the step, unless one it does is coupled to the
     *    others through the engine. */
    vm braked = zero < zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) braked |= brake_torque[i] > zero;
    vd spin_braked[KERB_WHEEL_COUNT];
    vm alone[N_DOFS], coupled = zero < zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        spin_braked[i] = spin[i];
        alone[i] = coupled;
    }
    if (kerb_vbits(braked)) {
        vd brake[N_DOFS] = {zero, zero, zero, zero}, now[N_DOFS] = {zero, zero, zero, zero};
        vd brake_dof_torque[N_DOFS], change[N_DOFS];
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            add_to_wheel_slot(&dofs, brake, i, brake_torque[i]);
            if ((i & 1) && dofs.lockable[i / 2]) {
                now[i - 1] = kerb_vsel(dofs.locked[i / 2], spin[i], now[i - 1]);
                now[i] = kerb_vsel(dofs.locked[i / 2], now[i], spin[i]);
            } else {
                now[i] = spin[i];
            }
        }
        for (int k = 0; k < N_DOFS; ++k) brake_dof_torque[k] = -kerb_vsign(now[k]) * brake[k];
        apply_inverse(&dofs, brake_dof_torque, change);
        for (int k = 0; k < N_DOFS; ++k) {
            const vd next = now[k] + h * change[k];
            alone[k] = braked & (brake[k] > zero) & ((now[k] == zero) | (next * now[k] <= zero));
            coupled |= alone[k] & (dofs.beta > zero) & (dofs.g[k] != zero);
        }
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
            spin_braked[i] = kerb_vsel(braked, of_wheel(&dofs, now, i) + h * of_wheel(&dofs, change, i), spin[i]);
    }
    /*    The others are weighed alone, a locked axle as a whole, on the
     *    inertia the spin has with the engine attached (brake_spin). */
    vd braked_inv_inertia[N_DOFS], hold_torque[KERB_WHEEL_COUNT], brake_of[KERB_WHEEL_COUNT],
        brake_inv_inertia[KERB_WHEEL_COUNT], spin_alone[KERB_WHEEL_COUNT];
    vm held_alone[KERB_WHEEL_COUNT];
    for (int k = 0; k < N_DOFS; ++k)
        braked_inv_inertia[k] = kerb_vsel(dofs.inert[k], zero, dofs.inv_inertia[k] - dofs.beta * dofs.g[k] * dofs.g[k]);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const int a = i / 2;
        brake_of[i] = brake_torque[i];
        if (!(i & 1) && dofs.lockable[a]) /* a locked axle is braked as one */
            brake_of[i] = kerb_vsel(dofs.locked[a], brake_torque[i] + brake_torque[i + 1], brake_torque[i]);
        brake_inv_inertia[i] = braked_inv_inertia[i];
        const vd brake_dw = h * brake_of[i] * brake_inv_inertia[i];
        hold_torque[i] = spin[i] / (h * brake_inv_inertia[i]); /* not finite in an empty slot: unused */
        held_alone[i] = (brake_of[i] > zero) & (kerb_vabs(spin[i]) <= brake_dw);
        spin_alone[i] = kerb_vsel(held_alone[i], zero, spin[i] - kerb_vsign(spin[i]) * brake_dw);
        if ((i & 1) && dofs.lockable[a]) { /* a locked axle's second wheel: as its first */
            const vm locked = dofs.locked[a];
            brake_of[i] = kerb_vsel(locked, brake_of[i - 1], brake_of[i]);
            brake_inv_inertia[i] = kerb_vsel(locked, brake_inv_inertia[i - 1], brake_inv_inertia[i]);
            hold_torque[i] = kerb_vsel(locked, hold_torque[i - 1], hold_torque[i]);
            spin_alone[i] = kerb_vsel(locked, spin_alone[i - 1], spin_alone[i]);
            held_alone[i] = (locked & held_alone[i - 1]) | (~locked & held_alone[i]);
        }
    }
    vm held[N_DOFS], any_held = zero < zero;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const vm weighed = coupled | mask_of_wheel(&dofs, alone, i);
        spin[i] = kerb_vsel(weighed, spin_alone[i], spin_braked[i]);
        held[i] = weighed & held_alone[i];
    }
    for (int a = 0; a < 2; ++a)
        if (dofs.lockable[a]) held[2 * a + 1] &= ~dofs.locked[a]; /* the empty slot holds nothing */
    for (int k = 0; k < N_DOFS; ++k) any_held |= held[k];

    /*    Held spins drop out of the solve (dofs_finish again). */
    if (kerb_vbits(any_held)) {
        for (int k = 0; k < N_DOFS; ++k) dofs.inert[k] |= held[k];
        finish(&dofs, engine_inertia);
    }

    /* 3. The tyres, all four together: (D + U W U^T) F = s by Woodbury. */
    vd u[MAX_RANK][N_FORCES], w[MAX_RANK], inv_d[N_FORCES], f[N_FORCES], slip[N_FORCES];
    vd v_long[KERB_WHEEL_COUNT];
    int positive[MAX_RANK] = {1, 1, 1, 1, 1, 1};
    int rank = 3;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const int kl = 2 * i, kt = 2 * i + 1;
        const vd c = WHEEL_INPUT(i, cos_steer), sn = WHEEL_INPUT(i, sin_steer);
        const vd rx = gather_model(st, WHEEL_FIELD(i, offset.x), one_model);
        const vd ry = gather_model(st, WHEEL_FIELD(i, offset.y), one_model);
        v_long[i] = WHEEL_INPUT(i, v_long);
        u[0][kl] = c;
        u[1][kl] = sn;
        u[0][kt] = -sn;
        u[1][kt] = c;
        u[2][kl] = rx * sn - ry * c;
        u[2][kt] = rx * c + ry * sn;
        slip[kl] = spin[i] * radius[i] - v_long[i];
        slip[kt] = -WHEEL_INPUT(i, v_lat);
        const vd free_spin_c = h * radius[i] * radius[i] * dofs.inv_inertia[i];
        const vd spin_c = dofs.lockable[i / 2] ? kerb_vsel(dofs.locked[i / 2], zero, free_spin_c) : free_spin_c;
        const vd k_long = kerb_vmax(stiff_long[i], kerb_vsplat(1e-9));
        inv_d[kl] = k_long / (1.0 + k_long * spin_c);
        inv_d[kt] = kerb_vmax(stiff_lat[i], kerb_vsplat(1e-9));
    }
    const vd mass = gather_model(st, SUBSTEP_FIELD(par.mass), one_model);
    const vd yaw_inertia = gather_model(st, SUBSTEP_FIELD(par.yaw_inertia), one_model);
    w[0] = w[1] = h / mass;
    w[2] = h / yaw_inertia;
    for (int a = 0; a < 2; ++a) {
        const int i0 = 2 * a, i1 = 2 * a + 1;
        if (!dofs.lockable[a]) continue;
        /* Inert (zeros, weight 1) where the axle turns apart or is held. */
        const vm shared = dofs.locked[a] & ~held[i0];
        for (int m = 0; m < N_FORCES; ++m) u[rank][m] = zero;
        u[rank][2 * i0] = kerb_vsel(shared, radius[i0], zero);
        u[rank][2 * i1] = kerb_vsel(shared, radius[i1], zero);
        w[rank] = kerb_vsel(shared, h * dofs.inv_inertia[i0], kerb_vsplat(1.0));
        ++rank;
    }
    if (dofs.engine_row) {
        /* Inert (zeros, weight -1) where the engine has fewer than two free
         * driven spins to couple. */
        const vm coupling = dofs.beta > zero;
        for (int m = 0; m < N_FORCES; ++m) u[rank][m] = zero;
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
            u[rank][2 * i] = kerb_vsel(coupling, radius[i] * of_wheel(&dofs, dofs.g, i), zero);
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
        f[k] = y[k] - v + 0.0; /* as kerb_wheels_solve(): a zero force is +0 */
    }

    /* The friction circle, and the curve at the end slip for a wheel past
     * its peak whose slip grows. */
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const vd fl = f[2 * i], ft = f[2 * i + 1];
        const vd mag = kerb_vsqrt(fl * fl + ft * ft);
        vd limit = mu_n[i];
        const vm past = kerb_vabs(sx0[i]) > 1.0;
        const vd sx =
            kerb_vsel(past, fl / kerb_vmax(stiff_long[i], kerb_vsplat(1e-9)) * inv_vden[i] * inv_peak_ratio[i], zero);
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
    vd q[N_DOFS] = {zero, zero, zero, zero}, dw[N_DOFS];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) add_to_wheel_slot(&dofs, q, i, radius[i] * f[2 * i]);
    apply_inverse(&dofs, q, dw);
    vd spin_out[KERB_WHEEL_COUNT], slip_ratio[KERB_WHEEL_COUNT], slip_angle[KERB_WHEEL_COUNT], transfer[2];
    /*    A held spin (a held locked axle as one) stays held while its
     *    brake covers the torque that stopping it takes plus the tyres'
     *    (release_spin). */
    vm held_out[KERB_WHEEL_COUNT];
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        spin_out[i] = spin[i] - h * of_wheel(&dofs, dw, i);
        held_out[i] = zero < zero;
    }
    if (kerb_vbits(any_held)) {
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            const int a = i / 2, i0 = 2 * a, i1 = 2 * a + 1;
            const vm was_held = mask_of_wheel(&dofs, held, i);
            if (!kerb_vbits(was_held)) continue;
            vd tyre = -f[2 * i] * radius[i], road = v_long_after[i] / radius[i];
            if (i == i0 && dofs.lockable[a]) { /* a held locked axle is weighed as one */
                const vm locked = dofs.locked[a];
                tyre = kerb_vsel(locked, -(f[2 * i0] * radius[i0] + f[2 * i1] * radius[i1]), tyre);
                road = kerb_vsel(locked, 0.5 * (v_long_after[i0] / radius[i0] + v_long_after[i1] / radius[i1]), road);
            }
            const vd net = hold_torque[i] + tyre;
            const vm stays = kerb_vabs(net) <= brake_of[i];
            if (i == i0 && dofs.lockable[a]) /* let go, the brakes act against its new way */
                brake_sign[a] = kerb_vsel(was_held & dofs.locked[a], kerb_vsign(net), brake_sign[a]);
            const vd turns = h * (net - kerb_vsign(net) * brake_of[i]) * brake_inv_inertia[i];
            const vd released =
                kerb_vsel(net > zero, kerb_vmin(turns, kerb_vmax(road, zero)), kerb_vmax(turns, kerb_vmin(road, zero)));
            spin_out[i] = kerb_vsel(was_held, kerb_vsel(stays, zero, released), spin_out[i]);
            held_out[i] = was_held & stays;
            if (i == i1 && dofs.lockable[a]) { /* the locked axle's second wheel: as its first */
                const vm locked = dofs.locked[a];
                spin_out[i1] = kerb_vsel(locked, spin_out[i0], spin_out[i1]);
                held_out[i1] = (locked & held_out[i0]) | (~locked & held_out[i1]);
            }
        }
    }
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        slip_ratio[i] = (spin_out[i] * radius[i] - v_long_after[i]) * inv_vden[i];
        slip_angle[i] = kerb_vatan(tan_alpha0[i]); /* kept where a lane wants telemetry */
    }
    for (int a = 0; a < 2; ++a) { /* tyre, drive, brake and the gap, as kerb_wheels_solve() */
        const int i0 = 2 * a, i1 = 2 * a + 1;
        transfer[a] = dofs.lockable[a] ? kerb_vsel(dofs.locked[a] & ~held_out[i0],
                                                   0.5 * ((radius[i0] * f[2 * i0] - radius[i1] * f[2 * i1]) +
                                                          (drive_torque[i1] - drive_torque[i0]) +
                                                          brake_sign[a] * (brake_torque[i0] - brake_torque[i1]) +
                                                          inertia[i0] * (spin0[i1] - spin0[i0]) / h),
                                                   zero)
                                       : zero;
    }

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
#undef WHEEL_INPUT
#undef N_FORCES
#undef MAX_RANK

#endif
