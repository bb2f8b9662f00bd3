/* SPDX-License-Identifier: MIT */
/*
 * kerb drivers: a computer driver for any valid car on any track with a
 * line, and a lap-time estimate from the same speed profile.
 *
 * A driver is caller-owned fixed-size storage (no allocation). It plans a
 * speed profile along the track's line from the car model's own grip,
 * engine, gears, drag and brakes, then each step turns the car's state into
 * a kerb_car_input: steering that follows the line with a look-ahead that
 * grows with speed, throttle and brake that track the profile. It gets a
 * spun or stuck car going again (reversing off a wall when it must) and
 * keeps clear of the cars around it. Everything is deterministic: the same
 * car states give the same inputs, bit for bit.
 *
 *     kerb_driver driver;                        // large: keep it off the stack
 *     kerb_driver_init(&driver, &model, &track, 0.8, 1);
 *     for (;;) {
 *         kerb_car_input input;
 *         kerb_driver_control(&driver, &car, NULL, 0, dt, &input);
 *         kerb_car_step_on(&car, &input, &surfaces, dt);
 *     }
 */
#ifndef KERB_KERB_DRIVER_H
#define KERB_KERB_DRIVER_H

#include "kerb/kerb.h"
#include "kerb/kerb_track.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Share of the tyres' grip a driver of skill 0 plans its corners with. */
#define KERB_DRIVER_GRIP_SHARE_MIN 0.70
/** Share of the tyres' grip a driver of skill 1 plans its corners with. */
#define KERB_DRIVER_GRIP_SHARE_MAX 0.92
/** Slowest speed the profile ever asks for (m/s). */
#define KERB_DRIVER_MIN_SPEED 4.0

/** What a driver is doing. */
typedef enum kerb_driver_mode {
    KERB_DRIVER_RACING = 0,     /**< following the line at the profile's speed */
    KERB_DRIVER_RECOVERING = 1, /**< turning back onto the line at low speed */
    KERB_DRIVER_REVERSING = 2   /**< backing away from a wall or out of a dead end */
} kerb_driver_mode;

/** Another car as a driver sees it, for kerb_driver_control(). Fill it
 *  with kerb_driver_traffic_of() for a car with a driver of its own. */
typedef struct kerb_driver_traffic {
    double distance; /**< its distance along the line (m, in [0, length)) */
    double offset;   /**< its offset from the line (m, positive left) */
    double speed;    /**< its speed along the line (m/s) */
    double length;   /**< its length (m) */
    double width;    /**< its width (m) */
} kerb_driver_traffic;

/** A driver for one car. Read the fields freely; change them only through
 *  the functions below. */
typedef struct kerb_driver {
    const kerb_car_model *model; /**< the car it drives (must outlive the driver) */
    const kerb_track *track;     /**< the track (must outlive the driver) */
    double skill;                /**< 0..1 */
    /** Share of the tyres' grip its corners are planned with (0..1), from
     *  the skill. */
    double grip_share;
    /** Lateral friction the profile plans with: the tyres' peak friction at
     *  their static loads times grip_share (dimensionless). */
    double lateral_friction;
    /** Deceleration it brakes with at low speed, before drag (m/s^2). */
    double braking_decel;
    /* Variety from the seed: */
    double line_offset;     /**< the offset from the line it drives (m, positive left) */
    double brake_margin;    /**< share of braking_decel it plans with (0.93..1) */
    double lookahead_scale; /**< multiplies the steering look-ahead (0.9..1.1) */
    /** The speed profile: the speed it aims at as it passes line point i
     *  (m/s); between points v^2 changes linearly with distance. */
    double profile[KERB_TRACK_MAX_LINE_POINTS];
    int point_count; /**< the track line's point count when planned */
    /* State from step to step: */
    kerb_driver_mode mode;       /**< what it is doing */
    double mode_time;            /**< time in this mode (s) */
    double stuck_time;           /**< time spent slow and not getting on (s) */
    int hint;                    /**< the car's segment of the line, for kerb_track_progress() */
    kerb_line_progress progress; /**< where the car was at the last control call */
    double target_offset;        /**< the offset it steers for now (m), moving toward the wanted one */
    double throttle, brake;      /**< the last inputs given (0..1) */
    double steer_trim;           /**< steering added for a lasting yaw-rate shortfall (-0.3..0.3) */
    double time;                 /**< time driven (s) */
    int initialised;             /**< 1 after kerb_driver_init() */
} kerb_driver;

/** Plans a driver for a car model on a track: skill 0..1 (the share of the
 *  grip it uses, KERB_DRIVER_GRIP_SHARE_MIN..MAX, clamped), seed any
 *  number (drivers with different seeds keep different offsets from the
 *  line, brake a little earlier or later and look ahead a little further
 *  or nearer; seed 0 gives the line itself, full braking and the plain
 *  look-ahead). Costs a few passes over the line. Returns
 *  KERB_ERROR_NULL_ARGUMENT, KERB_ERROR_UNINITIALIZED (a model never
 *  initialised or a track without a valid line) or KERB_ERROR_INVALID_INPUT
 *  (skill not finite); *driver is untouched on failure. */
KERB_API kerb_result kerb_driver_init(kerb_driver *driver, const kerb_car_model *model, const kerb_track *track,
                                      double skill, uint64_t seed);

/** The controls for the car's next step of dt (s), from its state now.
 *  traffic holds the other cars (count of them, may be NULL with 0; the
 *  car itself may be among them only if it is not where the driver's car
 *  is). Updates the driver's state; returns KERB_ERROR_NULL_ARGUMENT,
 *  KERB_ERROR_UNINITIALIZED (driver not initialised, or the car not
 *  initialised with the driver's model), KERB_ERROR_INVALID_DT or
 *  KERB_ERROR_INVALID_STATE (the car's state not finite), with *input and
 *  the driver untouched. */
KERB_API kerb_result kerb_driver_control(kerb_driver *driver, const kerb_car *car, const kerb_driver_traffic *traffic,
                                         int traffic_count, double dt, kerb_car_input *input);

/** The car as other drivers see it, from its driver's last control call. */
KERB_API kerb_driver_traffic kerb_driver_traffic_of(const kerb_driver *driver, const kerb_car *car);

/** The profile's speed at a distance along the line (m, taken modulo the
 *  line's length) (m/s); 0 for an uninitialised driver. */
KERB_API double kerb_driver_profile_speed(const kerb_driver *driver, double distance);

/** The time a lap at the driver's profile speed takes (s): the quasi-steady
 *  lap over the line, speed changing with constant acceleration between
 *  points. 0 for an uninitialised driver. */
KERB_API double kerb_driver_profile_lap_time(const kerb_driver *driver);

/** A flying lap's time on the track's line for a car at a skill (s): the
 *  quasi-steady-state lap simulation of kerb_driver_profile_lap_time() for
 *  a driver of seed 0 (on the line itself). Skill 1 is the car's lap with
 *  KERB_DRIVER_GRIP_SHARE_MAX of its grip. Needs no driver storage (the
 *  profile is kept on the stack, 16 KiB). Returns as kerb_driver_init(),
 *  *lap_time untouched on failure. */
KERB_API kerb_result kerb_driver_lap_time_estimate(const kerb_car_model *model, const kerb_track *track, double skill,
                                                   double *lap_time);

#ifdef __cplusplus
}
#endif

#endif
