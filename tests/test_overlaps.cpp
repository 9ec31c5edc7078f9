// SPDX-License-Identifier: MIT
// Overlaps: the largest of a pass is found relative to the smaller radius of each pair, and one beyond the stated
// fraction of the radius stops the run.
#include "TestHelpers.h"
#include "core/Error.h"

#include <doctest/doctest.h>
#include <algorithm>

using namespace dpm;
using namespace dpm::test;

TEST_CASE("the largest overlap of a pass is found relative to the smaller radius of each pair") {
    // A chain of 150 grains along x, radii alternating 1 mm and 0.6 mm, each overlapping the next by 0.1-10 um in a
    // scrambled order and one pair, in the third batch of the law, by 20 um. The pass's largest overlap relative to the
    // pair's smaller radius must be the brute-force one. The law flags the pairs that may exceed the largest so far
    // and only they are divided: a pair left unflagged in a later batch, or the larger radius taken, fails.
    // Tolerance 1e-6 relative: the overlaps are read from the positions after one step of 1e-9 s at rest.
    const int n = 150;
    Sim s;
    s.setup = [&](Sim& q) {
        LinearViscoelasticSlidingFrictionSpecies a;
        a.setDensity(1130);
        a.setStiffness(1e3);
        auto* sp = q.speciesHandler.copyAndAddObject(a);
        double x = 0;
        for (int k = 0; k < n; ++k) {
            const double r = k % 2 ? 0.6e-3 : 1e-3;
            if (k > 0) x += r + (k % 2 ? 1e-3 : 0.6e-3) - (k == 140 ? 2e-5 : 1e-7 * (1 + (k * 37) % 101));
            addParticle(q, sp, r, Vec3D(x, 0, 0));
        }
    };
    s.setGravity(Vec3D(0, 0, 0));
    s.setTimeStep(1e-9);
    s.setTimeMax(1e-9);
    s.solve();
    double best = 0;
    unsigned bestK = 0;
    for (unsigned k = 0; k + 1 < n; ++k) {
        const SphericalParticle *p = s.particleHandler.getObject(k), *q = s.particleHandler.getObject(k + 1);
        const double ov = p->getRadius() + q->getRadius() - (q->getPosition() - p->getPosition()).getLength();
        const double ratio = ov / std::min(p->getRadius(), q->getRadius());
        if (ratio > best) best = ratio, bestK = k;
    }
    const OverlapRecord& m = s.getMaxOverlap();
    CHECK(m.wall == -1);
    CHECK(std::min(m.idP, m.idI) == bestK);
    CHECK(std::max(m.idP, m.idI) == bestK + 1);
    CHECK(m.ratio == doctest::Approx(best).epsilon(1e-6));
}

TEST_CASE("an overlap beyond the stated fraction of the radius stops the run") {
    // a grain shot into the base at 20 m/s with a soft contact: the overlap passes 50 % of its radius
    Sim s;
    s.setup = [](Sim& q) {
        LinearViscoelasticSlidingFrictionSpecies sp;
        sp.setDensity(1130);
        sp.setStiffness(100);
        auto* p = q.speciesHandler.copyAndAddObject(sp);
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), p));
        addParticle(q, p, 2e-3, Vec3D(0, 0, 2.001e-3), Vec3D(0, 0, -20));
    };
    s.setTimeStep(1e-6);
    s.setTimeMax(1e-3);
    CHECK_THROWS_WITH_AS(s.solve(), doctest::Contains("particle 0 and wall 0 overlap by"), Error);
    CHECK_THROWS_WITH_AS(s.solve(), doctest::Contains("% of the radius (limit 50 %)"), Error);
}
