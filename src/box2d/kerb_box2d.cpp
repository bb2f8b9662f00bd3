/* SPDX-License-Identifier: MIT */
// kerb_box2d: kerb cars as Box2D 2.4 bodies. The one translation unit that
// talks to Box2D; everything it exports is the C API of kerb_box2d.h.
#include "kerb/kerb_box2d.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

namespace {

// Consecutive wall points closer than this are merged (Box2D refuses chain
// edges shorter than b2_linearSlop).
const double kMinWallEdge = 0.01;

bool is_finite(double x) { return std::isfinite(x); }

b2Vec2 to_b2(kerb_vec2 v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

kerb_vec2 to_kerb(const b2Vec2 &v) {
    kerb_vec2 r;
    r.x = static_cast<double>(v.x);
    r.y = static_cast<double>(v.y);
    return r;
}

bool input_ok(const kerb_car_input &in) {
    return is_finite(in.throttle) && is_finite(in.brake) && is_finite(in.steer) && is_finite(in.handbrake);
}

bool state_ok(const kerb_body_state &s) {
    return is_finite(s.position.x) && is_finite(s.position.y) && is_finite(s.heading) && is_finite(s.velocity.x) &&
           is_finite(s.velocity.y) && is_finite(s.yaw_rate);
}

bool position_ok(kerb_vec2 p) {
    return is_finite(p.x) && is_finite(p.y) && std::fabs(p.x) <= KERB_MAX_POSITION &&
           std::fabs(p.y) <= KERB_MAX_POSITION;
}

// What a caller may place a body at: within the float-safe position bound,
// and velocities that float carries (Box2D asserts on an infinite one).
bool placeable(const kerb_body_state &s) {
    return state_ok(s) && position_ok(s.position) &&
           std::hypot(s.velocity.x, s.velocity.y) <= KERB_B2_MAX_STATE_SPEED &&
           std::fabs(s.yaw_rate) <= KERB_B2_MAX_STATE_YAW_RATE;
}

class HitListener : public b2ContactListener {
  public:
    explicit HitListener(kerb_b2_world *world) : world_(world) {}
    void PreSolve(b2Contact *contact, const b2Manifold *old_manifold) override;
    void PostSolve(b2Contact *contact, const b2ContactImpulse *impulse) override;

  private:
    kerb_b2_world *world_;
};

} // namespace

struct kerb_b2_car {
    kerb_b2_world *world;
    kerb_car *car;
    b2Body *body;
    int index;
    kerb_car_forces forces;
    kerb_surface_type surfaces[KERB_WHEEL_COUNT];
};

// One contact followed from begin to end: a car with one wall (any of its
// edges and sides) or with another car.
struct kerb_b2_contact_track {
    kerb_b2_car *car;
    kerb_b2_car *other; // NULL for a wall
    int wall;           // -1 for a car
    int id;
    bool active;         // its BEGIN has been reported
    bool touched;        // touched during the current step
    bool touching;       // touching after the latest sub-step
    double begin_time;   // world time of the sub-step it began in (s)
    double last_time;    // world time of the latest sub-step it touched in (s)
    double approach;     // closing speed at its first touch (m/s)
    double impulse;      // normal impulse during the current step (N*s)
    double substep_time; // time since the step's start of the latest sub-step it touched in (s)
    kerb_vec2 point, normal;
    double normal_speed, tangential_speed;
};

struct kerb_b2_world {
    explicit kerb_b2_world(const kerb_b2_world_def &d)
        : def(d), world(b2Vec2(0.0f, 0.0f)), listener(this), track_body(NULL), track(NULL), dropped(0),
          last_substeps(0), substep_time(0.0), time(0.0), next_contact_id(0), events_dropped(0) {}

    kerb_b2_world_def def;
    b2World world;
    HitListener listener;
    b2Body *track_body;
    const kerb_track *track;
    std::vector<kerb_b2_car *> cars;
    std::vector<kerb_b2_hit> hits;
    // kerb_cars_compute_forces()'s arguments and results, one per car.
    std::vector<kerb_car *> car_ptrs;
    std::vector<kerb_body_state> bodies;
    std::vector<kerb_surface_contact> contacts;
    std::vector<kerb_car_forces> forces;
    std::vector<kerb_result> results;
    // The contact behind each hit (as void*: a vector of a Box2D type would
    // be exported from a shared library along with the Box2D type).
    std::vector<const void *> hit_contacts;
    int dropped;
    int last_substeps;
    double substep_time;
    double time; // world time at the end of the latest sub-step (s)
    // Contacts followed, and the events of the last step.
    std::vector<kerb_b2_contact_track> contact_tracks;
    std::vector<kerb_b2_contact_event> events;
    int next_contact_id;
    int events_dropped;

    kerb_b2_car *car_of(b2Body *body) const {
        const uintptr_t p = body->GetUserData().pointer;
        if (p == 0) return NULL;
        // Only trust the pointer if it is one of ours: users may put their
        // own bodies (with their own user data) into the world.
        for (size_t i = 0; i < cars.size(); ++i)
            if (reinterpret_cast<uintptr_t>(cars[i]) == p) return cars[i];
        return NULL;
    }

    // The followed contact of car with other (NULL: wall `wall`), made if
    // new; NULL when def.max_hits contacts are already followed.
    kerb_b2_contact_track *contact_track(kerb_b2_car *car, kerb_b2_car *other, int wall) {
        for (size_t i = 0; i < contact_tracks.size(); ++i) {
            kerb_b2_contact_track &t = contact_tracks[i];
            if (t.car == car && t.other == other && t.wall == wall) return &t;
        }
        if (contact_tracks.size() >= static_cast<size_t>(def.max_hits)) return NULL;
        kerb_b2_contact_track t;
        t.car = car;
        t.other = other;
        t.wall = wall;
        t.id = -1;
        t.active = t.touched = t.touching = false;
        t.begin_time = t.last_time = t.approach = t.impulse = t.substep_time = 0.0;
        t.point.x = t.point.y = t.normal.x = t.normal.y = 0.0;
        t.normal_speed = t.tangential_speed = 0.0;
        contact_tracks.push_back(t); // capacity reserved at creation: never allocates
        return &contact_tracks.back();
    }

    // The wall a track fixture belongs to, or -1 for any other fixture.
    int wall_of(b2Fixture *f) const {
        if (f->GetBody() != track_body) return -1;
        return static_cast<int>(f->GetUserData().pointer) - 1;
    }

    void add_hit(const b2Contact *contact, const kerb_b2_hit &hit) {
        if (hits.size() >= static_cast<size_t>(def.max_hits)) {
            ++dropped;
            return;
        }
        hits.push_back(hit); // capacity reserved at creation: never allocates
        hit_contacts.push_back(contact);
    }
};

namespace {

void HitListener::PreSolve(b2Contact *contact, const b2Manifold *old_manifold) {
    // A hit is a contact that starts touching: it had no points last time.
    if (old_manifold->pointCount > 0) return;
    const b2Manifold *manifold = contact->GetManifold();
    if (manifold->pointCount == 0) return;
    b2Body *body_a = contact->GetFixtureA()->GetBody();
    b2Body *body_b = contact->GetFixtureB()->GetBody();
    kerb_b2_car *car_a = world_->car_of(body_a);
    kerb_b2_car *car_b = world_->car_of(body_b);
    if (!car_a && !car_b) return;

    b2WorldManifold wm;
    contact->GetWorldManifold(&wm);
    b2Vec2 point(0.0f, 0.0f);
    double approach = 0.0;
    for (int i = 0; i < manifold->pointCount; ++i) {
        point += wm.points[i];
        // wm.normal points from A to B; a negative relative normal velocity closes.
        const b2Vec2 rel = body_b->GetLinearVelocityFromWorldPoint(wm.points[i]) -
                           body_a->GetLinearVelocityFromWorldPoint(wm.points[i]);
        const double vn = static_cast<double>(b2Dot(rel, wm.normal));
        if (-vn > approach) approach = -vn;
    }
    point *= 1.0f / static_cast<float>(manifold->pointCount);
    // A followed contact's closing speed at its first touch, before the
    // solver takes it away.
    const int wall_a = world_->wall_of(contact->GetFixtureA());
    const int wall_b = world_->wall_of(contact->GetFixtureB());
    kerb_b2_contact_track *tracks[2] = {NULL, NULL};
    if (car_a && (car_b || wall_b >= 0)) tracks[0] = world_->contact_track(car_a, car_b, car_b ? -1 : wall_b);
    if (car_b && (car_a || wall_a >= 0)) tracks[1] = world_->contact_track(car_b, car_a, car_a ? -1 : wall_a);
    for (int i = 0; i < 2; ++i)
        if (tracks[i] && !tracks[i]->active) tracks[i]->approach = std::max(tracks[i]->approach, approach);
    if (approach < world_->def.min_hit_speed) return;

    kerb_b2_hit hit;
    hit.point = to_kerb(point);
    hit.approach_speed = approach;
    hit.normal_impulse = 0.0;
    hit.time = world_->substep_time;
    const kerb_vec2 n = to_kerb(wm.normal);
    if (car_a) {
        hit.car = car_a->index;
        hit.other_car = car_b ? car_b->index : -1;
        hit.normal.x = -n.x; // A is pushed against the A-to-B normal
        hit.normal.y = -n.y;
        world_->add_hit(contact, hit);
    }
    if (car_b) {
        hit.car = car_b->index;
        hit.other_car = car_a ? car_a->index : -1;
        hit.normal = n;
        world_->add_hit(contact, hit);
    }
}

void HitListener::PostSolve(b2Contact *contact, const b2ContactImpulse *impulse) {
    double sum = 0.0;
    for (int i = 0; i < impulse->count; ++i) sum += static_cast<double>(impulse->normalImpulses[i]);
    kerb_b2_car *car_a = world_->car_of(contact->GetFixtureA()->GetBody());
    kerb_b2_car *car_b = world_->car_of(contact->GetFixtureB()->GetBody());
    const int wall_a = world_->wall_of(contact->GetFixtureA());
    const int wall_b = world_->wall_of(contact->GetFixtureB());
    if (car_a && (car_b || wall_b >= 0)) {
        kerb_b2_contact_track *t = world_->contact_track(car_a, car_b, car_b ? -1 : wall_b);
        if (t) t->impulse += sum;
    }
    if (car_b && (car_a || wall_a >= 0)) {
        kerb_b2_contact_track *t = world_->contact_track(car_b, car_a, car_a ? -1 : wall_a);
        if (t) t->impulse += sum;
    }
    if (world_->hits.empty()) return;
    for (size_t i = 0; i < world_->hits.size(); ++i)
        if (world_->hit_contacts[i] == contact) world_->hits[i].normal_impulse += sum;
}

kerb_body_state read_state(const b2Body *body) {
    kerb_body_state s;
    s.position = to_kerb(body->GetPosition());
    s.heading = kerb_wrap_angle(static_cast<double>(body->GetAngle()));
    s.velocity = to_kerb(body->GetLinearVelocity());
    s.yaw_rate = static_cast<double>(body->GetAngularVelocity());
    return s;
}

bool def_ok(const kerb_b2_world_def &d) {
    return d.velocity_iterations >= 1 && d.position_iterations >= 1 && d.substeps >= 0 &&
           d.substeps <= KERB_B2_MAX_SUBSTEPS && is_finite(d.car_friction) && d.car_friction >= 0.0 &&
           is_finite(d.car_restitution) && d.car_restitution >= 0.0 && d.car_restitution <= 1.0 &&
           is_finite(d.wall_friction) && d.wall_friction >= 0.0 && is_finite(d.wall_restitution) &&
           d.wall_restitution >= 0.0 && d.wall_restitution <= 1.0 && is_finite(d.restitution_threshold) &&
           d.restitution_threshold >= 0.0 && (d.bullet_cars == 0 || d.bullet_cars == 1) && d.max_hits >= 1 &&
           is_finite(d.min_hit_speed) && d.min_hit_speed >= 0.0;
}

double distance(kerb_vec2 a, kerb_vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Distinct points of a wall (closer neighbours merged); false if a point is not finite.
bool wall_points(const kerb_track *track, const kerb_track_wall &wall, std::vector<kerb_vec2> *out) {
    out->clear();
    for (int i = 0; i < wall.span.count; ++i) {
        const kerb_vec2 p = track->points[wall.span.first + i];
        if (!is_finite(p.x) || !is_finite(p.y)) return false;
        if (!out->empty() && distance(p, out->back()) < kMinWallEdge) continue;
        out->push_back(p);
    }
    if (wall.closed && out->size() > 1 && distance(out->front(), out->back()) < kMinWallEdge) out->pop_back();
    return true;
}

// One chain through v[0..n-1] in order (reversed: v[n-1] first).
void add_chain(b2Body *body, const std::vector<kerb_vec2> &pts, bool reversed, bool closed, int wall,
               const kerb_b2_world_def &d, b2Vec2 *v) {
    const int n = static_cast<int>(pts.size());
    for (int i = 0; i < n; ++i) v[i] = to_b2(pts[static_cast<size_t>(reversed ? n - 1 - i : i)]);
    b2ChainShape chain;
    if (closed) {
        chain.CreateLoop(v, n);
    } else {
        // Ghost vertices straight on from the ends: smooth along the wall.
        const b2Vec2 prev = v[0] + (v[0] - v[1]);
        const b2Vec2 next = v[n - 1] + (v[n - 1] - v[n - 2]);
        chain.CreateChain(v, n, prev, next);
    }
    b2FixtureDef fd;
    fd.shape = &chain;
    fd.friction = static_cast<float>(d.wall_friction);
    fd.restitution = static_cast<float>(d.wall_restitution);
    fd.restitutionThreshold = static_cast<float>(d.restitution_threshold);
    fd.userData.pointer = static_cast<uintptr_t>(wall) + 1; // the contact events' wall index
    body->CreateFixture(&fd);
}

// One side of a touching contact seen from `car`: the followed contact's
// geometry and speeds after this sub-step.
void touch(kerb_b2_world *w, b2Contact *contact, kerb_b2_car *car, kerb_b2_car *other, int wall, bool car_is_a) {
    kerb_b2_contact_track *t = w->contact_track(car, other, wall);
    if (!t) return;
    const b2Manifold *manifold = contact->GetManifold();
    b2WorldManifold wm;
    contact->GetWorldManifold(&wm);
    const b2Body *self = car->body;
    const b2Body *them = car_is_a ? contact->GetFixtureB()->GetBody() : contact->GetFixtureA()->GetBody();
    // wm.normal points from A to B: into B, so against it into A.
    const double sign = car_is_a ? -1.0 : 1.0;
    const kerb_vec2 n = {sign * static_cast<double>(wm.normal.x), sign * static_cast<double>(wm.normal.y)};
    b2Vec2 point(0.0f, 0.0f);
    for (int i = 0; i < manifold->pointCount; ++i) point += wm.points[i];
    point *= 1.0f / static_cast<float>(manifold->pointCount);
    const kerb_vec2 rel =
        to_kerb(self->GetLinearVelocityFromWorldPoint(point) - them->GetLinearVelocityFromWorldPoint(point));
    const double vn = rel.x * n.x + rel.y * n.y;
    t->point = to_kerb(point);
    t->normal = n;
    t->normal_speed = -vn; // moving against the normal closes
    t->tangential_speed = std::hypot(rel.x - vn * n.x, rel.y - vn * n.y);
    if (!t->active && !t->touched) t->begin_time = w->time;
    t->touched = true;
    t->touching = true;
    t->last_time = w->time;
    t->substep_time = w->substep_time;
}

// After each sub-step: which followed contacts touch now.
void update_contacts(kerb_b2_world *w) {
    for (size_t i = 0; i < w->contact_tracks.size(); ++i) w->contact_tracks[i].touching = false;
    for (b2Contact *c = w->world.GetContactList(); c; c = c->GetNext()) {
        if (!c->IsTouching() || c->GetManifold()->pointCount == 0) continue;
        kerb_b2_car *car_a = w->car_of(c->GetFixtureA()->GetBody());
        kerb_b2_car *car_b = w->car_of(c->GetFixtureB()->GetBody());
        const int wall_a = w->wall_of(c->GetFixtureA());
        const int wall_b = w->wall_of(c->GetFixtureB());
        if (car_a && (car_b || wall_b >= 0)) touch(w, c, car_a, car_b, car_b ? -1 : wall_b, true);
        if (car_b && (car_a || wall_a >= 0)) touch(w, c, car_b, car_a, car_a ? -1 : wall_a, false);
    }
}

void add_event(kerb_b2_world *w, const kerb_b2_contact_track &t, kerb_b2_contact_phase phase) {
    if (w->events.size() >= static_cast<size_t>(w->def.max_hits)) {
        ++w->events_dropped;
        return;
    }
    kerb_b2_contact_event e;
    e.phase = phase;
    e.id = t.id;
    e.car = t.car->index;
    e.other_car = t.other ? t.other->index : -1;
    e.wall = t.wall;
    e.point = t.point;
    e.normal = t.normal;
    e.approach_speed = phase == KERB_B2_CONTACT_BEGIN ? t.approach : 0.0;
    e.normal_speed = t.normal_speed;
    e.tangential_speed = t.tangential_speed;
    e.normal_impulse = t.impulse;
    e.duration = (phase == KERB_B2_CONTACT_END ? t.last_time : w->time) - t.begin_time;
    e.time = t.substep_time;
    w->events.push_back(e); // capacity reserved at creation: never allocates
}

// At the end of a step: each contact that touched during it gives its event.
void emit_contact_events(kerb_b2_world *w) {
    size_t kept = 0;
    for (size_t i = 0; i < w->contact_tracks.size(); ++i) {
        kerb_b2_contact_track t = w->contact_tracks[i];
        if (!t.active && t.touched) {
            t.id = w->next_contact_id++;
            t.active = true;
            add_event(w, t, KERB_B2_CONTACT_BEGIN);
            if (!t.touching) {
                add_event(w, t, KERB_B2_CONTACT_END);
                t.active = false;
            }
        } else if (t.active) {
            if (t.touching) {
                add_event(w, t, KERB_B2_CONTACT_PERSIST);
            } else {
                add_event(w, t, KERB_B2_CONTACT_END);
                t.active = false;
            }
        }
        if (!t.active) continue; // ended or never touched: no longer followed
        t.touched = false;
        t.impulse = 0.0;
        w->contact_tracks[kept++] = t;
    }
    w->contact_tracks.resize(kept);
}

int substeps_for(const kerb_b2_world *w, double dt, int requested) {
    int n = requested;
    if (n == KERB_B2_WORLD_SUBSTEPS) {
        n = w->def.substeps;
        if (n == 0) {
            n = 1;
            for (size_t i = 0; i < w->cars.size(); ++i) {
                const double max_h = w->cars[i]->car->model->def.max_substep;
                const int k = static_cast<int>(std::min(std::ceil(dt / max_h - 1e-9), 1.0 + KERB_B2_MAX_SUBSTEPS));
                if (k > n) n = k;
            }
        }
    }
    // Stay clear of Box2D's per-step travel and rotation caps.
    for (size_t i = 0; i < w->cars.size(); ++i) {
        const b2Body *b = w->cars[i]->body;
        const double travel = static_cast<double>(b->GetLinearVelocity().Length()) * dt;
        const double turn = std::fabs(static_cast<double>(b->GetAngularVelocity())) * dt;
        // Clamped before the cast: a double beyond int's range would be undefined.
        const double cap = 1.0 + KERB_B2_MAX_SUBSTEPS;
        const int k1 =
            static_cast<int>(std::min(std::ceil(travel / (KERB_B2_SPEED_MARGIN * KERB_B2_MAX_TRANSLATION)), cap));
        const int k2 = static_cast<int>(std::min(std::ceil(turn / (KERB_B2_SPEED_MARGIN * KERB_B2_MAX_ROTATION)), cap));
        if (k1 > n) n = k1;
        if (k2 > n) n = k2;
    }
    if (n > KERB_B2_MAX_SUBSTEPS) n = KERB_B2_MAX_SUBSTEPS;
    if (n < 1) n = 1;
    return n;
}

} // namespace

extern "C" {

kerb_b2_world_def kerb_b2_default_world_def(void) {
    kerb_b2_world_def d;
    d.velocity_iterations = 8;
    d.position_iterations = 3;
    d.substeps = 0;
    d.car_friction = 0.3;
    d.car_restitution = 0.2;
    d.wall_friction = 0.3;
    d.wall_restitution = 0.1;
    d.restitution_threshold = 1.0;
    d.bullet_cars = 1;
    d.max_hits = 256;
    d.min_hit_speed = 0.25;
    return d;
}

kerb_b2_world *kerb_b2_world_create(const kerb_b2_world_def *def) {
    if (!def || !def_ok(*def)) return NULL;
    kerb_b2_world *w = NULL;
    try {
        w = new kerb_b2_world(*def);
        w->hits.reserve(static_cast<size_t>(def->max_hits));
        w->hit_contacts.reserve(static_cast<size_t>(def->max_hits));
        w->contact_tracks.reserve(static_cast<size_t>(def->max_hits));
        w->events.reserve(static_cast<size_t>(def->max_hits));
    } catch (...) {
        delete w;
        return NULL;
    }
    w->world.SetContactListener(&w->listener);
    w->world.SetAllowSleeping(true); // the track sleeps; cars opt out one by one
    w->world.SetContinuousPhysics(true);
    return w;
}

void kerb_b2_world_destroy(kerb_b2_world *world) {
    if (!world) return;
    for (size_t i = 0; i < world->cars.size(); ++i) delete world->cars[i];
    world->cars.clear();
    delete world; // ~b2World frees every body
}

kerb_result kerb_b2_world_set_track(kerb_b2_world *world, const kerb_track *track) {
    if (!world) return KERB_ERROR_NULL_ARGUMENT;
    b2Body *body = NULL;
    if (track) {
        if (track->point_count < 0 || track->point_count > KERB_TRACK_MAX_POINTS || track->wall_count < 0 ||
            track->wall_count > KERB_TRACK_MAX_WALLS)
            return KERB_ERROR_INVALID_INPUT;
        for (int i = 0; i < track->point_count; ++i)
            if (!position_ok(track->points[i])) return KERB_ERROR_INVALID_INPUT;
        for (int i = 0; i < track->wall_count; ++i) {
            const kerb_track_span s = track->walls[i].span;
            if (s.first < 0 || s.count < 0 || s.first + s.count > track->point_count) return KERB_ERROR_INVALID_INPUT;
        }
        b2Vec2 *scratch = NULL;
        try {
            std::vector<std::vector<kerb_vec2>> walls(static_cast<size_t>(track->wall_count));
            size_t longest = 0;
            for (int i = 0; i < track->wall_count; ++i) {
                std::vector<kerb_vec2> &v = walls[static_cast<size_t>(i)];
                if (!wall_points(track, track->walls[i], &v)) return KERB_ERROR_INVALID_INPUT;
                if (v.size() > longest) longest = v.size();
            }
            scratch = new b2Vec2[longest > 0 ? longest : 1];
            b2BodyDef bd;
            bd.type = b2_staticBody;
            body = world->world.CreateBody(&bd);
            for (int i = 0; i < track->wall_count; ++i) {
                const std::vector<kerb_vec2> &v = walls[static_cast<size_t>(i)];
                const bool closed = track->walls[i].closed != 0;
                if (v.size() < (closed ? 3u : 2u)) continue;
                // A 2.4 chain collides on its right-hand side only: add the
                // reversed chain too so that the wall stops cars on both sides.
                add_chain(body, v, false, closed, i, world->def, scratch);
                add_chain(body, v, true, closed, i, world->def, scratch);
            }
        } catch (...) {
            delete[] scratch;
            if (body) world->world.DestroyBody(body);
            return KERB_ERROR_INVALID_INPUT;
        }
        delete[] scratch;
    }
    if (world->track_body) world->world.DestroyBody(world->track_body);
    world->track_body = body;
    world->track = track;
    return KERB_OK;
}

const kerb_track *kerb_b2_world_track(const kerb_b2_world *world) { return world ? world->track : NULL; }

kerb_b2_car *kerb_b2_car_add(kerb_b2_world *world, kerb_car *car) {
    if (!world || !car || !car->model || !placeable(car->body)) return NULL;
    for (size_t i = 0; i < world->cars.size(); ++i)
        if (world->cars[i]->car == car) return NULL;
    {
        // Let the core say whether the car is initialised, on a copy.
        kerb_car probe = *car;
        const kerb_car_input in = kerb_default_input();
        kerb_car_forces f;
        if (kerb_car_compute_forces(&probe, &car->body, &in, NULL, 1.0 / 60.0, &f) != KERB_OK) return NULL;
    }
    kerb_b2_car *c = NULL;
    try {
        c = new kerb_b2_car();
        world->cars.push_back(c);
    } catch (...) {
        delete c;
        return NULL;
    }
    const kerb_body_def &bdef = car->model->def.body;
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_b2(car->body.position);
    bd.angle = static_cast<float>(kerb_wrap_angle(car->body.heading));
    bd.linearVelocity = to_b2(car->body.velocity);
    bd.angularVelocity = static_cast<float>(car->body.yaw_rate);
    bd.linearDamping = 0.0f;
    bd.angularDamping = 0.0f;
    bd.allowSleep = false;
    bd.awake = true;
    bd.bullet = world->def.bullet_cars != 0;
    bd.userData.pointer = reinterpret_cast<uintptr_t>(c);
    b2Body *body = world->world.CreateBody(&bd);

    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(0.5 * bdef.length), static_cast<float>(0.5 * bdef.width));
    b2FixtureDef fd;
    fd.shape = &box;
    fd.density = static_cast<float>(bdef.mass / (bdef.length * bdef.width));
    fd.friction = static_cast<float>(world->def.car_friction);
    fd.restitution = static_cast<float>(world->def.car_restitution);
    fd.restitutionThreshold = static_cast<float>(world->def.restitution_threshold);
    body->CreateFixture(&fd);
    // The def's mass and yaw inertia exactly, centre of mass at the origin.
    b2MassData md;
    md.mass = static_cast<float>(bdef.mass);
    md.center.Set(0.0f, 0.0f);
    md.I = static_cast<float>(bdef.yaw_inertia);
    body->SetMassData(&md);

    c->world = world;
    c->car = car;
    c->body = body;
    c->index = static_cast<int>(world->cars.size()) - 1;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) c->surfaces[i] = KERB_SURFACE_ASPHALT;
    car->body = read_state(body);
    return c;
}

kerb_result kerb_b2_car_remove(kerb_b2_world *world, kerb_b2_car *car) {
    if (!world || !car) return KERB_ERROR_NULL_ARGUMENT;
    if (car->world != world) return KERB_ERROR_INVALID_INPUT;
    const size_t at = static_cast<size_t>(car->index);
    world->world.DestroyBody(car->body);
    world->cars.erase(world->cars.begin() + static_cast<std::ptrdiff_t>(at));
    for (size_t i = at; i < world->cars.size(); ++i) world->cars[i]->index = static_cast<int>(i);
    // Old hits and events name indices that have just moved; the removed
    // car's contacts end without an event.
    world->hits.clear();
    world->hit_contacts.clear();
    world->dropped = 0;
    world->events.clear();
    world->events_dropped = 0;
    size_t kept = 0;
    for (size_t i = 0; i < world->contact_tracks.size(); ++i) {
        const kerb_b2_contact_track &t = world->contact_tracks[i];
        if (t.car != car && t.other != car) world->contact_tracks[kept++] = t;
    }
    world->contact_tracks.resize(kept);
    delete car;
    return KERB_OK;
}

int kerb_b2_world_car_count(const kerb_b2_world *world) { return world ? static_cast<int>(world->cars.size()) : 0; }

kerb_b2_car *kerb_b2_world_car(const kerb_b2_world *world, int index) {
    if (!world || index < 0 || static_cast<size_t>(index) >= world->cars.size()) return NULL;
    return world->cars[static_cast<size_t>(index)];
}

int kerb_b2_car_index(const kerb_b2_car *car) { return car ? car->index : -1; }

kerb_car *kerb_b2_car_kerb(const kerb_b2_car *car) { return car ? car->car : NULL; }

kerb_result kerb_b2_car_set_state(kerb_b2_car *car, const kerb_body_state *state) {
    if (!car || !state) return KERB_ERROR_NULL_ARGUMENT;
    if (!placeable(*state)) return KERB_ERROR_INVALID_STATE;
    car->body->SetTransform(to_b2(state->position), static_cast<float>(kerb_wrap_angle(state->heading)));
    car->body->SetLinearVelocity(to_b2(state->velocity));
    car->body->SetAngularVelocity(static_cast<float>(state->yaw_rate));
    car->car->body = read_state(car->body);
    return KERB_OK;
}

kerb_body_state kerb_b2_car_state(const kerb_b2_car *car) {
    if (!car) {
        kerb_body_state s;
        s.position.x = s.position.y = 0.0;
        s.heading = 0.0;
        s.velocity.x = s.velocity.y = 0.0;
        s.yaw_rate = 0.0;
        return s;
    }
    return read_state(car->body);
}

kerb_car_forces kerb_b2_car_last_forces(const kerb_b2_car *car) {
    if (!car) {
        kerb_car_forces f;
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            f.wheel_point[i].x = f.wheel_point[i].y = 0.0;
            f.wheel_force[i].x = f.wheel_force[i].y = 0.0;
        }
        f.resistance_force.x = f.resistance_force.y = 0.0;
        f.yaw_torque = 0.0;
        f.total_force.x = f.total_force.y = 0.0;
        f.total_torque = 0.0;
        return f;
    }
    return car->forces;
}

void kerb_b2_car_surfaces(const kerb_b2_car *car, kerb_surface_type types[KERB_WHEEL_COUNT]) {
    if (!types) return;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) types[i] = car ? car->surfaces[i] : KERB_SURFACE_ASPHALT;
}

kerb_result kerb_b2_world_step(kerb_b2_world *world, const kerb_car_input *inputs, double dt, int substeps) {
    if (!world) return KERB_ERROR_NULL_ARGUMENT;
    const size_t count = world->cars.size();
    if (count > 0 && !inputs) return KERB_ERROR_NULL_ARGUMENT;
    if (!is_finite(dt) || dt < KERB_MIN_DT || dt > KERB_MAX_DT) return KERB_ERROR_INVALID_DT;
    if (substeps < 0 || substeps > KERB_B2_MAX_SUBSTEPS) return KERB_ERROR_INVALID_INPUT;
    for (size_t i = 0; i < count; ++i)
        if (!input_ok(inputs[i])) return KERB_ERROR_INVALID_INPUT;
    const int n = substeps_for(world, dt, substeps);
    const double h = dt / n;
    if (h > KERB_MAX_DT || h < KERB_MIN_DT) return KERB_ERROR_INVALID_DT;

    world->hits.clear();
    world->hit_contacts.clear();
    world->dropped = 0;
    world->events.clear();
    world->events_dropped = 0;
    world->last_substeps = n;
    kerb_result result = KERB_OK;
    // Scratch for the batch call, kept by the world: it grows when cars are
    // added and is reused by every step after.
    world->car_ptrs.resize(count);
    world->bodies.resize(count);
    world->contacts.resize(count);
    world->forces.resize(count);
    world->results.resize(count);
    for (int s = 0; s < n; ++s) {
        world->substep_time = s * h;
        for (size_t i = 0; i < count; ++i) {
            kerb_b2_car *c = world->cars[i];
            world->car_ptrs[i] = c->car;
            world->bodies[i] = read_state(c->body);
            c->car->body = world->bodies[i]; // the surface lookup reads the wheels' places from here
            if (world->track) kerb_track_surface_contact(world->track, c->car, &world->contacts[i], c->surfaces);
        }
        // Every car's forces in one call (kerb_cars_compute_forces()).
        if (count > 0)
            kerb_cars_compute_forces(world->car_ptrs.data(), world->bodies.data(), inputs,
                                     world->track ? world->contacts.data() : NULL, static_cast<int>(count), h,
                                     world->forces.data(), world->results.data());
        for (size_t i = 0; i < count; ++i) {
            kerb_b2_car *c = world->cars[i];
            if (world->results[i] != KERB_OK) {
                if (result == KERB_OK) result = world->results[i];
                continue;
            }
            const kerb_car_forces &f = world->forces[i];
            c->forces = f;
            // kerb's sums in double: lever arms from float world points lose
            // their precision far from the origin.
            c->body->ApplyForceToCenter(to_b2(f.total_force), true);
            c->body->ApplyTorque(static_cast<float>(f.total_torque), true);
        }
        world->world.Step(static_cast<float>(h), world->def.velocity_iterations, world->def.position_iterations);
        world->time += h;
        for (size_t i = 0; i < count; ++i) {
            kerb_b2_car *c = world->cars[i];
            c->car->body = read_state(c->body);
            if (!state_ok(c->car->body)) result = KERB_ERROR_INVALID_STATE;
        }
        update_contacts(world);
    }
    emit_contact_events(world);
    return result;
}

int kerb_b2_world_last_substeps(const kerb_b2_world *world) { return world ? world->last_substeps : 0; }

double kerb_b2_max_speed(double h) { return KERB_B2_MAX_TRANSLATION / h; }

int kerb_b2_world_hit_count(const kerb_b2_world *world) { return world ? static_cast<int>(world->hits.size()) : 0; }

kerb_b2_hit kerb_b2_world_hit(const kerb_b2_world *world, int i) {
    if (!world || i < 0 || static_cast<size_t>(i) >= world->hits.size()) {
        kerb_b2_hit h;
        h.car = -1;
        h.other_car = -1;
        h.point.x = h.point.y = 0.0;
        h.normal.x = h.normal.y = 0.0;
        h.approach_speed = 0.0;
        h.normal_impulse = 0.0;
        h.time = 0.0;
        return h;
    }
    return world->hits[static_cast<size_t>(i)];
}

int kerb_b2_world_hits_dropped(const kerb_b2_world *world) { return world ? world->dropped : 0; }

int kerb_b2_world_contact_event_count(const kerb_b2_world *world) {
    return world ? static_cast<int>(world->events.size()) : 0;
}

kerb_b2_contact_event kerb_b2_world_contact_event(const kerb_b2_world *world, int i) {
    if (!world || i < 0 || static_cast<size_t>(i) >= world->events.size()) {
        kerb_b2_contact_event e;
        e.phase = KERB_B2_CONTACT_BEGIN;
        e.id = -1;
        e.car = e.other_car = e.wall = -1;
        e.point.x = e.point.y = e.normal.x = e.normal.y = 0.0;
        e.approach_speed = e.normal_speed = e.tangential_speed = e.normal_impulse = 0.0;
        e.duration = e.time = 0.0;
        return e;
    }
    return world->events[static_cast<size_t>(i)];
}

int kerb_b2_world_contact_events_dropped(const kerb_b2_world *world) { return world ? world->events_dropped : 0; }

void *kerb_b2_world_b2world(const kerb_b2_world *world) { return world ? const_cast<b2World *>(&world->world) : NULL; }

void *kerb_b2_car_b2body(const kerb_b2_car *car) { return car ? car->body : NULL; }

} // extern "C"
