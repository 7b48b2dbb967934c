// sim_box2d.cpp - the Box2D 2.4.1 bridge (see sim_box2d.h).  The only C++
// in the project; everything Box2D stays in this file.
#include "sim/sim_box2d.h"

#include <pthread.h>

#include <new>
#include <vector>

#include <box2d/box2d.h>

// Box2D's profiler clock, replaced.  b2World::Step times its phases for
// b2World::GetProfile() with about 20 b2Timer calls a step, each a
// gettimeofday(): some 500 instructions of the 6,600 a step of ours costs,
// and Debian's build cannot turn the profiler off.  Nothing here reads the
// profile, and no result depends on it.  These definitions take the place
// of the library's own: the executable's symbols come first when the
// dynamic linker binds libbox2d's calls, which go through its PLT.  Were
// the library linked statically, the link would fail (two definitions);
// were it built with -Bsymbolic, its own clock would run, as before.
b2Timer::b2Timer()
{
}

void b2Timer::Reset()
{
}

float b2Timer::GetMilliseconds() const
{
    return 0.0f;
}

namespace {

const double kMmPerUnit = 100.0;
const int kVelocityIterations = 8;
const int kPositionIterations = 3;

}  // namespace

struct sim_b2 {
    std::vector<sim_segment_t> segments;
    double radius_mm;
    b2World *world;
    b2Body *disc;
};

static b2World *build_world(const std::vector<sim_segment_t> &segments, double radius_mm,
                            b2Body **disc_out)
{
    b2World *world = new (std::nothrow) b2World(b2Vec2(0.0f, 0.0f));
    if (world == nullptr) {
        return nullptr;
    }
    world->SetWarmStarting(false);
    world->SetContinuousPhysics(true);
    world->SetAllowSleeping(false);
    // No contact listener: the default one does nothing, and without one
    // Box2D skips its PreSolve call per contact and the PostSolve report
    // per solved contact (it tests the pointer before each).  No forces are
    // ever applied, so they need no clearing after each step.
    world->SetContactListener(nullptr);
    world->SetAutoClearForces(false);

    b2BodyDef wall_def;
    wall_def.type = b2_staticBody;
    b2Body *walls = world->CreateBody(&wall_def);
    for (const sim_segment_t &s : segments) {
        b2EdgeShape edge;
        edge.SetTwoSided(b2Vec2(float(s.ax / kMmPerUnit), float(s.ay / kMmPerUnit)),
                         b2Vec2(float(s.bx / kMmPerUnit), float(s.by / kMmPerUnit)));
        b2FixtureDef fd;
        fd.shape = &edge;
        fd.friction = 0.0f;
        b2Fixture *f = walls->CreateFixture(&fd);
        // Skinless walls: the radius must be set on the fixture's own copy.
        f->GetShape()->m_radius = 0.0f;
    }

    b2BodyDef disc_def;
    disc_def.type = b2_dynamicBody;
    disc_def.fixedRotation = true;
    disc_def.allowSleep = false;
    b2Body *disc = world->CreateBody(&disc_def);
    b2CircleShape circle;
    circle.m_radius = float(radius_mm / kMmPerUnit);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = 1.0f;
    fd.friction = 0.0f;
    fd.restitution = 0.0f;
    disc->CreateFixture(&fd);
    *disc_out = disc;
    return world;
}

// Box2D fills its contact-function table at the first contact ever, without
// a lock: make that contact here, once, before any world runs in a thread.
static void fill_contact_table(void)
{
    std::vector<sim_segment_t> wall(1);
    wall[0].ax = -100.0;
    wall[0].ay = 0.0;
    wall[0].bx = 100.0;
    wall[0].by = 0.0;
    wall[0].line = 0;
    b2Body *disc = nullptr;
    b2World *world = build_world(wall, 27.5, &disc);
    if (world != nullptr) {
        disc->SetTransform(b2Vec2(0.0f, 0.2f), 0.0f);
        disc->SetLinearVelocity(b2Vec2(0.0f, -1.0f));
        world->Step(0.1f, kVelocityIterations, kPositionIterations);
        delete world;
    }
}

static pthread_once_t contact_table_once = PTHREAD_ONCE_INIT;

extern "C" sim_b2_t *sim_b2_create(const sim_segment_t *segments, size_t n_segments,
                                   double radius_mm)
{
    pthread_once(&contact_table_once, fill_contact_table);
    sim_b2_t *b2 = new (std::nothrow) sim_b2_t;
    if (b2 == nullptr) {
        return nullptr;
    }
    try {
        b2->segments.assign(segments, segments + n_segments);
    } catch (...) {
        delete b2;
        return nullptr;
    }
    b2->radius_mm = radius_mm;
    b2->world = build_world(b2->segments, radius_mm, &b2->disc);
    if (b2->world == nullptr) {
        delete b2;
        return nullptr;
    }
    return b2;
}

extern "C" void sim_b2_destroy(sim_b2_t *b2)
{
    if (b2 != nullptr) {
        delete b2->world;
        delete b2;
    }
}

extern "C" int sim_b2_reset(sim_b2_t *b2)
{
    b2Body *disc = nullptr;
    b2World *world = build_world(b2->segments, b2->radius_mm, &disc);
    if (world == nullptr) {
        return -1;
    }
    delete b2->world;
    b2->world = world;
    b2->disc = disc;
    return 0;
}

extern "C" void sim_b2_move(sim_b2_t *b2, double x, double y, double dx, double dy, double dt,
                            int continuous, double *x_out, double *y_out)
{
    b2Body *disc = b2->disc;
    b2->world->SetContinuousPhysics(continuous != 0);
    disc->SetTransform(b2Vec2(float(x / kMmPerUnit), float(y / kMmPerUnit)), 0.0f);
    disc->SetLinearVelocity(b2Vec2(float(dx / kMmPerUnit / dt), float(dy / kMmPerUnit / dt)));
    disc->SetAngularVelocity(0.0f);
    b2->world->Step(float(dt), kVelocityIterations, kPositionIterations);
    const b2Vec2 &p = disc->GetPosition();
    *x_out = double(p.x) * kMmPerUnit;
    *y_out = double(p.y) * kMmPerUnit;
}
