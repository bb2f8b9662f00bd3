/* SPDX-License-Identifier: MIT */
/*
 * kerb_loop - the pieces of a game loop around kerb's fixed step.
 *
 * A game draws at whatever rate the display gives; physics must advance in
 * fixed steps to stay deterministic. This header gives:
 *
 *   1. kerb_stepper: a fixed-step accumulator. Hand it each frame's elapsed
 *      time; it says how many fixed steps to run now and how far (alpha) the
 *      drawing lies between the previous and the current physics state.
 *   2. Interpolation for drawing: a car's pose, heading and wheels between
 *      two snapshots (the state before and after the last step).
 *   3. kerb_input_recorder: writes each step's kerb_car_input as an input
 *      script (the CSV that kerb-replay reads), into a caller's buffer and/or
 *      a FILE*, so a saved replay or ghost reproduces the run bit for bit.
 *
 * A typical loop:
 *
 *     kerb_stepper stepper;
 *     kerb_stepper_init_hz(&stepper, 60, 8);
 *     kerb_car prev = car;
 *     for (;;) {
 *         kerb_stepper_frame f;
 *         kerb_stepper_advance_ns(&stepper, clock_delta_ns(), &f);
 *         kerb_car_input in = read_controls();
 *         for (int i = 0; i < f.steps; ++i) {
 *             prev = car;
 *             kerb_car_step(&car, &in, stepper.dt);
 *             kerb_input_recorder_record(&recorder, &in);
 *         }
 *         kerb_car_pose pose;
 *         kerb_car_pose_lerp(&prev, &car, f.alpha, &pose);
 *         draw(&pose);
 *     }
 *
 * Drawing with alpha interpolates between the last two physics states, so
 * what is drawn lags the newest physics state by up to one step (at 60 Hz,
 * at most 16.7 ms); in exchange motion is smooth at any display rate.
 *
 * Units are SI as everywhere in kerb (seconds, metres, radians); frame times
 * may also be given in integer nanoseconds. Nothing here allocates, holds
 * globals or starts threads.
 */
#ifndef KERB_KERB_LOOP_H
#define KERB_KERB_LOOP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "kerb/kerb.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Fixed-step accumulator                                                   */
/* ------------------------------------------------------------------------ */

/** Largest step rate kerb_stepper_init_hz() accepts (steps per second). */
#define KERB_STEPPER_MAX_HZ 1000000
/** Longest step kerb_stepper_init() accepts (s). */
#define KERB_STEPPER_MAX_STEP 3600.0
/** Longest single frame time kerb_stepper_advance() accepts (s); longer
 *  finite frames are clamped to it (they are far beyond any cap anyway). */
#define KERB_STEPPER_MAX_FRAME 9.0e9

/**
 * Fixed-step accumulator. Caller-owned; set up with kerb_stepper_init() or
 * kerb_stepper_init_hz(). Treat the fields as read-only.
 *
 * How time is kept. Elapsed time is accumulated as an integer, never as a
 * floating-point sum: a double accumulator rounds after every addition, and
 * where it rounds depends on how the total was split into frames, so two
 * runs whose frame times add up to the same total could disagree by one step
 * near a boundary. Here a frame time is first turned into whole nanoseconds,
 * then into integer "units" of which one step holds exactly `step_units`:
 *
 *   - Integer rate (init_hz, or init with a dt that is exactly 1.0/N): one
 *     nanosecond is `units_per_ns` = N units and one step is 10^9 units, so
 *     a step of 1/60 s is exact (it is not a whole number of nanoseconds).
 *   - Any other dt: the step is rounded to whole nanoseconds; one unit is
 *     one nanosecond.
 *
 * Consequently, frame times given in integer nanoseconds
 * (kerb_stepper_advance_ns) that sum to the same total always yield exactly
 * the same total number of steps and the same remainder, however they are
 * split. Frame times given as doubles (kerb_stepper_advance) are each rounded
 * to the nearest nanosecond first; they share that guarantee whenever every
 * frame time is a whole number of nanoseconds (true for any clock that counts
 * ticks of 1 ns or coarser, converted without further arithmetic), and
 * otherwise can differ from the exact total by at most half a nanosecond per
 * frame. No drift ever builds up: 3600 s of frames at 60 Hz give exactly
 * 216000 steps.
 *
 * The cap (spiral of death). After a long stall, stepping all the missed time
 * would take longer than the stall itself and the game would never catch
 * up. A frame therefore runs at most `max_steps` steps; whole steps beyond
 * that are dropped: the simulation falls behind wall-clock time by that much
 * and the game carries on (it slows down rather than freezes). The fraction
 * of a step left over is kept, so alpha stays continuous. Dropped time is
 * reported per frame and in total.
 */
typedef struct kerb_stepper {
    /** Length of one fixed step (s): pass this to kerb_car_step(). For an
     *  integer rate N it is exactly 1.0 / N. */
    double dt;
    /** Steps per second when the step is 1/N s exactly (1..KERB_STEPPER_MAX_HZ),
     *  else 0. */
    int hz;
    /** Most steps one frame may run (>= 1). */
    int max_steps;
    /** Accumulator units per nanosecond (N for an integer rate, else 1). */
    int64_t units_per_ns;
    /** Accumulator units in one step (10^9 for an integer rate, else the
     *  step in whole nanoseconds). */
    int64_t step_units;
    /** Time not yet stepped (units, 0 <= accumulator < step_units). */
    int64_t accumulator;
    /** Steps handed out since init (all frames). */
    int64_t total_steps;
    /** Whole steps dropped by the cap since init. */
    int64_t dropped_steps;
    /** Frames rejected (NaN, negative or infinite time) since init. */
    int64_t rejected_frames;
} kerb_stepper;

/** What one frame should do. */
typedef struct kerb_stepper_frame {
    /** Fixed steps to run now, each of kerb_stepper.dt (0..max_steps). */
    int steps;
    /** Where to draw between the state before the last step (0) and the
     *  state after it (towards 1): leftover time / step, in [0, 1). */
    double alpha;
    /** Whole steps dropped by the cap in this frame. */
    int64_t dropped_steps;
    /** The same as time (s): dropped_steps * dt. */
    double dropped_seconds;
} kerb_stepper_frame;

/** Sets up a stepper with a step of `dt` seconds (0 < dt <= KERB_STEPPER_MAX_STEP,
 *  at least 1 ns) and at most `max_steps` (>= 1) steps per frame. A dt that
 *  is exactly 1.0 / N for an integer N <= KERB_STEPPER_MAX_HZ is treated as
 *  kerb_stepper_init_hz(N); any other dt is rounded to whole nanoseconds for
 *  accumulating (stepper.dt keeps the value given).
 *  Returns KERB_ERROR_INVALID_DT for a bad dt or max_steps < 1,
 *  KERB_ERROR_NULL_ARGUMENT for a NULL stepper; *stepper is untouched then. */
KERB_API kerb_result kerb_stepper_init(kerb_stepper *stepper, double dt, int max_steps);

/** Sets up a stepper that runs `hz` steps per second exactly
 *  (1 <= hz <= KERB_STEPPER_MAX_HZ; dt = 1.0 / hz), at most `max_steps`
 *  (>= 1) per frame. Errors as kerb_stepper_init(). */
KERB_API kerb_result kerb_stepper_init_hz(kerb_stepper *stepper, int hz, int max_steps);

/** Forgets accumulated time and the statistics; keeps dt and max_steps. */
KERB_API void kerb_stepper_reset(kerb_stepper *stepper);

/** Adds one frame's elapsed time in seconds (>= 0; rounded to the nearest
 *  nanosecond; frames longer than KERB_STEPPER_MAX_FRAME are clamped to it)
 *  and fills *frame with the steps to run now and alpha.
 *  A NaN, negative or infinite frame time is rejected: the function returns
 *  KERB_ERROR_INVALID_DT, accumulates nothing, counts the frame in
 *  rejected_frames and still fills *frame (0 steps, the current alpha) so
 *  the game can draw and carry on. Returns KERB_ERROR_NULL_ARGUMENT if
 *  stepper or frame is NULL. */
KERB_API kerb_result kerb_stepper_advance(kerb_stepper *stepper, double frame_seconds, kerb_stepper_frame *frame);

/** As kerb_stepper_advance() with the frame time in integer nanoseconds
 *  (>= 0; negative is rejected the same way). Exact for any split. */
KERB_API kerb_result kerb_stepper_advance_ns(kerb_stepper *stepper, int64_t frame_ns, kerb_stepper_frame *frame);

/** Current interpolation factor: accumulator / step_units, in [0, 1). */
KERB_API double kerb_stepper_alpha(const kerb_stepper *stepper);

/** Simulated time stepped so far (s): total_steps * dt. */
KERB_API double kerb_stepper_time(const kerb_stepper *stepper);

/** Total time dropped by the cap so far (s): dropped_steps * dt. */
KERB_API double kerb_stepper_dropped_time(const kerb_stepper *stepper);

/* ------------------------------------------------------------------------ */
/* Interpolation for drawing                                                */
/* ------------------------------------------------------------------------ */

/** Linear interpolation a + (b - a) * alpha; exactly a at alpha = 0. */
KERB_API double kerb_lerp(double a, double b, double alpha);

/** Angle interpolation the short way round (rad): from a towards the angle
 *  of b that lies within pi of a. The result is a + alpha * d with
 *  d = b - a reduced to [-pi, pi]; it is not wrapped, so near alpha = 1 it
 *  may differ from b by a multiple of 2 pi (the same direction). Exactly a
 *  at alpha = 0. Headings from kerb are kept in (-pi, pi], so a car crossing
 *  +-pi would spin the long way with a plain lerp. */
KERB_API double kerb_lerp_angle(double a, double b, double alpha);

/** Interpolates a wheel's rotation angle (rad) over `dt` seconds of
 *  simulation, knowing its spin (rad/s) at both ends. kerb wraps rotation to
 *  [0, 2 pi), and a fast wheel turns more than half a revolution per step
 *  (at 60 Hz, beyond about 60 km/h), so the short way round would run
 *  backwards. Instead the total turn is taken as the wrapped difference plus
 *  the whole number of revolutions that brings it closest to the trapezoid
 *  estimate (spin_a + spin_b) / 2 * dt. Falls back to the short way when dt
 *  is not positive and finite. Result wrapped to [0, 2 pi). */
KERB_API double kerb_lerp_wheel_rotation(double rotation_a, double spin_a, double rotation_b, double spin_b, double dt,
                                         double alpha);

/** Interpolates a body state: position, velocity and yaw rate linearly,
 *  heading the short way (kerb_lerp_angle, then wrapped to (-pi, pi]).
 *  alpha is clamped to [0, 1]; NULL arguments give a zero state. */
KERB_API kerb_body_state kerb_body_state_lerp(const kerb_body_state *a, const kerb_body_state *b, double alpha);

/** What is needed to draw a car. */
typedef struct kerb_car_pose {
    kerb_vec2 position; /**< centre of mass, world (m) */
    double heading;     /**< car's x axis from world +x (rad), in (-pi, pi] */
    /** Each wheel's road-wheel steer angle (rad), positive left. */
    double wheel_steer[KERB_WHEEL_COUNT];
    /** Each wheel's rotation angle for drawing the tread (rad), [0, 2 pi). */
    double wheel_rotation[KERB_WHEEL_COUNT];
    /** Each wheel's contact patch, world (m), from the interpolated pose. */
    kerb_vec2 wheel_position[KERB_WHEEL_COUNT];
} kerb_car_pose;

/** The pose of a car as it is now (no interpolation). */
KERB_API kerb_result kerb_car_pose_get(const kerb_car *car, kerb_car_pose *pose);

/** Interpolates between two snapshots of the same car: `a` taken before the
 *  last step(s) and `b` after (alpha from kerb_stepper_frame; clamped to
 *  [0, 1]). Body pose as kerb_body_state_lerp(); steer angles linearly; wheel
 *  rotation by kerb_lerp_wheel_rotation() with dt = b->time - a->time (the
 *  cars' own clocks, so any number of steps between the snapshots works as
 *  long as no wheel's turn differs from the estimate by half a revolution).
 *  Wheel positions come from the interpolated pose and a's model.
 *  Returns KERB_ERROR_NULL_ARGUMENT or KERB_ERROR_UNINITIALIZED (a car that
 *  was never initialised); *pose is untouched then. */
KERB_API kerb_result kerb_car_pose_lerp(const kerb_car *a, const kerb_car *b, double alpha, kerb_car_pose *pose);

/* ------------------------------------------------------------------------ */
/* Input recording                                                          */
/* ------------------------------------------------------------------------ */

/** What a recorder call can report. */
typedef enum kerb_record_result {
    KERB_RECORD_OK = 0,
    KERB_RECORD_NULL_ARGUMENT, /**< a required pointer was NULL */
    KERB_RECORD_INVALID_RATE,  /**< hz not finite or <= 0 */
    KERB_RECORD_INVALID_INPUT, /**< an input value is NaN or infinite */
    KERB_RECORD_BUFFER_FULL,   /**< the text does not fit in the buffer */
    KERB_RECORD_FILE_ERROR     /**< writing to the FILE* failed */
} kerb_record_result;

/** A short English name of a recorder result. Never NULL. */
KERB_API const char *kerb_record_result_string(kerb_record_result result);

/**
 * Writes an input script, the CSV that kerb-replay reads:
 *
 *     # kerb input script
 *     # hz = 60
 *     t,throttle,brake,steer,handbrake,gear
 *     0,1,0,0,0,
 *     0.5,1,0,0.25,0,
 *
 * One row per step i, at t = (double)i / hz, holding until the next row;
 * kerb-replay at --hz equal to the same hz applies at step i exactly the row
 * written for it. Every number is printed with %.17g so each double reads
 * back to the same bits; gear is an integer, or an empty cell for
 * KERB_GEAR_AUTOMATIC. Values are clamped to the script's ranges (throttle,
 * brake, handbrake 0..1, steer -1..1, gear -1..KERB_MAX_GEARS) the way
 * kerb_car_step() clamps them, so the recorded run and its replay see the
 * same inputs (a gear above the car's gear_count is clamped by the car in
 * both runs).
 * With `compact` set, a row equal to the previous row is skipped (it would
 * change nothing).
 *
 * Output goes to a caller-provided char buffer (kept NUL-terminated), to a
 * FILE*, or to both. If a row does not fit in the buffer or the file write
 * fails, that row is not written to the buffer, the recorder stops (every
 * later call returns the same error) and the text so far remains a valid
 * script of the first `steps` steps. Caller-owned; treat fields as read-only.
 */
typedef struct kerb_input_recorder {
    double hz;                 /**< steps per second (> 0) */
    char *buffer;              /**< caller's buffer, or NULL */
    size_t capacity;           /**< size of buffer (bytes, including the NUL) */
    size_t length;             /**< bytes of text in buffer, excluding the NUL */
    FILE *file;                /**< caller's stream, or NULL; never closed here */
    int compact;               /**< skip rows equal to the previous one */
    int64_t steps;             /**< steps recorded (index of the next step) */
    int64_t rows;              /**< data rows written */
    kerb_car_input last;       /**< the last row written (clamped) */
    kerb_record_result status; /**< KERB_RECORD_OK until something failed */
} kerb_input_recorder;

/** Starts a recording at `hz` steps per second into `buffer` (capacity
 *  bytes; may be NULL with capacity 0) and/or `file` (may be NULL), and
 *  writes the comment lines and the header. At least one of buffer and file
 *  must be given. On an error other than BUFFER_FULL/FILE_ERROR, *recorder
 *  is untouched; on those two it is set up in the failed state. */
KERB_API kerb_record_result kerb_input_recorder_init(kerb_input_recorder *recorder, double hz, char *buffer,
                                                     size_t capacity, FILE *file, int compact);

/** Records the input of the next step (call once per successful
 *  kerb_car_step(), with the same input). A NaN or infinite value returns
 *  KERB_RECORD_INVALID_INPUT and records nothing (kerb_car_step() rejects
 *  such input too, so the step did not happen either). */
KERB_API kerb_record_result kerb_input_recorder_record(kerb_input_recorder *recorder, const kerb_car_input *input);

/** Writes a closing comment "# steps = N, duration = S" (S = N / hz, %.17g),
 *  and flushes the file. Replay the script with --duration S (kerb-replay
 *  runs round(S * hz) = N steps). */
KERB_API kerb_record_result kerb_input_recorder_finish(kerb_input_recorder *recorder);

/** Recorded simulation time (s): steps / hz. */
KERB_API double kerb_input_recorder_duration(const kerb_input_recorder *recorder);

#ifdef __cplusplus
}
#endif

#endif /* KERB_KERB_LOOP_H */
