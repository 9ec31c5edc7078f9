// SPDX-License-Identifier: MIT
#include "core/DPMBase.h"

#include "core/contact/ContactLaw.h"
#include "core/contact/RollingResistance.h"
#include "core/io/FormatG10.h"
#include "core/engine/InstructionSet.h"
#include "core/Error.h"
#include "core/io/TextIO.h"
#include "core/engine/ThreadIndex.h"
#include "core/io/VtkWriter.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <thread>

namespace dpm {

// ------------------------------------------------------------------------------------------------------------------
namespace {
/// What the pair kernel reads: raw pointers into the particle arrays and the species-pair table.
struct Kernel {
    const Vec3D *x, *v, *w;
    const double *r, *invM;
    const std::uint32_t *sp, *id;
    FixedVec *fAcc, *tAcc; ///< the particles' accumulators, written only for the particles this thread owns
    std::uint32_t ownTo;   ///< this thread owns the particles from its first row up to ownTo (all: the last thread)
    ForceSpill* spill;     ///< this thread's contributions to the particles from ownTo on (unused by the last thread)
    const ContactParameters* table;
    unsigned nsp;
    bool perMass; ///< whether any species pair's damping uses the reduced mass (else the law needs no masses)
    std::uint32_t grainPair; ///< the species pair of two grains (the half list's rows) if all are of one species, else ~0u
    double dt, invqF, invqT;
    PairLawFunction law; ///< the batch contact law for this processor (chosen outside the threaded region)
    /// Where the contact force and torque on particle j accumulate: the shared arrays if this thread owns it, else
    /// the thread's spill (beyond the thread's rows: rare, a branch predicted well). Without Check, j is known to
    /// be this thread's (its row, or one thread does the whole pass).
    template <bool Check>
    void target(std::uint32_t j, FixedVec*& f, FixedVec*& t) const {
        if (!Check || j < ownTo) [[likely]] {
            f = fAcc + j, t = tAcc + j;
        } else {
            ForceSpill::Entry& e = spill->use(j);
            f = &e.f, t = &e.t;
        }
    }
};

/// The largest overlap of a force pass relative to the smaller radius of the pair, and who has it.
struct OverlapTally {
    double ratio = 0;
    std::uint32_t idP = 0, idI = 0;
    int wall = -1;
    void see(double r, std::uint32_t p, std::uint32_t i, int w) {
        if (r > ratio) ratio = r, idP = p, idI = i, wall = w;
    }
    /// A contact can be the largest only if its overlap exceeds screen() x its radius: a multiplication screens the
    /// contacts, and only those past it are divided (the screen is looser than any rounding of overlap / r)
    double screen() const { return ratio * 0.999; }
};

/// A batch's contact parameters (PairBatch or WallBatch): one set if uniform (all its contacts have the species pair
/// t0), else contact c's from the species pair ts[c].
template <class Batch>
void setParameters(Batch& b, const ContactParameters* table, bool uniform, std::uint32_t t0, const std::uint32_t* ts,
                   int nt) {
    b.uniform = uniform;
    if (uniform) {
        b.u = table[t0].coefficients();
    } else
        for (int c = 0; c < nt; ++c) {
            const ContactParameters& p = table[ts[c]];
            b.k[c] = p.k, b.g0[c] = p.gammaConstant, b.g1[c] = p.gammaPerMass, b.kt[c] = p.kt;
            b.gt0[c] = p.gammatConstant, b.gt1[c] = p.gammatPerMass, b.mu[c] = p.mu;
        }
}

/// Passes (1b)-(3) of a batch of touching pairs (grainRows): their data gathered, the contact law, then springs,
/// fixed-point forces and torques and records written back in list order. b holds the pairs' separations and
/// springs, is/js the pairs (i, j), sp where each spring goes back. CheckI, CheckJ: whether i, j may belong to
/// another thread (Kernel::target).
template <bool Record, bool OneSpecies, bool CheckI, bool CheckJ>
void runBatch(const Kernel& k, PairBatch& b, int nt, const std::uint32_t* is, const std::uint32_t* js,
              Vec3D* const* sp, FixedTally& dOut, OverlapTally& oOut, std::vector<PairRecord>* rec) {
    // (1b) gather the touching pairs' data (their species pairs only if the grains are not all of one species)
    std::uint32_t ts[PairBatch::B];
    const bool oneSpecies = OneSpecies && k.grainPair != ~0u;
    // (grains of one species: their pair without a look-up; the species of the batch's grains would be loads from
    // anywhere in a large bed, once per batch)
    const std::uint32_t t0 = oneSpecies ? k.grainPair : nt > 0 ? k.sp[is[0]] * k.nsp + k.sp[js[0]] : 0;
    bool uniform = true;
    for (int c = 0; c < nt; ++c) {
        const std::uint32_t a = is[c], j = js[c];
        if (!oneSpecies) {
            ts[c] = k.sp[a] * k.nsp + k.sp[j];
            uniform &= ts[c] == t0;
        }
        b.ri[c] = k.r[a], b.rj[c] = k.r[j];
        if (k.perMass) b.invM[c] = k.invM[a] + k.invM[j];
        b.vix[c] = k.v[a].X, b.viy[c] = k.v[a].Y, b.viz[c] = k.v[a].Z;
        b.wix[c] = k.w[a].X, b.wiy[c] = k.w[a].Y, b.wiz[c] = k.w[a].Z;
        b.vjx[c] = k.v[j].X, b.vjy[c] = k.v[j].Y, b.vjz[c] = k.v[j].Z;
        b.wjx[c] = k.w[j].X, b.wjy[c] = k.w[j].Y, b.wjz[c] = k.w[j].Z;
    }
    // the contact parameters: one set when every pair of the batch has the same species pair (a one-species
    // bed, always), else per pair
    setParameters(b, k.table, uniform, t0, ts, nt);
    // (2) the contact law
    k.law(b, nt, PairLawConstants{k.dt, k.invqF, k.invqT, Record, oOut.screen()});
    // (3) write back in list order; the largest overlap in a local (the compiler cannot tell it from the sums)
    dOut.normal += b.sumEN, dOut.tangential += b.sumET, dOut.sliding += b.sumES;
    OverlapTally o = oOut;
    for (int c = 0; c < nt; ++c) {
        const std::uint32_t a = is[c], j = js[c];
        *sp[c] = Vec3D(b.sx[c], b.sy[c], b.sz[c]);
        FixedVec *fa, *ta, *fj, *tj;
        k.target<CheckI>(a, fa, ta);
        k.target<CheckJ>(j, fj, tj);
        (*fa)[0] += b.Fx[c], (*fa)[1] += b.Fy[c], (*fa)[2] += b.Fz[c];
        (*fj)[0] -= b.Fx[c], (*fj)[1] -= b.Fy[c], (*fj)[2] -= b.Fz[c];
        (*ta)[0] += b.tix[c], (*ta)[1] += b.tiy[c], (*ta)[2] += b.tiz[c];
        (*tj)[0] += b.tjx[c], (*tj)[1] += b.tjy[c], (*tj)[2] += b.tjz[c];
        // the overlap relative to the smaller radius, for the pairs the law flagged as possibly the largest
        if (b.deeper[c] != 0) o.see(b.overlap[c] / std::min(b.ri[c], b.rj[c]), k.id[a], k.id[j], -1);
        if constexpr (Record)
            rec->push_back({k.id[a], k.id[j], b.fn[c], Vec3D(b.ftx[c], b.fty[c], b.ftz[c]), *sp[c]});
    }
    oOut = o;
}

/// Prefetches what a contact of particle j reads (position, radius, velocity, spin) and writes (its accumulators).
inline void prefetchParticle(const Kernel& k, std::uint32_t j) {
    __builtin_prefetch(&k.x[j]);
    __builtin_prefetch(&k.r[j]);
    __builtin_prefetch(&k.v[j]);
    __builtin_prefetch(&k.w[j]);
    __builtin_prefetch(&k.fAcc[j], 1);
    __builtin_prefetch(&k.tAcc[j], 1);
}

/// (1a) of one listed pair (i, j), given x_i and r_i: its separation into slot nt of the batch, and its spring, whose
/// own slot is cleared (runBatch writes a touching pair's back; a separated pair's history ends). Returns whether the
/// pair touches: the caller keeps it by advancing nt, without a branch (whether a listed pair touches is
/// unpredictable).
inline bool stagePair(const Kernel& k, PairBatch& b, int nt, std::uint32_t i, std::uint32_t j, const Vec3D& xi,
                      double ri, Vec3D& spring, std::uint32_t* is, std::uint32_t* js, Vec3D** sp) {
    const Vec3D dx = xi - k.x[j];
    const double rs = ri + k.r[j];
    const double d2 = dx.getLengthSquared();
    is[nt] = i, js[nt] = j, sp[nt] = &spring;
    b.dx[nt] = dx.X, b.dy[nt] = dx.Y, b.dz[nt] = dx.Z, b.d2[nt] = d2;
    const Vec3D s = spring;
    b.sx[nt] = s.X, b.sy[nt] = s.Y, b.sz[nt] = s.Z;
    spring = Vec3D{};
    return d2 < rs * rs;
}

/// The grain rows [begin, end) of the half list, batch by batch of touching pairs (PairBatch.h): (1a) distances, the
/// touching pairs kept; then runBatch: (1b) their data gathered; (2) the contact law on the batch, a branch-free
/// loop compiled per instruction set, which performs linearSpringDashpot's operations lane by lane (the same bits);
/// (3) springs, fixed-point forces and torques and records written back, in list order. The arithmetic is exactly
/// antisymmetric in (i, j), so the result does not depend on which of the two the list stores first. Shared: other
/// threads share the pass (a partner may be another thread's).
template <bool Record, bool Shared>
void grainRows(const Kernel& k, const NeighbourList& L, std::uint32_t begin, std::uint32_t end, Vec3D* springs,
               FixedTally& d, OverlapTally& o, std::vector<PairRecord>* rec) {
    constexpr int B = PairBatch::B;
    PairBatch b;
    std::uint32_t is[B], js[B];
    Vec3D* sp[B];
    // one loop over the rows' entries (whose row is L.owner): no mispredicted exit at the end of every row
    std::uint32_t q = L.rowStart[begin];
    const std::uint32_t qEnd = L.rowStart[end], qLast = q < qEnd ? qEnd - 1 : q;
    while (q < qEnd) {
        // (1a) distances; the touching pairs kept
        int nt = 0;
        for (; q < qEnd && nt < B; ++q) {
            const std::uint32_t i = L.owner[q], j = L.partner[q];
            // prefetch the partner a few pairs ahead (large beds do not fit the caches)
            prefetchParticle(k, L.partner[std::min(q + 12, qLast)]);
            nt += stagePair(k, b, nt, i, j, k.x[i], k.r[i], springs[q], is, js, sp);
        }
        runBatch<Record, true, false, Shared>(k, b, nt, is, js, sp, d, o, rec);
    }
}

/// The large-particle pairs (i large, j a grain or large) whose j lies in [ownFrom, ownTo), batch by batch as in
/// grainRows. Recording, each touching pair's place in the grouped order (L.bigByFirst) goes to `places`, beside its
/// record, so that the threads' records can be put in that order whatever the threads' split.
template <bool Record>
void largeParticlePairs(const Kernel& k, NeighbourList& L, std::uint32_t ownFrom, std::uint32_t ownTo, FixedTally& d,
                        OverlapTally& o, std::vector<PairRecord>* rec, std::vector<std::uint32_t>* places) {
    constexpr int B = PairBatch::B;
    PairBatch b;
    std::uint32_t is[B], js[B];
    Vec3D* sp[B];
    int nt = 0;
    auto one = [&](NeighbourList::BigPair& p) {
        const bool touching = stagePair(k, b, nt, p.i, p.j, k.x[p.i], k.r[p.i], p.spring, is, js, sp);
        nt += touching;
        if (nt == B) runBatch<Record, false, true, true>(k, b, nt, is, js, sp, d, o, rec), nt = 0;
        return touching;
    };
    if (Record) {
        // grouped by the large particle: the order of the contacts in .fstat and restart files
        for (std::uint32_t g = 0; g < L.bigByFirst.size(); ++g)
            if (NeighbourList::BigPair& p = L.bigPairs[L.bigByFirst[g]]; p.j >= ownFrom && p.j < ownTo && one(p))
                places->push_back(g);
    } else if (!L.bigStartBySecond.empty()) {
        // the pairs of this thread's grains: one range of the list, stored by second particle
        const std::size_t n = L.bigStartBySecond.size() - 1;
        const std::uint32_t qEnd = L.bigStartBySecond[std::min<std::size_t>(ownTo, n)];
        for (std::uint32_t q = L.bigStartBySecond[std::min<std::size_t>(ownFrom, n)]; q < qEnd; ++q)
            one(L.bigPairs[q]);
    }
    runBatch<Record, false, true, true>(k, b, nt, is, js, sp, d, o, rec);
}
/// The contacts of one wall with its candidates [qb, qe) (its list, this thread's particles), batch by batch of
/// touching ones (WallBatch): the overlaps, the touching candidates' data gathered (a separated one's history ends),
/// the contact law (a branch-free loop per instruction set, with the scalar contact's operations lane by lane: the
/// same bits), then springs, recorded forces and fixed-point sums written back in list order. The wall's force,
/// torque and normal forces go to a, the dissipated energies to d.
template <class Accumulator>
void wallContacts(const Kernel& k, WallLawFunction law, BaseWall& w, int wi, std::size_t qb, std::size_t qe,
                  Accumulator& a, FixedTally& d, OverlapTally& o, double invqTW) {
    constexpr int B = WallBatch::B;
    WallBatch b;
    const Plane pl = w.getPlane();
    b.nx = pl.normal.X, b.ny = pl.normal.Y, b.nz = pl.normal.Z;
    b.qx = pl.point.X, b.qy = pl.point.Y, b.qz = pl.point.Z;
    b.ux = pl.velocity.X, b.uy = pl.velocity.Y, b.uz = pl.velocity.Z;
    const WallLawConstants K{k.dt, k.invqF, k.invqT, invqTW, k.perMass};
    auto& l = w.list;
    const std::uint32_t ws = w.getSpeciesIndex();
    std::uint32_t qs[B];
    std::size_t q = qb;
    while (q < qe) {
        // every candidate's overlap and data at place nt, kept by advancing nt if it touches (no branch: whether
        // it touches is unpredictable; most do, so gathering all costs less than a second pass for the touching)
        std::uint32_t ts[B];
        int nt = 0;
        for (; q < qe && nt < B; ++q) {
            const std::uint32_t j = l.slot[q];
            // prefetch the grain a few entries ahead: a wall's grains lie apart in large beds
            const std::uint32_t ahead = l.slot[std::min(q + 8, qe - 1)];
            prefetchParticle(k, ahead);
            __builtin_prefetch(&k.invM[ahead]);
            const Vec3D x = k.x[j], v = k.v[j], spin = k.w[j];
            const double overlap = k.r[j] - Vec3D::dot(pl.point - x, pl.normal);
            qs[nt] = static_cast<std::uint32_t>(q), ts[nt] = k.sp[j] * k.nsp + ws;
            b.overlap[nt] = overlap;
            b.r[nt] = k.r[j], b.invM[nt] = k.invM[j];
            b.px[nt] = x.X, b.py[nt] = x.Y, b.pz[nt] = x.Z;
            b.vx[nt] = v.X, b.vy[nt] = v.Y, b.vz[nt] = v.Z;
            b.wx[nt] = spin.X, b.wy[nt] = spin.Y, b.wz[nt] = spin.Z;
            const Vec3D s = l.spring[q];
            b.sx[nt] = s.X, b.sy[nt] = s.Y, b.sz[nt] = s.Z;
            l.spring[q] = Vec3D{}, l.fn[q] = 0, l.ft[q] = Vec3D{};
            nt += overlap > 0;
        }
        if (nt == 0) continue;
        // the contact parameters: one set when all grains of the batch are of one species
        const std::uint32_t t0 = ts[0];
        bool uniform = true;
        for (int c = 1; c < nt; ++c) uniform &= ts[c] == t0;
        setParameters(b, k.table, uniform, t0, ts, nt);
        law(b, nt, K);
        // write back, in list order
        a.contacts += static_cast<unsigned>(nt);
        for (int e = 0; e < 3; ++e) a.force[e] -= b.sumF[e], a.torque[e] -= b.sumT[e];
        a.normal += b.sumN, a.compressive += b.sumC;
        d.normal += b.sumEN, d.tangential += b.sumET, d.sliding += b.sumES;
        for (int c = 0; c < nt; ++c) {
            const std::uint32_t qc = qs[c], j = l.slot[qc];
            l.spring[qc] = Vec3D(b.sx[c], b.sy[c], b.sz[c]);
            l.fn[qc] = b.fn[c];
            l.ft[qc] = Vec3D(b.ftx[c], b.fty[c], b.ftz[c]);
            FixedVec &f = k.fAcc[j], &t = k.tAcc[j];
            f[0] += b.Fx[c], f[1] += b.Fy[c], f[2] += b.Fz[c];
            t[0] += b.tx[c], t[1] += b.ty[c], t[2] += b.tz[c];
            if (b.overlap[c] > o.screen() * b.r[c])
                o.see(b.overlap[c] / b.r[c], k.id[j], static_cast<std::uint32_t>(wi), wi);
        }
    }
}
} // namespace

#ifdef _OPENMP
#include <omp.h>
#endif

template <class F>
void DPMBase::inEqualBlocks(std::size_t n, int T, F&& f) const {
    if (T <= 1) {
        f(0, std::size_t(0), n);
        return;
    }
    checkThreads(); // each block is one thread's: all of them must run
#pragma omp parallel num_threads(T)
    {
        const auto t = static_cast<std::size_t>(threadIndex());
        f(static_cast<int>(t), n * t / T, n * (t + 1) / T);
    }
}

// ------------------------------------------------------------------------------------------------------------------
DPMBase::DPMBase() : particleHandler(this), wallHandler(this), interactionHandler(this) {
    particleHandler.setSpeciesHandler(&speciesHandler);
    setName("out");
}

DPMBase::~DPMBase() = default;

namespace {
/// Streams first, then the restart file (whose checkpoint records the streams' sizes).
std::array<File*, 3> streams(DPMBase& s) { return {&s.dataFile, &s.fStatFile, &s.eneFile}; }
} // namespace

void DPMBase::setName(const std::string& name) {
    if (name.empty()) fail("the simulation name must not be empty");
    name_ = name;
    dataFile.setBaseName(name + ".data");
    fStatFile.setBaseName(name + ".fstat");
    eneFile.setBaseName(name + ".ene");
    restartFile.setBaseName(name + ".restart");
}

void DPMBase::setTimeStep(double dt) {
    if (!(dt > 0) || !std::isfinite(dt)) fail("time step {} s is invalid; it must be > 0", dt);
    completePendingKick(); // a kick left pending is due with the step it belongs to
    dt_ = dt;
}

void DPMBase::setTimeMax(double t) {
    if (!(t >= 0) || !std::isfinite(t)) fail("timeMax {} s is invalid; it must be >= 0", t);
    timeMax_ = t;
}

const char* toString(Integrator i) {
    switch (i) {
    case Integrator::SYMPLECTIC_EULER: return "SYMPLECTIC_EULER";
    case Integrator::EXPLICIT_EULER: return "EXPLICIT_EULER";
    default: return "VELOCITY_VERLET";
    }
}

Integrator integratorFromString(const std::string& s) {
    if (s == "VELOCITY_VERLET" || s == "verlet") return Integrator::VELOCITY_VERLET;
    if (s == "SYMPLECTIC_EULER" || s == "euler") return Integrator::SYMPLECTIC_EULER;
    if (s == "EXPLICIT_EULER" || s == "explicit-euler") return Integrator::EXPLICIT_EULER;
    fail("unknown integrator '{}' (verlet, euler, explicit-euler)", s);
}

// How long libgomp's idle threads spin before they sleep. Its default (300 000 spins when neither OMP_WAIT_POLICY
// nor GOMP_SPINCOUNT is set; about 5 ms on the Zen 5 VM, 18 ns a spin) keeps a thread spinning while the one it
// waits for is not running: a two-thread run beside another two-thread job on two cores took 5-10x as long as
// alone. 3 000 spins (about 50 us there) still cover the gaps between a step's threaded passes, so on free cores
// the throughput is the same (docs/performance.md). libgomp reads its environment in its own constructor; this
// one has a higher priority and so runs first when libgomp is linked into the program (CMakeLists.txt links it
// statically for that). A user's OMP_WAIT_POLICY or GOMP_SPINCOUNT is left as set.
namespace {
__attribute__((constructor(101))) void defaultOpenMPSpin() {
    if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) setenv("GOMP_SPINCOUNT", "3000", 0);
}
} // namespace

void DPMBase::setNumberOfOMPThreads(int n) {
#ifdef _OPENMP
    // every threaded pass splits its work into exactly n blocks, so the runtime must give n threads: not fewer
    // through its thread limit (OMP_THREAD_LIMIT) or dynamic adjustment (OMP_DYNAMIC), which is switched off
    const int limit = std::min(256, omp_get_thread_limit());
    const char* why = limit < 256 ? " (the OpenMP thread limit, OMP_THREAD_LIMIT)" : "";
#else
    const int limit = 1;
    const char* why = "";
#endif
    if (n < 1 || n > limit) fail("number of threads {} is out of range; allowed: [1, {}]{}", n, limit, why);
#ifdef _OPENMP
    if (n > 1) omp_set_dynamic(0);
#endif
    threads_ = requestedThreads_ = n;
    governor_.reset(n);
    // DPM_ADAPT_THREADS=0 keeps every thread at every step (tests that must run on n threads, benchmarks)
    if (const char* a = std::getenv("DPM_ADAPT_THREADS")) {
        const std::string v(a);
        if (v != "0" && v != "1") fail("DPM_ADAPT_THREADS='{}' must be 0 (every thread at every step) or 1 (the default)", v);
        adaptThreads_ = v == "1";
    }
}

void DPMBase::chooseThreads(double stepSeconds) {
    const double sync = stepSync_;
    stepSync_ = 0;
    if (requestedThreads_ <= 1) return;
    const int before = threads_;
    if (threadSwitchEvery_ > 0) {
        if (step_ % threadSwitchEvery_ == 0) threads_ = threads_ == 1 ? requestedThreads_ : 1;
    } else if (adaptThreads_) {
        governor_.step(stepSeconds, sync);
        threads_ = governor_.threads();
    }
    if (threads_ != before) ++threadSwitches_;
    if (threads_ < requestedThreads_) ++reducedThreadSteps_;
}

void DPMBase::checkThreads() const {
#ifdef _OPENMP
    // a threaded pass started inside another parallel region gets one thread (nested regions are inactive), and
    // would skip the other blocks' work
    if (threads_ > 1 && omp_in_parallel())
        fail("number of threads {} cannot be used inside an OpenMP parallel region (nested regions get one thread); "
             "call the solver outside it or set 1 thread", threads_);
#endif
}

void DPMBase::setSaveCount(unsigned n) {
    for (File* f : {&dataFile, &fStatFile, &eneFile, &restartFile}) f->setSaveCount(n);
}

// ------------------------------------------------------------------------------------------------------------------
// checks

/// Calls visit(a, b, m_eff, kind) for every pair type present: particle pairs of species a <= b with their smallest
/// masses, and particle-wall contacts (a wall counts as infinite mass).
template <class Visit>
void forEachPairType(const ParticleHandler& P, const SpeciesHandler& S, const WallHandler& W, Visit&& visit) {
    const unsigned ns = S.getNumberOfObjects();
    std::vector<double> mMin(ns, std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k)
        if (!P.fixed[k]) mMin[P.species[k]] = std::min(mMin[P.species[k]], P.m[k]);
    for (unsigned a = 0; a < ns; ++a) {
        if (!std::isfinite(mMin[a])) continue;
        for (unsigned b = a; b < ns; ++b)
            if (std::isfinite(mMin[b])) visit(a, b, 1.0 / (1.0 / mMin[a] + 1.0 / mMin[b]), "particle pair");
        for (const BaseWall* w : W) visit(a, w->getSpeciesIndex(), mMin[a], "wall contact");
    }
}

double DPMBase::getStabilityLimit(std::string* which) const {
    double best = std::numeric_limits<double>::infinity();
    forEachPairType(particleHandler, speciesHandler, wallHandler, [&](unsigned a, unsigned b, double meff, const char* kind) {
        const BaseSpecies* s = speciesHandler.getMixedObject(a, b);
        const double w0sq = std::max(s->getStiffness(), 3.5 * s->getSlidingStiffness()) / meff;
        if (!(w0sq > 0)) return;
        const double w0 = std::sqrt(w0sq);
        const double zeta = s->getEffectiveDissipation(meff) / (2 * meff * w0);
        const double limit = 2.0 / w0 * (std::sqrt(1 + zeta * zeta) - zeta);
        if (limit < best) {
            best = limit;
            if (which)
                *which = fmt::format("{} of species {} and {} (k = {} N/m, m_eff = {:.4g} kg)", kind, a, b,
                                     s->getStiffness(), meff);
        }
    });
    return best;
}

double DPMBase::getSmallestCollisionTime() const {
    double best = std::numeric_limits<double>::infinity();
    forEachPairType(particleHandler, speciesHandler, wallHandler, [&](unsigned a, unsigned b, double meff, const char*) {
        const BaseSpecies* s = speciesHandler.getMixedObject(a, b);
        if (s->getStiffness() > 0) best = std::min(best, s->getCollisionTime(meff));
    });
    return best;
}

void DPMBase::checkSettings() const {
    if (!(dt_ > 0)) fail("the time step is not set (setTimeStep)");
    pairLaw(); // an unknown or unsupported DPM_SIMD stops the run here, before any output
    if (speciesHandler.getNumberOfObjects() == 0) fail("there is no species (speciesHandler.copyAndAddObject)");
    const unsigned ns = speciesHandler.getNumberOfObjects();
    for (const BaseWall* w : wallHandler) {
        if (w->getSpeciesIndex() >= ns) fail("wall {} has species {}, but there are only {} species", w->getIndex(),
                                             w->getSpeciesIndex(), ns);
        w->checkSettings();
    }
    const auto& P = particleHandler;
    for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k) {
        if (!(P.r[k] > 0)) fail("particle {} has radius {} m; a radius must be > 0", P.id[k], P.r[k]);
        if (!(P.m[k] > 0)) fail("particle {} has mass {} kg; a mass must be > 0", P.id[k], P.m[k]);
        if (!P.x[k].isFinite() || !P.v[k].isFinite())
            fail("particle {} has a non-finite position or velocity", P.id[k]);
    }
    std::string which;
    const double limit = getStabilityLimit(&which);
    if (stabilityCheck_ && dt_ > limit)
        fail("time step {:.6g} s exceeds the stability limit {:.6g} s of the stiffest contact, the {}", dt_, limit,
             which);
}

// ------------------------------------------------------------------------------------------------------------------
// solve

void DPMBase::prepareContactTable() {
    table_ = speciesHandler.makeContactTable();
    nSpecies_ = speciesHandler.getNumberOfObjects();
    rollingEnabled_ = false;
    for (const auto& p : table_) rollingEnabled_ = rollingEnabled_ || p.mur > 0;
    perMassDamping_ = false;
    for (const auto& p : table_) perMassDamping_ = perMassDamping_ || p.gammaPerMass != 0 || p.gammatPerMass != 0;
    neighbours_.rolling = rollingEnabled_;
    if (!quantaFromRestart_) {
        // Fixed-point quanta: 2^-52 of the force scale k r_max (the force at an overlap of one radius), i.e. a range
        // of 2^11 k r_max; particle torques likewise with one more factor r_max, wall torques with the domain size.
        double kMax = 0;
        for (const auto& p : table_) kMax = std::max({kMax, p.k, p.kt});
        const double rMax = std::max(particleHandler.getLargestRadius(), 1e-300);
        auto pow2 = [](double x) { return std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(x)))); };
        qF_ = pow2(std::max(kMax * rMax, 1e-300)) * 0x1p-52;
        qT_ = qF_ * pow2(rMax);
        qTW_ = qF_ * pow2(std::max({rMax, (max_ - min_).getLength(), 1e-300}));
    }
    invqF_ = 1.0 / qF_;
    invqT_ = 1.0 / qT_;
    invqTW_ = 1.0 / qTW_;
}

void DPMBase::initialiseSolve() {
    start_ = lastProgress_ = std::chrono::steady_clock::now();
    eneHeaderWritten_ = false;
    lastVtkStep_ = ~std::uint64_t(0);
    if (!restarted_) {
        time_ = 0;
        step_ = 0;
        setupInitialConditions();
    } else {
        for (BaseWall* w : wallHandler) w->actionsOnRestart();
        actionsOnRestart();
        // particles added on restart start with gravity only (their contacts appear in the first force pass)
        for (std::size_t id = particlesFromRestart_; id < particleHandler.getNumberOfObjects(); ++id) {
            const std::size_t k = particleHandler.slotOfId[id];
            particleHandler.f[k] = particleHandler.fixed[k] ? Vec3D{} : particleHandler.m[k] * gravity_;
        }
        if (resume_) {
            // continue this run's streams from the checkpoint; its frames at this step are already written
            for (File* f : streams(*this)) {
                f->resume(f->getCheckpointBytes());
                if (f->getCounter() > 0 && f->getLastSavedTimeStep() == step_) f->markWritten(step_);
            }
            for (File* f : getUserStreams()) f->resume(f->getCheckpointBytes());
            eneHeaderWritten_ = eneFile.getCounter() > 0;
            restartFile.markWritten(step_);
        } else {
            for (File* f : {&dataFile, &fStatFile, &eneFile, &restartFile}) f->resetCounters();
        }
    }
    startStep_ = step_;
    checkSettings();
    wallPtrs_.assign(wallHandler.begin(), wallHandler.end());
    prepareContactTable();
    actionsBeforeTimeLoop();
    if (!restarted_) {
        stateStep_ = step_;
        computeAllForces(true); // forces for the first half-kick (MercuryDPM does the same)
    } else {
        // forces, springs and records come from the restart file; build the lists and carry the history in
        stateStep_ = step_;
        neighbours_.build(particleHandler, wallPtrs_);
    }
}

void DPMBase::solve() {
    try {
        initialiseSolve();
        deferKick_ = fusedHalfKicks_;
        // run while at least half a step remains, so that timeMax/dt steps are done despite rounding in time += dt
        while (time_ < timeMax_ - 0.5 * dt_ && continueSolve()) computeOneTimeStep();
        completePendingKick();
        deferKick_ = false;
        finaliseSolve();
    } catch (...) {
        deferKick_ = false;
        setKickPending(false);
        abortOutputs();
        throw;
    }
}

void DPMBase::computeTimeSteps(std::uint64_t n) {
    const bool outer = deferKick_;
    deferKick_ = fusedHalfKicks_;
    try {
        for (std::uint64_t s = 0; s < n; ++s) computeOneTimeStep();
    } catch (...) {
        deferKick_ = outer;
        setKickPending(false);
        throw;
    }
    completePendingKick();
    deferKick_ = outer;
}

void DPMBase::setKickPending(bool pending) {
    particleHandler.pendingHalfKick_ = pending ? 0.5 * dt_ : 0.0;
}

void DPMBase::completePendingKick() {
    if (!kickPending()) return;
    setKickPending(false);
    secondHalfKick();
}

void DPMBase::abortOutputs() {
    for (File* f : {&dataFile, &fStatFile, &eneFile}) f->abort();
    for (File* f : getUserStreams()) f->abort();
}

bool DPMBase::outputsDueAt(std::uint64_t step) const {
    return fStatFile.isDue(step) || eneFile.isDue(step) || restartFile.isDue(step) ||
           (vtkEvery_ > 0 && step % vtkEvery_ == 0);
}

void DPMBase::computeOneTimeStep() {
    using clock = std::chrono::steady_clock;
    auto t0 = clock::now();
    // the outputs see the state of step by step: no kick is left pending when one is written
    if (kickPending() && (dataFile.isDue(step_) || outputsDueAt(step_))) completePendingKick();
    writeOutputFiles();
    auto t1 = clock::now();
    integrateBeforeForceComputation();
    stateStep_ = step_ + 1;
    auto t2 = clock::now();
    actionsBeforeTimeStep();
    // record contact data when the next step writes it, or when this is predictably the last step
    const bool record = recordAlways_ || outputsDueAt(step_ + 1) || time_ + 1.5 * dt_ >= timeMax_;
    computeAllForces(record);
    actionsAfterTimeStep();
    auto t3 = clock::now();
    integrateAfterForceComputation();
    time_ += dt_;
    ++step_;
    auto t4 = clock::now();
    auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    if (timing_) {
        timers_.output += s(t0, t1);
        timers_.integration += s(t1, t2) + s(t3, t4);
        timers_.total += s(t0, t4);
    }
    chooseThreads(s(t1, t4)); // the step without its output
    if (energyCheckEvery_ > 0 && step_ % energyCheckEvery_ == 0) {
        completePendingKick();
        checkEnergy();
    }
    if (progressInterval_ > 0 && (step_ & 255) == 0) progress();
}

void DPMBase::integrateBeforeForceComputation() {
    checkThreads();
    auto& P = particleHandler;
    const std::size_t n = P.getNumberOfObjects();
    // velocity Verlet: half-kick with F(t) now, half after the force pass; symplectic Euler: the whole kick now, then
    // the drift; explicit Euler: the drift with the old velocity, then the whole kick
    const double h = integrator_ == Integrator::VELOCITY_VERLET ? 0.5 * dt_ : dt_;
    const bool driftFirst = integrator_ == Integrator::EXPLICIT_EULER;
    int finite = 1;
    const std::size_t nSmall = neighbours_.nSmall;
    const int T = std::max(1, threads_);
    // each thread's two largest grain displacements since the last build (NeighbourList::update's criterion)
    threadDisp_.assign(T, Displacements{});
    // the last step's second half-kick, if it was left for this pass (velocity Verlet): the same operations
    // secondHalfKick() performs, particle by particle, before this step's
    const bool pending = kickPending();
    const double h2 = 0.5 * dt_;
    setKickPending(false);
    if (pending) ++fusedKicks_;
    const auto passFrom = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(T) if (T > 1) reduction(& : finite)
    {
        const auto from = std::chrono::steady_clock::now();
        const auto [begin, end] = threadBlock(threadIndex(), T, n);
        Displacements disp;
        for (std::size_t k = begin; k < end; ++k) {
            if (pending) {
                P.v[k] = ParticleHandler::halfKick(P.v[k], P.f[k], P.invM[k], h2);
                P.w[k] = ParticleHandler::halfKick(P.w[k], P.t[k], P.invI[k], h2);
            }
            // half-kick, drift
            if (driftFirst) P.x[k] += P.v[k] * dt_;
            P.v[k] += P.f[k] * (P.invM[k] * h);
            if (!driftFirst) P.x[k] += P.v[k] * dt_;
            P.w[k] += P.t[k] * (P.invI[k] * h);
            const double d2 = (P.x[k] - P.xRef[k]).getLengthSquared();
            finite &= d2 < std::numeric_limits<double>::max();
            if (k < nSmall) disp.see(d2);
        }
        threadDisp_[threadIndex()] = disp;
        if (T > 1) particleShares_.addBusy(threadIndex(), T, std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count());
    }
    if (T > 1) timePass(particleShares_, std::chrono::duration<double>(std::chrono::steady_clock::now() - passFrom).count());
    disp_ = Displacements{};
    for (const Displacements& d : threadDisp_) disp_.see(d.firstSq), disp_.see(d.secondSq);
    if (!finite) {
        for (std::size_t k = 0; k < n; ++k)
            if (!P.x[k].isFinite() || !P.v[k].isFinite())
                fail("the state is not finite at step {} (t = {:.9g} s): particle {} has position ({}, {}, {}) and "
                     "velocity ({}, {}, {}); the run is unstable (check the time step against the stability limit)",
                     step_, time_, P.id[k], P.x[k].X, P.x[k].Y, P.x[k].Z, P.v[k].X, P.v[k].Y, P.v[k].Z);
    }
    for (BaseWall* w : wallHandler) w->integrateBeforeForceComputation(time_, dt_);
}

void DPMBase::integrateAfterForceComputation() {
    // merging: the particles' second half-kick waits for the next step's first, which performs it first (same bits)
    if (deferKick_ && integrator_ == Integrator::VELOCITY_VERLET)
        setKickPending(true);
    else
        secondHalfKick();
    for (BaseWall* w : wallHandler) w->integrateAfterForceComputation(time_ + dt_, dt_);
}

void DPMBase::secondHalfKick() {
    checkThreads();
    auto& P = particleHandler;
    const std::size_t n = P.getNumberOfObjects();
    const double h = integrator_ == Integrator::VELOCITY_VERLET ? 0.5 * dt_ : 0.0;
    const int T = std::max(1, threads_);
    const auto passFrom = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(T) if (T > 1)
    {
        const auto from = std::chrono::steady_clock::now();
        const auto [begin, end] = threadBlock(threadIndex(), T, n);
        for (std::size_t k = begin; k < end; ++k) {
            P.v[k] = ParticleHandler::halfKick(P.v[k], P.f[k], P.invM[k], h);
            P.w[k] = ParticleHandler::halfKick(P.w[k], P.t[k], P.invI[k], h);
        }
        if (T > 1) particleShares_.addBusy(threadIndex(), T, std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count());
    }
    if (T > 1) timePass(particleShares_, std::chrono::duration<double>(std::chrono::steady_clock::now() - passFrom).count());
}

void DPMBase::LoadShares::update(int T, bool measured) {
    if (T <= 1) {
        speed.clear(), cut.clear(), busy.clear(), pass.clear();
        return;
    }
    if (static_cast<int>(speed.size()) != T) {
        speed.assign(T, 1.0);
        busy.assign(T, 0.0);
        pass.assign(T, 0.0);
        cut.clear();
        measured = false;
    }
    if (measured && cut.size() == static_cast<std::size_t>(T) + 1) {
        // each thread's speed in this work (its share over its time), relative to the mean, smoothed over about 20
        // updates so that one preempted pass does not move the split much
        rate.resize(T); // sized once: no allocation per pass
        double mean = 0;
        for (int t = 0; t < T; ++t) {
            const double work = cut[t + 1] - cut[t]; // the shares the work used
            rate[t] = busy[t] > 0 && work > 0 ? work / busy[t] : 0.0;
            mean += rate[t] / T;
        }
        if (mean > 0)
            for (int t = 0; t < T; ++t) speed[t] = 0.95 * speed[t] + 0.05 * (rate[t] > 0 ? rate[t] / mean : 1.0);
    }
    if (measured) std::fill(busy.begin(), busy.end(), 0.0);
    // shares proportional to the speeds, none below a quarter of an equal share
    double sum = 0;
    for (int t = 0; t < T; ++t) sum += std::max(speed[t], 0.25);
    cut.assign(T + 1, 0.0);
    for (int t = 0; t < T; ++t) cut[t + 1] = cut[t] + std::max(speed[t], 0.25) / sum;
    cut[T] = 1.0;
}

void DPMBase::computeAllForces(bool record) {
    using clock = std::chrono::steady_clock;
    auto& P = particleHandler;
    checkThreads();
    if (wallPtrs_.size() != wallHandler.getNumberOfObjects()) {
        wallPtrs_.assign(wallHandler.begin(), wallHandler.end());
        P.needsRebuild = true;
    }
    if (nSpecies_ != speciesHandler.getNumberOfObjects()) prepareContactTable();
    auto t0 = clock::now();
    neighbours_.setTimeStep(dt_);
    neighbours_.setThreads(std::max(1, threads_));
    if (neighbours_.update(P, wallPtrs_, disp_)) disp_ = Displacements{};
    auto t1 = clock::now();

    // Threads split the grain rows; the large-particle pairs and each wall's candidates go with their grain's row.
    // A thread owns the particles of its rows (the last thread also the large particles) and accumulates into their
    // arrays; its contributions to other particles go to its spill, which the owners add once it is done (no barrier:
    // each thread waits only for the threads below it, and only for the grains their rows reach). The
    // sums are integers, so the result is the same bits for any number of threads.
    const int T = std::max(1, threads_);
    const std::size_t n = P.getNumberOfObjects();
    const std::size_t nw = wallPtrs_.size();
    if (threadRecords_.size() != static_cast<std::size_t>(T) || (T > 1 && spill_[0].at.size() != n)) {
        spill_.assign(T - 1, {}); // the last thread owns all the particles its pairs touch
        for (auto& s : spill_) s.resize(n);
        rollingT_.clear();
        threadRecords_.assign(T, {});
        bigRecords_.assign(T, {});
        bigRecordPlaces_.assign(T, {});
    }
    if (T > 1 && rollingEnabled_ && rollingT_.size() != n) rollingT_.assign(n, FixedVec{0, 0, 0});
    threadDiss_.assign(T, FixedTally{});
    pairShares_.update(T, false);
    particleShares_.update(T, false);
    threadOverlap_.assign(T, OverlapRecord{});
    wallAcc_.assign(static_cast<std::size_t>(T) * nw, WallAccumulator{});
    if (record) records_.clear();
    auto& L = neighbours_;
    // each thread takes one contiguous block of grain rows holding its share of the listed pairs; passes that record
    // the contacts share them equally, so that the records (and the files written from them) come in the same order
    // whatever the threads' speeds
    {
        const std::uint32_t rows = L.nSmall;
        rowCut_.assign(T + 1, 0);
        for (int u = 1; u < T; ++u) {
            const double share = record ? static_cast<double>(u) / T : pairShares_.cut[u];
            const auto target = static_cast<std::uint64_t>(share * L.rowStart[rows]);
            rowCut_[u] = static_cast<std::uint32_t>(
                std::lower_bound(L.rowStart.begin(), L.rowStart.begin() + rows, target) - L.rowStart.begin());
        }
        rowCut_[T] = rows;
    }
    // a half list of grains of one species (the study's) gives batches of one parameter set, without a look-up
    const std::uint32_t grainPair = L.grainSpecies != ~0u ? L.grainSpecies * nSpecies_ + L.grainSpecies : ~0u;
    const PairLawFunction law = pairLaw(); // may throw (DPM_SIMD): not inside the threaded region
    const WallLawFunction wallLawFn = wallLaw();
    std::chrono::steady_clock::time_point t2, t3;
    if (T > 1 && passDoneThreads_ != T) passDone_ = std::make_unique<PassSignal[]>(T), passDoneThreads_ = T;
    const std::uint64_t pass = ++forcePass_;
    const auto passFrom = clock::now();
#pragma omp parallel num_threads(T) if (T > 1)
    {
        const int t = threadIndex();
        const auto busyFrom = clock::now();
        ForceSpill* spill = t < T - 1 ? &spill_[t] : nullptr;
        if (spill) spill->clear(); // its entries were added to their particles in the last pass
        Kernel k{P.x.data(), P.v.data(), P.w.data(), P.r.data(), P.invM.data(), P.species.data(), P.id.data(),
                 P.fAcc.data(), P.tAcc.data(), t == T - 1 ? static_cast<std::uint32_t>(n) : rowCut_[t + 1],
                 spill, table_.data(), nSpecies_, perMassDamping_, grainPair, dt_, invqF_, invqT_, law};
        FixedTally d; // thread-local: one shared cache line would bounce between the threads at every contact
        OverlapTally o;
        std::vector<PairRecord>* rec = record ? (t == 0 ? &records_ : &threadRecords_[t]) : nullptr;
        if (rec && t > 0) rec->clear();
        // the large-particle pairs' records apart, with their places in the grouped order (merged after the pass)
        std::vector<PairRecord>* bigRec = record ? &bigRecords_[t] : nullptr;
        std::vector<std::uint32_t>* bigPlaces = record ? &bigRecordPlaces_[t] : nullptr;
        if (record) bigRec->clear(), bigPlaces->clear();
        // the rows [rowCut_[t], uncheckedTo) reach no grain beyond the thread's own (reachBefore is a running
        // maximum: one past the largest partner of all the rows before; the last thread owns every grain)
        std::uint32_t uncheckedTo = rowCut_[t];
        if (t == T - 1)
            uncheckedTo = rowCut_[t + 1];
        else if (L.reachBefore.size() == L.nSmall + 1u) {
            const auto from = L.reachBefore.begin() + rowCut_[t], to = L.reachBefore.begin() + rowCut_[t + 1] + 1;
            const auto past = std::upper_bound(from, to, k.ownTo); // the first place beyond ownTo
            if (past != from) uncheckedTo = static_cast<std::uint32_t>(past - L.reachBefore.begin()) - 1;
        }
        // particle pairs: grains from the half list, then the large-particle pairs
        auto pairs = [&](auto recordTag) {
            constexpr bool R = decltype(recordTag)::value;
            // (a row's own grain is always this thread's; so are its partners in the rows before uncheckedTo, all of
            // them when one thread does the whole pass: the check costs 2.5 % of the rows' time, and only the rows
            // next to the next thread's need it)
            grainRows<R, false>(k, L, rowCut_[t], uncheckedTo, L.spring.data(), d, o, rec);
            grainRows<R, true>(k, L, uncheckedTo, rowCut_[t + 1], L.spring.data(), d, o, rec);
            // the large-particle pairs of this thread's grains (a pair of two large particles: the last thread's)
            largeParticlePairs<R>(k, L, rowCut_[t], t == T - 1 ? ~0u : rowCut_[t + 1], d, o, bigRec, bigPlaces);
        };
        if (record) pairs(std::true_type{});
        else pairs(std::false_type{});
        if (t == 0) t2 = clock::now();

        // walls: each candidate against the wall's plane
        for (std::size_t wi = 0; wi < nw; ++wi) {
            BaseWall* w = wallPtrs_[wi];
            auto& l = w->list;
            WallAccumulator a; // thread-local, stored once per wall
            // the candidates among this thread's particles (the list is in ascending slot order)
            const auto slotFrom = [&](int u) {
                if (u == 0) return std::size_t(0);
                if (u == T) return l.slot.size();
                return static_cast<std::size_t>(std::lower_bound(l.slot.begin(), l.slot.end(), rowCut_[u]) - l.slot.begin());
            };
            wallContacts(k, wallLawFn, *w, static_cast<int>(wi), slotFrom(t), slotFrom(t + 1), a, d, o, invqTW_);
            wallAcc_[static_cast<std::size_t>(t) * nw + wi] = a;
        }
        // the rolling torques of all contacts, by thread 0 (into their own buffer when threads share the pass)
        if (rollingEnabled_ && t == 0) addRollingResistance(T > 1 ? rollingT_.data() : P.tAcc.data(), d);
        threadDiss_[t] = d;
        threadOverlap_[t] = {o.ratio, o.idP, o.idI, o.wall};
        if (t == 0) t3 = clock::now();
        if (spill) spill->publish();
        if (T > 1) passDone_[t].pass.store(pass, std::memory_order_release);
        // totals: the integer sums of this thread's particles (the grains of its rows; the last thread's also the
        // large particles), back to double, plus gravity
        const std::uint32_t qBegin = rowCut_[t], grainsEnd = t == T - 1 ? L.nSmall : rowCut_[t + 1];
        const std::size_t qEnd = t == T - 1 ? n : grainsEnd;
        const bool rolling = T > 1 && rollingEnabled_;
        auto totals = [&](std::size_t from, std::size_t to) {
            for (std::size_t q = from; q < to; ++q) {
                if (rolling) {
                    for (int c = 0; c < 3; ++c) P.tAcc[q][c] += rollingT_[q][c];
                    rollingT_[q] = FixedVec{0, 0, 0};
                }
                P.f[q] = fromFixed<Vec3D>(P.fAcc[q], qF_);
                if (!P.fixed[q]) P.f[q] += P.m[q] * gravity_;
                P.t[q] = fromFixed<Vec3D>(P.tAcc[q], qT_);
                P.fAcc[q] = {0, 0, 0};
                P.tAcc[q] = {0, 0, 0};
            }
        };
        double waited = 0;
        if (t == 0) {
            totals(qBegin, qEnd); // no other thread's pairs reach the first thread's particles
        } else {
            // The threads below spill onto the grains their rows reach and onto the large particles (thread 0 also
            // puts its rolling torques onto every particle): the grains beyond first, then, once those threads are
            // done, their spills and the rest.
            const std::size_t reached =
                rolling || L.reachBefore.size() != L.nSmall + 1u
                    ? grainsEnd
                    : std::clamp<std::size_t>(L.reachBefore[qBegin], qBegin, grainsEnd);
            totals(reached, grainsEnd);
            const auto waitFrom = clock::now();
            for (int u = 0; u < t; ++u)
                for (unsigned spins = 0; passDone_[u].pass.load(std::memory_order_acquire) != pass; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
                    __builtin_ia32_pause();
#endif
                    if ((spins & 0x3ff) == 0x3ff) std::this_thread::yield(); // more threads than cores
                }
            waited = std::chrono::duration<double>(clock::now() - waitFrom).count();
            for (int u = 0; u < t; ++u)
                for (const ForceSpill::Entry& e : spill_[u].published) {
                    if (e.j < qBegin || e.j >= qEnd) continue;
                    for (int c = 0; c < 3; ++c) {
                        P.fAcc[e.j][c] += e.f[c];
                        P.tAcc[e.j][c] += e.t[c];
                    }
                }
            totals(qBegin, reached);
            totals(grainsEnd, qEnd);
        }
        // this thread's working time (not its wait), for the load balance of the rows
        if (T > 1) pairShares_.addBusy(t, T, std::chrono::duration<double>(clock::now() - busyFrom).count() - waited);
    }
    if (T > 1) timePass(pairShares_, std::chrono::duration<double>(clock::now() - passFrom).count());
    // a recording pass split its rows equally, not by the shares: its times are not a measurement of them (the
    // particle passes always follow their shares)
    if (record) std::fill(pairShares_.busy.begin(), pairShares_.busy.end(), 0.0);
    else pairShares_.update(T, true);
    particleShares_.update(T, true); // the integration passes' times
    for (std::size_t wi = 0; wi < nw; ++wi) {
        WallAccumulator sum;
        for (int t = 0; t < T; ++t) sum += wallAcc_[static_cast<std::size_t>(t) * nw + wi];
        wallPtrs_[wi]->setResults(fromFixed<Vec3D>(sum.force, qF_), fromFixed<Vec3D>(sum.torque, qTW_),
                                  static_cast<double>(sum.normal) * qF_, static_cast<double>(sum.compressive) * qF_,
                                  sum.contacts);
    }
    // the largest overlap of the pass: warn at 5 % of the radius, stop at the limit
    OverlapRecord worst;
    for (const auto& x : threadOverlap_)
        if (x.ratio > worst.ratio) worst = x;
    if (worst.ratio > maxOverlap_.ratio) maxOverlap_ = worst;
    if (worst.ratio > overlapWarning_ && !overlapWarned_) {
        overlapWarned_ = true;
        std::cerr << fmt::format("warning: at step {} (t = {:.6g} s) {} overlap by {:.1f} % of the radius, beyond the {:.0f} % "
                                 "up to which the linear spring-dashpot contact is accurate (warned once per run)\n",
                                 step_, time_, describe(worst), 100 * worst.ratio, 100 * overlapWarning_);
    }
    if (worst.ratio > overlapLimit_)
        fail("blow-up at step {} (t = {:.6g} s): {} overlap by {:.0f} % of the radius (limit {:.0f} %); the time step {:.3g} s "
             "is too large for these contacts or the impact too violent for this stiffness",
             step_, time_, describe(worst), 100 * worst.ratio, 100 * overlapLimit_, dt_);
    FixedTally d;
    for (const auto& x : threadDiss_) {
        d.normal += x.normal;
        d.tangential += x.tangential;
        d.sliding += x.sliding;
    }
    if (record) {
        // the grain pairs in row order (the threads' blocks of rows in order), then the large-particle pairs in the
        // grouped order, merged from the threads by their places: the order one thread makes, for any split
        for (int t = 1; t < T; ++t) records_.insert(records_.end(), threadRecords_[t].begin(), threadRecords_[t].end());
        std::vector<int> from(T, 0);
        for (;;) {
            int next = -1;
            for (int t = 0; t < T; ++t)
                if (from[t] < static_cast<int>(bigRecordPlaces_[t].size()) &&
                    (next < 0 || bigRecordPlaces_[t][from[t]] < bigRecordPlaces_[next][from[next]]))
                    next = t;
            if (next < 0) break;
            records_.push_back(bigRecords_[next][from[next]++]);
        }
    }
    dissipation_.normal += static_cast<double>(d.normal) * qT_;
    dissipation_.tangential += static_cast<double>(d.tangential) * qT_;
    dissipation_.sliding += static_cast<double>(d.sliding) * qT_;
    if (record) recordsStep_ = stateStep_;
    computeAdditionalForces();
    auto t4 = clock::now();
    if (timing_) {
        auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
        timers_.neighbours += s(t0, t1);
        timers_.forces += s(t1, t2) + s(t3, t4);
        timers_.walls += s(t2, t3);
    }
}

void DPMBase::finaliseSolve() {
    // final write of every file (unless this step was just written)
    if (!pairRecordsAreCurrent()) evaluatePairRecords();
    auto due = [&](File& f) { return f.getFileType() != FileType::NO_FILE && f.getLastSavedTimeStep() != step_; };
    if (due(dataFile)) writeDataFrame();
    if (due(fStatFile)) writeFstatFrame();
    if (due(eneFile)) writeEneLine();
    if (vtkEvery_ > 0) writeVtkFrame();
    if (restartFile.getFileType() != FileType::NO_FILE) writeRestartFile();
    actionsAfterSolve();
    for (File* f : {&dataFile, &fStatFile, &eneFile}) f->commit();
}

void DPMBase::progress() {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - lastProgress_).count() < progressInterval_) return;
    lastProgress_ = now;
    completePendingKick(); // the progress line may show velocities (the kinetic energy)
    printTime();
}

void DPMBase::printTime() const {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double done = static_cast<double>(step_ - startStep_);
    const double rate = wall > 0 ? done * particleHandler.getNumberOfObjects() / wall : 0;
    const double target = getTargetTime();
    const double frac = target > 0 ? time_ / target : 0;
    const double remainingSteps = target > time_ ? (target - time_) / dt_ : 0;
    const double eta = done > 0 ? remainingSteps * wall / done : 0;
    std::cout << fmt::format("t = {:.6f} s ({:5.1f} %)  {:.3g} particle-steps/s  Ekin = {:.4g} J  ETA {:.0f} s\n",
                             time_, 100 * frac, rate, getKineticEnergy(), eta)
              << std::flush;
}

double DPMBase::getEnergyBalance() const {
    double walls = 0;
    for (const BaseWall* w : wallHandler) walls += w->getEnergy();
    return getKineticEnergy() + getRotationalEnergy() + getGravitationalEnergy() + getElasticEnergy() +
           dissipation_.total() + walls;
}

void DPMBase::checkEnergy() {
    const double e = getEnergyBalance();
    if (energyParticles_ != particleHandler.getNumberOfObjects()) {
        // first check, or particles added: new baseline; the scale is the energy the system holds (kinetic, elastic)
        // and can still release (the grains' potential energy above the lowest particle bottom)
        const auto& P = particleHandler;
        energyParticles_ = P.getNumberOfObjects();
        energyBase_ = e;
        const double g = gravity_.getLength();
        double floor = std::numeric_limits<double>::infinity();
        const Vec3D up = g > 0 ? -gravity_ / g : Vec3D{};
        for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k)
            if (!P.fixed[k]) floor = std::min(floor, Vec3D::dot(P.x[k], up) - P.r[k]);
        const double m = P.getMass();
        const double height = m > 0 && std::isfinite(floor) ? Vec3D::dot(P.getMassTimesPosition() / m, up) - floor : 0;
        energyScale_ = getKineticEnergy() + getRotationalEnergy() + getElasticEnergy() + m * g * std::max(0.0, height);
        return;
    }
    if (particleHandler.getNumberOfObjects() > 0 && energyScale_ > 0 && e - energyBase_ > energyBound_ * energyScale_) {
        const auto& P = particleHandler;
        std::size_t fast = 0;
        for (std::size_t k = 1; k < P.getNumberOfObjects(); ++k)
            if (P.m[k] * P.v[k].getLengthSquared() > P.m[fast] * P.v[fast].getLengthSquared()) fast = k;
        fail("blow-up at step {} (t = {:.6g} s): the energy balance grew by {:.3g} J, {:.3g} x the energy scale {:.3g} J "
             "(limit {}); the largest kinetic energy is particle {}'s (speed {:.3g} m/s); time step {:.3g} s",
             step_, time_, e - energyBase_, (e - energyBase_) / energyScale_, energyScale_, energyBound_, P.id[fast],
             P.v[fast].getLength(), dt_);
    }
}

std::string DPMBase::describe(const OverlapRecord& o) const {
    if (o.wall >= 0) return fmt::format("particle {} and wall {}", o.idP, o.wall);
    return fmt::format("particles {} and {}", o.idP, o.idI);
}

double DPMBase::getGravitationalEnergy() const { return -Vec3D::dot(gravity_, particleHandler.getMassTimesPosition()); }

Vec3D DPMBase::pairRollingSpring(const PairRecord& r) const {
    const auto& L = neighbours_;
    const auto& P = particleHandler;
    if (!rollingEnabled_ || L.rollSpring.size() != L.partner.size() || r.idP >= P.slotOfId.size() ||
        r.idI >= P.slotOfId.size())
        return r.rolling;
    const std::uint32_t a = P.slotOfId[r.idP], b = P.slotOfId[r.idI];
    auto find = [&](std::uint32_t i, std::uint32_t j) -> const Vec3D* {
        if (i >= L.nSmall) return nullptr;
        for (std::uint32_t q = L.rowStart[i]; q < L.rowStart[i + 1]; ++q)
            if (L.partner[q] == j) return &L.rollSpring[q];
        return nullptr;
    };
    if (const Vec3D* x = find(a, b)) return *x;
    if (const Vec3D* x = find(b, a)) return *x;
    for (const auto& bp : L.bigPairs)
        if ((bp.i == a && bp.j == b) || (bp.i == b && bp.j == a)) return bp.rollSpring;
    return r.rolling;
}

void DPMBase::addRollingResistance(FixedVec* tAcc, FixedTally& d) {
    const auto& P = particleHandler;
    auto& L = neighbours_;
    auto pair = [&](std::uint32_t i, std::uint32_t j, Vec3D& xi) {
        const Vec3D dx = P.x[i] - P.x[j];
        const double rs = P.r[i] + P.r[j];
        const double d2 = dx.getLengthSquared();
        if (d2 >= rs * rs) {
            xi = Vec3D{};
            return;
        }
        const ContactParameters& p = table_[P.species[i] * nSpecies_ + P.species[j]];
        if (!(p.mur > 0)) return;
        const double dist = std::sqrt(d2);
        const Vec3D n = dx / dist;
        const double meff = reducedMass(P.invM[i], P.invM[j]);
        const double fn = p.k * (rs - dist) - (p.gammaConstant + p.gammaPerMass * meff) * Vec3D::dot(P.v[i] - P.v[j], n);
        const RollingOutcome o = rollingResistance(p, P.r[i] * P.r[j] / rs, n, P.w[i] - P.w[j], fn, meff, dt_, xi);
        (o.slips ? d.sliding : d.tangential) += fixedOf(o.energy * invqT_);
        const Vec3D T = o.torque;
        addFixed(tAcc[i], T, invqT_);
        subFixed(tAcc[j], T, invqT_);
    };
    for (std::uint32_t i = 0; i < L.nSmall; ++i)
        for (std::uint32_t q = L.rowStart[i]; q < L.rowStart[i + 1]; ++q) pair(i, L.partner[q], L.rollSpring[q]);
    // the large particles' and the fast grains' pairs (their own lists)
    for (auto& b : L.bigPairs) pair(b.i, b.j, b.rollSpring);
    for (BaseWall* w : wallPtrs_) {
        auto& l = w->list;
        if (l.rollSpring.size() != l.slot.size()) continue;
        const Plane pl = w->getPlane();
        const Vec3D n = -pl.normal;
        for (std::size_t q = 0; q < l.slot.size(); ++q) {
            const std::uint32_t j = l.slot[q];
            const double overlap = P.r[j] - Vec3D::dot(pl.point - P.x[j], pl.normal);
            if (overlap <= 0) {
                l.rollSpring[q] = Vec3D{};
                continue;
            }
            const ContactParameters& p = table_[P.species[j] * nSpecies_ + w->getSpeciesIndex()];
            if (!(p.mur > 0)) continue;
            const double meff = 1.0 / P.invM[j];
            const double fn = p.k * overlap - (p.gammaConstant + p.gammaPerMass * meff) * Vec3D::dot(P.v[j] - pl.velocity, n);
            const RollingOutcome o = rollingResistance(p, P.r[j], n, P.w[j], fn, meff, dt_, l.rollSpring[q]);
            (o.slips ? d.sliding : d.tangential) += fixedOf(o.energy * invqT_);
            addFixed(tAcc[j], o.torque, invqT_);
        }
    }
}

// ------------------------------------------------------------------------------------------------------------------
// contact snapshots

void DPMBase::evaluatePairRecords() const {
    // the state's contact forces without advancing any spring (same law, UpdateSpring = false)
    const auto& P = particleHandler;
    records_.clear();
    auto one = [&](std::uint32_t i, std::uint32_t j, const Vec3D& spring, const Vec3D& rolling,
                   std::vector<PairRecord>& out) {
        const Vec3D dx = P.x[i] - P.x[j];
        const double rs = P.r[i] + P.r[j];
        const double d2 = dx.getLengthSquared();
        if (d2 >= rs * rs) return;
        const double dist = std::sqrt(d2);
        const Vec3D n = dx / dist;
        const double overlap = rs - dist;
        const Vec3D armI = n * -(P.r[i] - 0.5 * overlap), armJ = n * (P.r[j] - 0.5 * overlap);
        const Vec3D vrel = (P.v[i] + Vec3D::cross(P.w[i], armI)) - (P.v[j] + Vec3D::cross(P.w[j], armJ));
        Vec3D xi = spring;
        const ContactForce c = linearSpringDashpot<false>(table_[P.species[i] * nSpecies_ + P.species[j]], overlap, n,
                                                          vrel, P.v[i] - P.v[j], 1.0 / dist,
                                                          reducedMass(P.invM[i], P.invM[j]), dt_, xi);
        out.push_back({P.id[i], P.id[j], c.fn, c.ft, spring, rolling});
    };
    const auto& L = neighbours_;
    if (L.rowStart.size() == L.nSmall + 1u) {
        // blocks of rows on the threads, each into its own buffer, appended in block order: the order one thread makes
        auto rows = [&](std::uint32_t from, std::uint32_t to, std::vector<PairRecord>& out) {
            for (std::uint32_t i = from; i < to; ++i)
                for (std::uint32_t q = L.rowStart[i]; q < L.rowStart[i + 1]; ++q)
                    one(i, L.partner[q], L.spring[q], L.rollSpring.empty() ? Vec3D{} : L.rollSpring[q], out);
        };
        const int T = L.nSmall >= 1024 ? std::max(1, threads_) : 1;
        evaluationRecords_.resize(T);
        inEqualBlocks(L.nSmall, T, [&](int t, std::size_t from, std::size_t to) {
            std::vector<PairRecord>& out = t == 0 ? records_ : evaluationRecords_[t];
            if (t > 0) out.clear();
            rows(static_cast<std::uint32_t>(from), static_cast<std::uint32_t>(to), out);
        });
        for (int t = 1; t < T; ++t)
            records_.insert(records_.end(), evaluationRecords_[t].begin(), evaluationRecords_[t].end());
    }
    for (const std::uint32_t q : L.bigByFirst) {
        const NeighbourList::BigPair& b = L.bigPairs[q];
        one(b.i, b.j, b.spring, b.rollSpring, records_);
    }
    recordsStep_ = stateStep_;
}

const std::vector<PairRecord>& DPMBase::getPairRecords() const {
    if (!pairRecordsAreCurrent()) evaluatePairRecords();
    return records_;
}

Interaction DPMBase::makePairInteraction(const PairRecord& r) const {
    Interaction c;
    SphericalParticle* I = particleHandler.getObject(r.idI);
    c.P_ = particleHandler.getObject(r.idP);
    c.I_ = I;
    const Vec3D xP = c.P_->getPosition(), xI = I->getPosition();
    const double rP = c.P_->getRadius(), rI = I->getRadius();
    c.distance_ = (xP - xI).getLength();
    c.normal_ = (xP - xI) / c.distance_;
    c.overlap_ = rP + rI - c.distance_;
    c.contactPoint_ = xP - c.normal_ * (rP - 0.5 * c.overlap_);
    c.fn_ = r.fn;
    c.ft_ = r.ft;
    c.spring_ = r.spring;
    c.rollingSpring_ = pairRollingSpring(r);
    return c;
}

Interaction DPMBase::makeWallInteraction(const BaseWall& w, std::size_t k) const {
    Interaction c;
    const std::uint32_t slot = w.list.slot[k];
    c.P_ = particleHandler.getObject(particleHandler.id[slot]);
    c.I_ = const_cast<BaseWall*>(&w);
    c.wall_ = static_cast<int>(w.getIndex());
    const Plane pl = w.getPlane();
    const Vec3D x = particleHandler.x[slot];
    const double r = particleHandler.r[slot];
    c.distance_ = Vec3D::dot(pl.point - x, pl.normal);
    c.overlap_ = r - c.distance_;
    c.normal_ = -pl.normal;
    c.contactPoint_ = x + pl.normal * (r - 0.5 * c.overlap_);
    c.fn_ = w.list.fn[k];
    c.ft_ = w.list.ft[k];
    c.spring_ = w.list.spring[k];
    c.rollingSpring_ = w.list.rollSpring.empty() ? Vec3D{} : w.list.rollSpring[k];
    return c;
}

std::vector<Interaction> InteractionHandler::getInteractions() const {
    std::vector<Interaction> out;
    for (const PairRecord& r : owner_->getPairRecords()) out.push_back(owner_->makePairInteraction(r));
    for (const BaseWall* w : owner_->wallHandler)
        for (const Interaction& c : w->getInteractions()) out.push_back(c);
    return out;
}

unsigned InteractionHandler::getNumberOfObjects() const {
    unsigned n = static_cast<unsigned>(owner_->getPairRecords().size());
    for (const BaseWall* w : owner_->wallHandler) n += w->getNumberOfContacts();
    return n;
}

double DPMBase::getElasticEnergy() const {
    auto params = [&](unsigned a, unsigned b) { return speciesHandler.getMixedObject(a, b)->getContactParameters(); };
    // the pairs from the arrays, without an Interaction each (makePairInteraction's overlap, the same operations):
    // the .ene lines and the energy checks evaluate every contact
    const auto& P = particleHandler;
    const unsigned ns = static_cast<unsigned>(speciesHandler.getNumberOfObjects());
    std::vector<ContactParameters> table(static_cast<std::size_t>(ns) * ns);
    for (unsigned a = 0; a < ns; ++a)
        for (unsigned b = 0; b < ns; ++b) table[a * ns + b] = params(a, b);
    // each pair's energy in blocks on the threads, then summed in record order: the same bits for any number of
    // threads
    const std::vector<PairRecord>& records = getPairRecords();
    std::vector<double>& energy = energyScratch_;
    energy.resize(records.size());
    auto pairs = [&](int, std::size_t from, std::size_t to) {
        for (std::size_t q = from; q < to; ++q) {
            const PairRecord& r = records[q];
            const std::uint32_t a = P.slotOfId[r.idP], b = P.slotOfId[r.idI];
            const double overlap = P.r[a] + P.r[b] - (P.x[a] - P.x[b]).getLength();
            const ContactParameters& p = table[P.species[a] * ns + P.species[b]];
            energy[q] = contactElasticEnergy(p, overlap, r.spring) + 0.5 * p.kr * pairRollingSpring(r).getLengthSquared();
        }
    };
    inEqualBlocks(records.size(), records.size() >= 1024 ? std::max(1, threads_) : 1, pairs);
    double e = 0;
    for (const double x : energy) e += x;
    for (const BaseWall* w : wallHandler)
        for (const Interaction& c : w->getInteractions()) {
            const ContactParameters p = params(c.getP()->getSpeciesIndex(), w->getSpeciesIndex());
            e += contactElasticEnergy(p, c.getOverlap(), c.getTangentialOverlap()) +
                 0.5 * p.kr * c.getRollingSpring().getLengthSquared();
        }
    return e;
}

// ------------------------------------------------------------------------------------------------------------------
// output files (MercuryDPM layouts; see docs/file-formats.md)

void DPMBase::writeOutputFiles() {
    if (dataFile.isDue(step_)) writeDataFrame();
    if (fStatFile.isDue(step_)) writeFstatFrame();
    if (eneFile.isDue(step_)) writeEneLine();
    if (vtkEvery_ > 0 && step_ % vtkEvery_ == 0) writeVtkFrame();
    if (restartFile.isDue(step_)) writeRestartFile();
}

void DPMBase::writeVtkFrame() {
    if (lastVtkStep_ == step_) return; // this step's frame is written
    if (!vtk_) {
        vtk_ = std::make_unique<VtkWriter>();
        vtk_->setBaseName(name_);
    }
    vtk_->write(*this, vtkCounter_++);
    lastVtkStep_ = step_;
}

void DPMBase::writeDataFrame() {
    // xballs format 14: "N time xmin ymin zmin xmax ymax zmax", then x y z vx vy vz r alpha beta gamma wx wy wz info
    const auto& P = particleHandler;
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "{} {:.10g} {} {} {} {} {} {}\n", P.getNumberOfObjects(), time_, min_.X,
                   min_.Y, min_.Z, max_.X, max_.Y, max_.Z);
    for (const SphericalParticle* p : P) {
        const std::size_t k = P.slotOfId[p->getId()];
        fmt::format_to(std::back_inserter(b), "{} {} {} {:.10g} {:.10g} {:.10g} {} 0 0 0 {:.10g} {:.10g} {:.10g} {}\n",
                       exact(P.x[k].X), exact(P.x[k].Y), exact(P.x[k].Z), P.v[k].X, P.v[k].Y, P.v[k].Z, exact(P.r[k]),
                       P.w[k].X, P.w[k].Y, P.w[k].Z, getInfo(*p));
    }
    dataFile.write(b.data(), b.size());
    dataFile.endFrame(step_);
}

void DPMBase::writeFstatFrame() {
    // three comment lines, then "time i j cx cy cz delta deltat fn ft nx ny nz tx ty tz" per contact; walls as
    // j = -1 - wallIndex with the wall's own normal (from the grain into the wall); pairs once from each side.
    const auto& P = particleHandler;
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "# {:.10g} 1\n# {} {} {} {} {} {}\n# {} {} 0 0 0 0\n", time_, min_.X, min_.Y,
                   min_.Z, max_.X, max_.Y, max_.Z, P.getSmallestRadius(), P.getLargestRadius());
    fStatFile.write(b.data(), b.size());
    // each line: "{:.10g} {} {} " and 13 x "{:.10g}", written by formatG10 (the same characters as fmt, faster)
    char timeText[32];
    const std::size_t timeLength = static_cast<std::size_t>(formatG10(timeText, time_) - timeText);
    auto line = [&](fmt::memory_buffer& s, unsigned i, int j, const Vec3D& c, double overlap, double dt, double fn,
                    const Vec3D& ft, const Vec3D& n) {
        const double ftl = ft.getLength();
        const Vec3D t = ftl > 0 ? ft / ftl : Vec3D{};
        char b[512]; // 2 integers and 14 numbers of at most 24 characters
        char* p = b;
        std::memcpy(p, timeText, timeLength);
        p += timeLength;
        *p++ = ' ';
        p = std::to_chars(p, p + 16, i).ptr;
        *p++ = ' ';
        p = std::to_chars(p, p + 16, j).ptr;
        for (double x : {c.X, c.Y, c.Z, overlap, dt, fn, ftl, n.X, n.Y, n.Z, t.X, t.Y, t.Z}) {
            *p++ = ' ';
            p = formatG10(p, x);
        }
        *p++ = '\n';
        s.append(b, p);
    };
    // the contacts in file order: the pairs' records, then each wall's contacts; formatted in blocks on the threads
    // and written in block order, the same text for any number of threads
    static const std::vector<PairRecord> none;
    const std::vector<PairRecord>& pairs = fstatWallsOnly_ ? none : getPairRecords();
    std::vector<Interaction>& walls = fstatWallContacts_;
    walls.clear();
    for (const BaseWall* w : wallHandler)
        for (const Interaction& c : w->getInteractions()) walls.push_back(c);
    auto format = [&](int t, std::size_t from, std::size_t to) {
        fmt::memory_buffer& s = fstatText_[t];
        s.clear();
        for (std::size_t u = from; u < to; ++u) {
            if (u < pairs.size()) {
                const PairRecord& r = pairs[u];
                const Interaction c = makePairInteraction(r);
                const double dt = r.spring.getLength();
                if (!c.getP()->isFixed())
                    line(s, r.idP, static_cast<int>(r.idI), c.getContactPoint(), c.getOverlap(), dt, r.fn, r.ft,
                         c.getNormal());
                if (!static_cast<const SphericalParticle*>(c.getI())->isFixed())
                    line(s, r.idI, static_cast<int>(r.idP), c.getContactPoint(), c.getOverlap(), dt, r.fn, -r.ft,
                         -c.getNormal());
            } else {
                const Interaction& c = walls[u - pairs.size()];
                line(s, c.getP()->getId(), -1 - c.getWallIndex(), c.getContactPoint(), c.getOverlap(),
                     c.getTangentialOverlap().getLength(), c.getNormalForce(), c.getTangentialForce(), -c.getNormal());
            }
        }
    };
    const std::size_t units = pairs.size() + walls.size();
    const int T = units >= 512 ? std::max(1, threads_) : 1;
    while (static_cast<int>(fstatText_.size()) < T) fstatText_.emplace_back();
    inEqualBlocks(units, T, format);
    for (int t = 0; t < T; ++t) fStatFile.write(fstatText_[t].data(), fstatText_[t].size());
    fStatFile.endFrame(step_);
}

void DPMBase::writeEneHeader(std::string& out) const {
    out += fmt::format("{:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16}", "time",
                       "gravitEnergy", "traKineticEnergy", "rotKineticEnergy", "elasticEnergy", "centerOfMassX",
                       "centerOfMassY", "centerOfMassZ", "dissipatedNormal", "dissipatedTangential",
                       "dissipatedSliding");
}

void DPMBase::writeEneTimeStep(std::string& out) const {
    const double m = particleHandler.getMass();
    const Vec3D com = m > 0 ? particleHandler.getMassTimesPosition() / m : Vec3D{};
    out += fmt::format("{:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} "
                       "{:>16.10g} {:>16.10g} {:>16.10g}",
                       time_, getGravitationalEnergy(), getKineticEnergy(), getRotationalEnergy(), getElasticEnergy(),
                       com.X, com.Y, com.Z, dissipation_.normal, dissipation_.tangential, dissipation_.sliding);
}

void DPMBase::writeEneLine() {
    std::string s;
    if (!eneHeaderWritten_) {
        eneHeaderWritten_ = true;
        writeEneHeader(s);
        s += '\n';
    }
    writeEneTimeStep(s);
    s += '\n';
    eneFile.write(s);
    eneFile.endFrame(step_);
}

// ------------------------------------------------------------------------------------------------------------------
// restart: the complete state as keyword-value text (MercuryDPM's layout, exact decimal doubles), ended by a line
// "end <checksum>" so that a truncated or damaged file is refused.

namespace {
std::uint64_t fnv1a(std::string_view s) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
    return h;
}
std::string fileLine(const char* name, const File& f) {
    return fmt::format("{} fileType {} saveCount {} counter {} lastSavedTimeStep {} bytes {}\n", name,
                       toString(f.getFileType()), f.getSaveCount(), f.getCounter(), f.getLastSavedTimeStep(),
                       f.getCheckpointBytes());
}
void readFileLine(const KeyValueLine& l, File& f) {
    f.setFileType(fileTypeFromString(l.after("fileType")));
    f.setSaveCount(static_cast<unsigned>(l.getInt("saveCount")));
    f.setCounter(static_cast<unsigned>(l.getInt("counter")));
    f.setLastSavedTimeStep(static_cast<std::uint64_t>(l.getInt("lastSavedTimeStep")));
    f.setCheckpointBytes(static_cast<std::uint64_t>(l.getInt("bytes")));
}
} // namespace

std::string DPMBase::makeRestartText() const {
    const auto& P = particleHandler;
    std::string s = fmt::format("dpm-impact-restart 1 name {}\n", name_);
    s += fileLine("dataFile", dataFile);
    s += fileLine("fStatFile", fStatFile);
    s += fileLine("eneFile", eneFile);
    s += fileLine("restartFile", restartFile);
    s += fmt::format("xMin {} xMax {} yMin {} yMax {} zMin {} zMax {}\n", exact(min_.X), exact(max_.X), exact(min_.Y),
                     exact(max_.Y), exact(min_.Z), exact(max_.Z));
    s += fmt::format("timeStep {} time {} ntimeSteps {} timeMax {} integrator {}\n", exact(dt_), exact(time_), step_,
                     exact(timeMax_), toString(integrator_));
    const auto& rs = random.getState();
    s += fmt::format("gravity {} random {} {} {} {} forceQuantum {} torqueQuantum {} wallTorqueQuantum {} dissipatedNormal {} "
                     "dissipatedTangential {} dissipatedSliding {} skin {}\n",
                     exact(gravity_), rs[0], rs[1], rs[2], rs[3], exact(qF_), exact(qT_), exact(qTW_), exact(dissipation_.normal),
                     exact(dissipation_.tangential), exact(dissipation_.sliding), exact(neighbours_.getSkin()));
    s += speciesHandler.write();
    s += fmt::format("Walls {}\n", wallHandler.getNumberOfObjects());
    for (const BaseWall* w : wallHandler) s += w->write() + '\n';
    s += fmt::format("Particles {}\n", P.getNumberOfObjects());
    for (const SphericalParticle* p : P) {
        const std::size_t k = P.slotOfId[p->getId()];
        s += fmt::format("BaseParticle id {} indSpecies {} position {} velocity {} angularVelocity {} force {} torque {} "
                         "radius {} mass {} invInertia {} fixed {}\n",
                         P.id[k], P.species[k], exact(P.x[k]), exact(P.v[k]), exact(P.w[k]), exact(P.f[k]),
                         exact(P.t[k]), exact(P.r[k]), exact(P.m[k]), exact(P.invI[k]), int(P.fixed[k]));
    }
    const auto& recs = getPairRecords();
    std::size_t nWall = 0;
    for (const BaseWall* w : wallHandler) nWall += w->getInteractions().size();
    s += fmt::format("Interactions {}\n", recs.size() + nWall);
    for (const PairRecord& r : recs)
        s += fmt::format("LinearViscoelasticSlidingFrictionInteraction particleIds {} {} slidingSpring {} normalForce {} "
                         "tangentialForce {}{}\n",
                         r.idP, r.idI, exact(r.spring), exact(r.fn), exact(r.ft),
                         rollingEnabled_ ? " rollingSpring " + exact(pairRollingSpring(r)) : std::string());
    for (const BaseWall* w : wallHandler)
        for (const Interaction& c : w->getInteractions())
            s += fmt::format("LinearViscoelasticSlidingFrictionInteraction particleWallIds {} {} slidingSpring {} "
                             "normalForce {} tangentialForce {}{}\n",
                             c.getP()->getId(), w->getIndex(), exact(c.getTangentialOverlap()), exact(c.getNormalForce()),
                             exact(c.getTangentialForce()),
                             rollingEnabled_ ? " rollingSpring " + exact(c.getRollingSpring()) : std::string());
    s += "UserData " + writeUserRestartData() + '\n';
    s += fmt::format("end {:016x}\n", fnv1a(s));
    return s;
}

void DPMBase::writeRestartFile() {
    for (File* f : streams(*this)) f->flushForCheckpoint();
    for (File* f : getUserStreams()) f->flushForCheckpoint();
    const std::string text = makeRestartText();
    const std::string path = restartFile.finalName();
    writeFileAtomically(path, text);
    restartFile.endFrame(step_);
}

void DPMBase::readRestartFile(const std::string& path) {
    // one read into one buffer, checked and parsed in place (a 15 MB restart was copied four times before)
    std::string text;
    {
        std::ifstream in(path, std::ios::binary | std::ios::ate);
        if (!in) fail("cannot open restart file '{}': {}", path, std::strerror(errno));
        // (a directory opens too, and reports a size of up to 2^63 bytes)
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) fail("cannot read restart file '{}': not a regular file", path);
        const std::streamoff size = in.tellg();
        if (size < 0) fail("cannot read restart file '{}': its size is unknown", path);
        text.resize(static_cast<std::size_t>(size));
        in.seekg(0);
        if (!in.read(text.data(), size)) fail("cannot read restart file '{}': {}", path, std::strerror(errno));
    }
    // the last line must be "end <checksum of everything before it>"
    const std::size_t endPos = text.rfind("\nend ");
    if (text.empty() || endPos == std::string::npos || text.back() != '\n')
        fail("restart file '{}' is truncated or not a restart file of this code (no final 'end' line)", path);
    const std::string_view body(text.data(), endPos + 1);
    const std::string_view sum(text.data() + endPos + 5, text.size() - endPos - 6);
    if (sum != fmt::format("{:016x}", fnv1a(body)))
        fail("restart file '{}' is corrupt: its checksum {} does not match its content ({:016x})", path, sum,
             fnv1a(body));
    text.resize(endPos + 1); // the body, without a copy
    std::istringstream is(std::move(text));
    parseRestart(is, path);
}

void DPMBase::parseRestart(std::istream& is, const std::string& path) {
    auto next = [&](const char* what) {
        std::string line;
        if (!std::getline(is, line)) fail("restart file '{}': missing {}", path, what);
        return KeyValueLine(tokenize(line), "restart file '" + path + "'");
    };
    auto head = next("header");
    if (head.tokens().empty() || head.tokens()[0] != "dpm-impact-restart")
        fail("restart file '{}' is not a restart file of this code (first word '{}')", path,
             head.tokens().empty() ? "" : head.tokens()[0]);
    const std::string name = head.after("name");
    readFileLine(next("dataFile line"), dataFile);
    readFileLine(next("fStatFile line"), fStatFile);
    readFileLine(next("eneFile line"), eneFile);
    readFileLine(next("restartFile line"), restartFile);
    setName(name);
    auto dom = next("domain line");
    min_ = {dom.getDouble("xMin"), dom.getDouble("yMin"), dom.getDouble("zMin")};
    max_ = {dom.getDouble("xMax"), dom.getDouble("yMax"), dom.getDouble("zMax")};
    auto tl = next("time line");
    dt_ = tl.getDouble("timeStep");
    time_ = tl.getDouble("time");
    step_ = static_cast<std::uint64_t>(tl.getInt("ntimeSteps"));
    timeMax_ = tl.getDouble("timeMax");
    if (tl.has("integrator")) integrator_ = integratorFromString(tl.after("integrator"));
    auto gl = next("gravity line");
    gravity_ = gl.getVec3D("gravity");
    std::array<std::uint64_t, 4> st{};
    for (int i = 0; i < 4; ++i) st[i] = parseUnsigned(gl.after("random", i), "random");
    random.setState(st);
    qF_ = gl.getDouble("forceQuantum");
    qT_ = gl.getDouble("torqueQuantum");
    qTW_ = gl.getDouble("wallTorqueQuantum");
    quantaFromRestart_ = true;
    dissipation_.normal = gl.getDouble("dissipatedNormal");
    dissipation_.tangential = gl.getDouble("dissipatedTangential");
    dissipation_.sliding = gl.getDouble("dissipatedSliding");
    neighbours_.setSkin(gl.getDouble("skin"));

    std::string line;
    if (!std::getline(is, line)) fail("restart file '{}': missing species section", path);
    speciesHandler.read(is, line);

    auto wl = next("Walls line");
    wallHandler.clear();
    const auto nw = parseInt(wl.after("Walls"), "Walls");
    for (long long i = 0; i < nw; ++i) {
        auto l = next("wall line");
        auto w = WallHandler::create(l.tokens().at(0));
        w->read(l);
        wallHandler.add(std::move(w));
    }
    auto pl = next("Particles line");
    particleHandler.clear();
    const auto np = parseInt(pl.after("Particles"), "Particles");
    for (long long i = 0; i < np; ++i) {
        auto l = next("particle line");
        if (l.getInt("id") != i) fail("restart file '{}': particle {} is listed as id {}", path, i, l.getInt("id"));
        const auto sp = l.getInt("indSpecies");
        if (sp < 0 || sp >= speciesHandler.getNumberOfObjects())
            fail("restart file '{}': particle {} has species {} of {}", path, i, sp, speciesHandler.getNumberOfObjects());
        SphericalParticle p;
        p.setSpecies(speciesHandler.getObject(static_cast<unsigned>(sp)));
        p.setRadius(l.getDouble("radius"));
        p.setMass(l.getDouble("mass"));
        p.setPosition(l.getVec3D("position"));
        p.setVelocity(l.getVec3D("velocity"));
        p.setAngularVelocity(l.getVec3D("angularVelocity"));
        const bool fixed = l.getInt("fixed") != 0;
        if (fixed) p.fixParticle();
        else if (l.getDouble("invInertia") == 0) p.setInfiniteInertia();
        SphericalParticle* q = particleHandler.copyAndAddObject(p);
        const std::size_t k = particleHandler.slotOfId[q->getId()];
        particleHandler.f[k] = l.getVec3D("force");
        particleHandler.t[k] = l.getVec3D("torque");
    }
    particlesFromRestart_ = particleHandler.getNumberOfObjects();
    auto il = next("Interactions line");
    const auto ni = parseInt(il.after("Interactions"), "Interactions");
    records_.clear();
    for (long long i = 0; i < ni; ++i) {
        auto l = next("interaction line");
        const Vec3D spring = l.getVec3D("slidingSpring");
        const double fn = l.getDouble("normalForce");
        const Vec3D ft = l.getVec3D("tangentialForce");
        const Vec3D rolling = l.has("rollingSpring") ? l.getVec3D("rollingSpring") : Vec3D{};
        if (l.has("particleIds")) {
            const auto a = parseInt(l.after("particleIds", 0), "particleIds");
            const auto b = parseInt(l.after("particleIds", 1), "particleIds");
            if (a < 0 || b < 0 || a >= np || b >= np) fail("restart file '{}': interaction with unknown particle", path);
            neighbours_.addPendingPair(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), spring, rolling);
            records_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), fn, ft, spring, rolling});
        } else {
            const auto a = parseInt(l.after("particleWallIds", 0), "particleWallIds");
            const auto w = parseInt(l.after("particleWallIds", 1), "particleWallIds");
            if (a < 0 || w < 0 || a >= np || w >= nw) fail("restart file '{}': wall interaction out of range", path);
            neighbours_.addPendingWall(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(w), spring, fn, ft,
                                       rolling);
        }
    }
    if (!std::getline(is, line) || line.rfind("UserData", 0) != 0) fail("restart file '{}': missing UserData", path);
    readUserRestartData(line.size() > 9 ? line.substr(9) : std::string());
    recordsStep_ = step_;
    stateStep_ = step_;
    restarted_ = true;
}

} // namespace dpm
