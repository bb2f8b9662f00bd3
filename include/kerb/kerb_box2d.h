/* SPDX-License-Identifier: MIT */
/*
 * kerb_box2d - kerb cars as Box2D 2.4 rigid bodies.
 *
 * The adapter owns a b2World with zero gravity (a top-down world). Each car
 * is a dynamic box body whose mass, centre of mass and yaw inertia are exactly
 * those of the car's def; every physics sub-step the adapter reads the body's
 * state, lets kerb compute the tyre, drivetrain and resistance forces
 * (kerb_car_compute_forces()), applies them to the body and steps Box2D.
 * Box2D resolves what kerb does not model: walls and car-versus-car contact.
 *
 * The header is plain C99 and compiles as C++. The adapter is one C++
 * translation unit; a C program links kerb::box2d like any C library.
 *
 * Usage:
 *
 *     kerb_b2_world_def wd = kerb_b2_default_world_def();
 *     kerb_b2_world *world = kerb_b2_world_create(&wd);
 *     kerb_b2_world_set_track(world, &track);       // optional: walls, surfaces
 *     kerb_car car;                                 // caller-owned, outlives the world's use of it
 *     kerb_car_init(&car, &model, pos, heading);
 *     kerb_b2_car *body = kerb_b2_car_add(world, &car);
 *     for (;;) {                                    // fixed 60 Hz loop
 *         kerb_car_input in[1] = {...};             // one per car, in add order
 *         kerb_b2_world_step(world, in, 1.0 / 60.0, KERB_B2_WORLD_SUBSTEPS);
 *         for (int i = 0; i < kerb_b2_world_hit_count(world); ++i) ...;
 *         for (int i = 0; i < kerb_b2_world_contact_event_count(world); ++i) ...;
 *         // draw car.body (updated every step)
 *     }
 *     kerb_b2_world_destroy(world);
 *
 * Units are SI as in kerb.h (metres, seconds, kilograms, newtons, radians);
 * Box2D is run at 1 Box2D unit = 1 metre.
 *
 * Numerics (read this once):
 *   - Sub-steps. One kerb_b2_world_step() of dt runs `substeps` equal
 *     sub-steps of h = dt / substeps. In each: read the body state, compute
 *     forces over h, apply them, b2World::Step(h), copy the state back into
 *     car->body. Use the same h as kerb's own integrator for the same
 *     handling: kerb_car_step() splits dt into ceil(dt / def.max_substep)
 *     sub-steps, which is what KERB_B2_WORLD_SUBSTEPS picks per car (the
 *     largest count over the cars in the world) unless the def overrides it.
 *   - Integration. Box2D 2.4 integrates v += h*F/m, then x += h*v
 *     (semi-implicit Euler), like kerb. The adapter sets linear and angular
 *     damping to zero and applies kerb's total force at the centre of mass
 *     and its total torque about it (kerb_car_forces, both summed in
 *     double: a wheel's force applied at its world point would take its
 *     lever arm from float coordinates, which far from the origin turned a
 *     straight launch into a spin). Box2D stores state in float: expect
 *     differences from kerb_car_step() of the order of 1e-6 relative.
 *   - Far from the origin. Positions are bounded, not shifted: cars and
 *     tracks must lie within |x|, |y| <= KERB_MAX_POSITION (1e5 m), where
 *     float's spacing is 8 mm; a launch there covers the distance it
 *     covers at the origin within millimetres. The adapter has no movable
 *     world origin.
 *   - Speed cap. Box2D limits a body's travel to b2_maxTranslation = 2 m per
 *     Box2D step and its rotation to pi/2 per step; faster motion is
 *     silently clipped. So the top speed a Box2D step can carry is
 *     2 m / h: 120 m/s with one sub-step at 60 Hz, 480 m/s with four.
 *     kerb_b2_max_speed() gives the figure. kerb_b2_world_step() keeps every
 *     car below KERB_B2_SPEED_MARGIN of the cap by raising the sub-step count
 *     for that step when needed (kerb_b2_world_last_substeps() reports the
 *     count used, at most KERB_B2_MAX_SUBSTEPS), so no car is ever clipped.
 *   - Sleeping. Car bodies are never allowed to sleep (a parked car with the
 *     engine idling must still respond to input on the next step); the track
 *     body is static.
 *   - Tunnelling. Box2D sweeps dynamic bodies against static ones
 *     (continuous collision); cars are also flagged as bullets by default so
 *     that fast cars do not pass through each other either.
 *   - Determinism. The same inputs on the same build give the same result;
 *     nothing depends on time or addresses.
 */
#ifndef KERB_KERB_BOX2D_H
#define KERB_KERB_BOX2D_H

#include "kerb/kerb.h"
#include "kerb/kerb_track.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Box2D's per-step travel limit b2_maxTranslation (m). */
#define KERB_B2_MAX_TRANSLATION 2.0

/** Box2D's per-step rotation limit b2_maxRotation (rad). */
#define KERB_B2_MAX_ROTATION (0.5 * 3.14159265358979323846)

/** kerb_b2_world_step() keeps each car's travel per sub-step below this share
 *  of KERB_B2_MAX_TRANSLATION (and its rotation below this share of
 *  KERB_B2_MAX_ROTATION), raising the sub-step count when needed. */
#define KERB_B2_SPEED_MARGIN 0.75

/** Pass as `substeps` to kerb_b2_world_step() to use the world def's
 *  sub-step rule (def.substeps, or the cars' max_substep when that is 0). */
#define KERB_B2_WORLD_SUBSTEPS 0

/** Largest number of sub-steps one kerb_b2_world_step() runs. */
#define KERB_B2_MAX_SUBSTEPS 64

/** Fastest linear speed (m/s) and yaw rate (rad/s) a car may be added or
 *  placed with (kerb_b2_car_add(), kerb_b2_car_set_state()): far beyond
 *  any car, within what Box2D's float carries. */
#define KERB_B2_MAX_STATE_SPEED 1e4
#define KERB_B2_MAX_STATE_YAW_RATE 1e3

/** Settings of an adapter world. Start from kerb_b2_default_world_def(). */
typedef struct kerb_b2_world_def {
    /** Box2D velocity-constraint iterations per sub-step (>= 1; default 8). */
    int velocity_iterations;
    /** Box2D position-constraint iterations per sub-step (>= 1; default 3). */
    int position_iterations;
    /** Sub-steps per kerb_b2_world_step() when it is passed
     *  KERB_B2_WORLD_SUBSTEPS (0..KERB_B2_MAX_SUBSTEPS). 0 (the default) means
     *  "as kerb's own integrator would": ceil(dt / max_substep) with the
     *  smallest def.max_substep of the cars in the world. */
    int substeps;
    /** Friction coefficient of a car's body against walls and other cars
     *  (Box2D mixes two fixtures as sqrt(a*b); >= 0; default 0.3). */
    double car_friction;
    /** Restitution of a car's body (Box2D takes the larger of two fixtures;
     *  0..1; default 0.2). */
    double car_restitution;
    /** Friction coefficient of walls (>= 0; default 0.3). */
    double wall_friction;
    /** Restitution of walls (0..1; default 0.1). */
    double wall_restitution;
    /** Impacts slower than this are not bounced (Box2D's restitution
     *  threshold) (m/s, >= 0; default 1). */
    double restitution_threshold;
    /** Flag cars as Box2D bullets: continuous collision between cars too
     *  (0 or 1; default 1). Car-versus-wall is always continuous. */
    int bullet_cars;
    /** Capacity of the hit buffer per kerb_b2_world_step(), and of the
     *  contact-event buffer, and the most contacts followed at once (>= 1;
     *  default 256). Hits and events beyond it are counted in
     *  kerb_b2_world_hits_dropped() and
     *  kerb_b2_world_contact_events_dropped(). */
    int max_hits;
    /** Contacts that begin with a closing speed below this are not reported
     *  as hits: a car scraping along a wall touches edge after edge at about
     *  zero speed (m/s, >= 0; default 0.25). */
    double min_hit_speed;
} kerb_b2_world_def;

/** Opaque: a Box2D world with kerb cars and a track. */
typedef struct kerb_b2_world kerb_b2_world;

/** Opaque: one car's Box2D body, owned by its world. */
typedef struct kerb_b2_car kerb_b2_car;

/** Default settings (values listed at each field). */
KERB_API kerb_b2_world_def kerb_b2_default_world_def(void);

/** Creates a world. Returns NULL if def is NULL or invalid, or out of memory. */
KERB_API kerb_b2_world *kerb_b2_world_create(const kerb_b2_world_def *def);

/** Destroys a world with all its bodies. The kerb_cars stay the caller's.
 *  NULL is ignored. */
KERB_API void kerb_b2_world_destroy(kerb_b2_world *world);

/** Replaces the walls with those of *track and uses its zones for the surface
 *  under each wheel on every sub-step (kerb_track_surface_contact()). Each
 *  wall becomes a pair of Box2D chains, one per side (a 2.4 chain collides
 *  on one side only), on one static body; closed walls become loops.
 *  Consecutive points closer than 1 cm are merged; a wall left with fewer
 *  than 2 distinct points (3 for a closed one) is skipped.
 *  The track must outlive its use by the world (it is not copied). NULL
 *  removes the walls and makes every surface asphalt.
 *  Returns KERB_ERROR_NULL_ARGUMENT without a world, KERB_ERROR_INVALID_INPUT
 *  (and changes nothing) if a wall's span lies outside the points or a point
 *  is not finite or has |x| or |y| past KERB_MAX_POSITION. */
KERB_API kerb_result kerb_b2_world_set_track(kerb_b2_world *world, const kerb_track *track);

/** The track set with kerb_b2_world_set_track() (NULL if none). */
KERB_API const kerb_track *kerb_b2_world_track(const kerb_b2_world *world);

/** Adds a car. *car must be initialised (kerb_car_init()), be in no other
 *  world, and stay valid and in place until the car is removed or the world
 *  destroyed. Its model must outlive that too. The body starts
 *  at car->body: pose, velocity and yaw rate. Its fixture is a box of
 *  body.length x body.width centred on the centre of mass, and its mass data
 *  are set to exactly body.mass and body.yaw_inertia with the centre of mass
 *  at the body origin. The car's index (for inputs and hits) is the number
 *  of cars before it. Returns NULL on a NULL or uninitialised car, a car
 *  already in this world, one whose car->body kerb_b2_car_set_state() would
 *  refuse, or out of memory. */
KERB_API kerb_b2_car *kerb_b2_car_add(kerb_b2_world *world, kerb_car *car);

/** Removes a car and its body. The cars after it move down one index.
 *  Returns KERB_ERROR_NULL_ARGUMENT for NULL. */
KERB_API kerb_result kerb_b2_car_remove(kerb_b2_world *world, kerb_b2_car *car);

/** Number of cars in the world. */
KERB_API int kerb_b2_world_car_count(const kerb_b2_world *world);

/** The car at an index (0..count-1), NULL out of range. */
KERB_API kerb_b2_car *kerb_b2_world_car(const kerb_b2_world *world, int index);

/** Index of a car in its world (its slot in the inputs array). */
KERB_API int kerb_b2_car_index(const kerb_b2_car *car);

/** The caller's kerb_car this body drives. */
KERB_API kerb_car *kerb_b2_car_kerb(const kerb_b2_car *car);

/** Moves the body to a new state (teleport: pose, velocity, yaw rate) and
 *  copies it into the kerb_car. Wheel spins are left alone.
 *  KERB_ERROR_INVALID_STATE (and nothing moves) for a non-finite state, a
 *  position with |x| or |y| past KERB_MAX_POSITION, a speed past
 *  KERB_B2_MAX_STATE_SPEED or a yaw rate past KERB_B2_MAX_STATE_YAW_RATE. */
KERB_API kerb_result kerb_b2_car_set_state(kerb_b2_car *car, const kerb_body_state *state);

/** The body's current state read from Box2D (the same as car->body after a
 *  step, before any change by the caller). */
KERB_API kerb_body_state kerb_b2_car_state(const kerb_b2_car *car);

/** Forces applied during the last sub-step (for drawing or telemetry). */
KERB_API kerb_car_forces kerb_b2_car_last_forces(const kerb_b2_car *car);

/** Surface under each wheel during the last sub-step. */
KERB_API void kerb_b2_car_surfaces(const kerb_b2_car *car, kerb_surface_type types[KERB_WHEEL_COUNT]);

/** Advances the world by dt (s) in `substeps` equal sub-steps
 *  (1..KERB_B2_MAX_SUBSTEPS, or KERB_B2_WORLD_SUBSTEPS for the def's rule);
 *  each sub-step must be KERB_MIN_DT <= dt/substeps <= KERB_MAX_DT. The count is raised
 *  for this step when a car would otherwise come within
 *  KERB_B2_SPEED_MARGIN of Box2D's speed or rotation cap (see the top of
 *  this header). inputs holds one input per car in index order (may be NULL
 *  when there are no cars). Clears and refills the hit buffer.
 *  Errors (nothing moves): KERB_ERROR_NULL_ARGUMENT, KERB_ERROR_INVALID_DT,
 *  KERB_ERROR_INVALID_INPUT (an input holds NaN or infinity, or substeps is
 *  out of range). KERB_ERROR_INVALID_STATE if a body's state became
 *  non-finite (that car gets no forces; the others step on). */
KERB_API kerb_result kerb_b2_world_step(kerb_b2_world *world, const kerb_car_input *inputs, double dt, int substeps);

/** Sub-steps the last kerb_b2_world_step() actually ran. */
KERB_API int kerb_b2_world_last_substeps(const kerb_b2_world *world);

/** Top speed Box2D can carry in a step of h seconds: KERB_B2_MAX_TRANSLATION
 *  / h (m/s). kerb_b2_world_step() keeps cars below KERB_B2_SPEED_MARGIN of
 *  kerb_b2_max_speed(dt / substeps). */
KERB_API double kerb_b2_max_speed(double h);

/* ------------------------------------------------------------------------ */
/* Hits: new contacts of a car with a wall or another car                   */
/* ------------------------------------------------------------------------ */

/** One new Box2D contact of a car during the last kerb_b2_world_step(),
 *  for impacts: a car-versus-car contact gives one hit for each car. A
 *  Box2D contact that stays touching is reported once, when it begins; a
 *  car sliding along a wall meets edge after edge, each a new Box2D
 *  contact, so for scrapes use the contact events below, which follow a
 *  contact with a wall or car from its begin to its end. */
typedef struct kerb_b2_hit {
    int car;               /**< index of the car that was hit */
    int other_car;         /**< index of the other car, or -1 for a wall */
    kerb_vec2 point;       /**< contact point, world (m) */
    kerb_vec2 normal;      /**< unit normal, world, pointing into this car
                               (the direction the contact pushes it) */
    double approach_speed; /**< closing speed along the normal just before
                                contact (m/s, >= 0) */
    double normal_impulse; /**< normal impulse the contact gave this car from
                                its start to the end of the step (N*s, >= 0) */
    double time;           /**< time since the start of the step at the
                               sub-step in which it began (s) */
} kerb_b2_hit;

/** Number of hits recorded by the last kerb_b2_world_step(). */
KERB_API int kerb_b2_world_hit_count(const kerb_b2_world *world);

/** Hit i (0..count-1) of the last step; a zeroed hit with car = -1 out of
 *  range. */
KERB_API kerb_b2_hit kerb_b2_world_hit(const kerb_b2_world *world, int i);

/** Hits of the last step that did not fit into def.max_hits. */
KERB_API int kerb_b2_world_hits_dropped(const kerb_b2_world *world);

/* ------------------------------------------------------------------------ */
/* Contact events: begin, persist and end of a car's contact                */
/* ------------------------------------------------------------------------ */

/** What a contact event reports. */
typedef enum kerb_b2_contact_phase {
    KERB_B2_CONTACT_BEGIN = 0,   /**< the car started touching the wall or car */
    KERB_B2_CONTACT_PERSIST = 1, /**< still touching at the end of this step */
    KERB_B2_CONTACT_END = 2      /**< no longer touching at the end of this step */
} kerb_b2_contact_phase;

/** One event of a contact between a car and one wall (all of that wall's
 *  edges, on both sides) or another car. Unlike a hit, a contact is the
 *  whole touch: a car scraping along a wall from edge to edge is one
 *  contact, with one BEGIN, a PERSIST for every later step that ends
 *  touching, and one END. Every kerb_b2_world_step() reports each contact
 *  that touched during it once: BEGIN in the step it began (and END as well
 *  if it also ended then), PERSIST or END in the steps after. A
 *  car-versus-car contact gives events for each car. Speeds and the
 *  contact's geometry are read at the end of the step (at the last
 *  sub-step that touched, for END). */
typedef struct kerb_b2_contact_event {
    kerb_b2_contact_phase phase; /**< begin, persist or end */
    int id;                      /**< the same for every event of one contact; unique in the world */
    int car;                     /**< index of the car */
    int other_car;               /**< index of the other car, or -1 for a wall */
    int wall;                    /**< index of the wall in the track, or -1 for a car */
    kerb_vec2 point;             /**< mean contact point, world (m) */
    kerb_vec2 normal;            /**< unit normal, world, pointing into this car */
    /** BEGIN: closing speed along the normal when it began (m/s, >= 0);
     *  0 for the other phases. */
    double approach_speed;
    /** Relative speed along the normal, positive closing (m/s). */
    double normal_speed;
    /** Sliding speed along the contact, across the normal (m/s, >= 0): a
     *  scrape's speed, for sparks and scraping sound. */
    double tangential_speed;
    double normal_impulse; /**< normal impulse on this car during this step (N*s, >= 0) */
    double duration;       /**< time since the contact began (s); END: its whole length */
    double time;           /**< time since the start of the step at the sub-step it refers to (s) */
} kerb_b2_contact_event;

/** Number of contact events of the last kerb_b2_world_step() (at most
 *  def.max_hits; the rest are counted in
 *  kerb_b2_world_contact_events_dropped()). */
KERB_API int kerb_b2_world_contact_event_count(const kerb_b2_world *world);

/** Contact event i (0..count-1) of the last step, contacts in the order
 *  they began; out of range a zeroed event with car = -1. */
KERB_API kerb_b2_contact_event kerb_b2_world_contact_event(const kerb_b2_world *world, int i);

/** Contact events of the last step that did not fit into def.max_hits. */
KERB_API int kerb_b2_world_contact_events_dropped(const kerb_b2_world *world);

/* ------------------------------------------------------------------------ */
/* Box2D access (C++)                                                       */
/* ------------------------------------------------------------------------ */

/** The b2World* (as void* so that C can hold it). Adding bodies and joints
 *  of your own is fine; do not destroy the adapter's bodies or replace its
 *  contact listener. */
KERB_API void *kerb_b2_world_b2world(const kerb_b2_world *world);

/** The car's b2Body* (as void*). */
KERB_API void *kerb_b2_car_b2body(const kerb_b2_car *car);

#ifdef __cplusplus
}
#endif

/* Typed accessors for C++ code that includes <box2d/box2d.h> (or
 * b2_world.h and b2_body.h) before this header. */
#if defined(__cplusplus) && defined(B2_WORLD_H) && defined(B2_BODY_H)
inline b2World *kerb_b2_world_get_b2world(const kerb_b2_world *world) {
    return static_cast<b2World *>(kerb_b2_world_b2world(world));
}
inline b2Body *kerb_b2_car_get_b2body(const kerb_b2_car *car) { return static_cast<b2Body *>(kerb_b2_car_b2body(car)); }
#endif

#endif /* KERB_KERB_BOX2D_H */
