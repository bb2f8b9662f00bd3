/* SPDX-License-Identifier: MIT */
// kerb_box2d.h compiles as C++ and, with Box2D's header included first,
// offers typed accessors; the car body's mass data are the def's exactly.
#include <box2d/box2d.h>

#include "kerb/kerb_box2d.h"

#include <cmath>
#include <cstdio>

static int failures = 0;

static void check(bool ok, const char *what) {
    if (!ok) {
        std::printf("FAILED: %s\n", what);
        ++failures;
    }
}

int main() {
    kerb_car_def def = kerb_corvette_c5_def();
    kerb_car_model model;
    if (kerb_car_model_init(&model, &def, NULL) != KERB_OK) return 1;
    kerb_car car;
    kerb_vec2 start = {10.0, -4.0};
    if (kerb_car_init(&car, &model, start, 0.5) != KERB_OK) return 1;

    const kerb_b2_world_def wd = kerb_b2_default_world_def();
    kerb_b2_world *world = kerb_b2_world_create(&wd);
    kerb_b2_car *handle = world ? kerb_b2_car_add(world, &car) : NULL;
    check(handle != NULL, "car added");
    if (!handle) return 1;

    b2World *w = kerb_b2_world_get_b2world(world);
    b2Body *body = kerb_b2_car_get_b2body(handle);
    check(w != NULL && body != NULL, "typed accessors");
    check(w->GetGravity().x == 0.0f && w->GetGravity().y == 0.0f, "zero gravity");
    check(body->GetType() == b2_dynamicBody, "dynamic body");
    check(body->GetMass() == static_cast<float>(def.body.mass), "mass is the def's");
    check(body->GetInertia() == static_cast<float>(def.body.yaw_inertia), "yaw inertia is the def's");
    check(body->GetLocalCenter().x == 0.0f && body->GetLocalCenter().y == 0.0f, "CG at origin");
    check(!body->IsSleepingAllowed(), "never sleeps");
    check(body->IsBullet(), "bullet");
    check(body->GetLinearDamping() == 0.0f && body->GetAngularDamping() == 0.0f, "no damping");
    check(std::fabs(body->GetPosition().x - 10.0f) < 1e-6f && std::fabs(body->GetAngle() - 0.5f) < 1e-6f,
          "placed at the car's pose");

    const b2Fixture *f = body->GetFixtureList();
    check(f != NULL && f->GetNext() == NULL && f->GetType() == b2Shape::e_polygon, "one box fixture");
    if (f) {
        b2AABB box;
        b2Transform identity;
        identity.SetIdentity();
        f->GetShape()->ComputeAABB(&box, identity, 0);
        const float length = box.upperBound.x - box.lowerBound.x;
        const float width = box.upperBound.y - box.lowerBound.y;
        // The AABB includes Box2D's polygon skin (b2_polygonRadius on each side).
        check(std::fabs(length - static_cast<float>(def.body.length) - 2.0f * b2_polygonRadius) < 1e-4f, "box length");
        check(std::fabs(width - static_cast<float>(def.body.width) - 2.0f * b2_polygonRadius) < 1e-4f, "box width");
    }

    kerb_car_input in = kerb_default_input();
    in.throttle = 1.0;
    for (int i = 0; i < 60; ++i) kerb_b2_world_step(world, &in, 1.0 / 60.0, KERB_B2_WORLD_SUBSTEPS);
    check(car.body.position.x > 10.0, "drives");
    check(static_cast<double>(body->GetPosition().x) == car.body.position.x, "state copied back");
    kerb_b2_world_destroy(world);
    if (failures == 0) std::printf("kerb_box2d.h from C++: ok\n");
    return failures == 0 ? 0 : 1;
}
