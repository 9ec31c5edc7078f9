// SPDX-License-Identifier: MIT
#include "core/engine/ForcePass.h"

#include "core/contact/ContactLaw.h"
#include "core/contact/RollingResistance.h"
#include "core/engine/FixedPoint.h"
#include "core/engine/InstructionSet.h"
#include "core/engine/ThreadIndex.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>
#include <type_traits>

namespace dpm {

/// One thread's fixed-point contributions to particles outside its own block of rows (a partner beyond its last row,
/// a large particle), when threads share the force pass: the thread that owns the particle adds them after the
/// thread is done. The entries are compact, in order of first use (the owner reads their published copy in one
/// sweep); the entry array is sized once, so adding to it never allocates and the pointers into it stay valid.
struct ForceSpill {
    struct Entry {
        FixedVec f, t;
        std::uint32_t j;
    };
    std::vector<Entry> entries; ///< written by their thread only (scattered, as its pairs find them)
    /// The entries as the owners read them: `entries` copied in one sequential burst when the thread's pairs are
    /// done (publish). Lines that another core read in the last pass must be taken back from it before they are
    /// written again, a round trip between the cores of some 300-400 ns; scattered among the pairs, those writes
    /// stall the thread's rows next to the cut; the burst overlaps them.
    std::vector<Entry> published;
    std::vector<std::uint32_t> at; ///< per particle: 1 + its entry, or 0
    void resize(std::size_t n) {
        at.assign(n, 0);
        entries.clear();
        entries.reserve(n);
        published.clear();
        published.reserve(n);
    }
    void publish() { published.assign(entries.begin(), entries.end()); } // within the capacity: no allocation
    /// Particle j's entry, made at its first use in a pass.
    Entry& use(std::uint32_t j) {
        if (at[j] == 0) {
            entries.push_back({{0, 0, 0}, {0, 0, 0}, j});
            at[j] = static_cast<std::uint32_t>(entries.size());
        }
        return entries[at[j] - 1];
    }
    /// Forgets the last pass's entries (by the thread that made them, before its next pass).
    void clear() {
        for (const Entry& e : entries) at[e.j] = 0;
        entries.clear();
    }
};

/// A wall's load from one thread's contacts, in fixed point.
struct WallLoad {
    FixedVec force{0, 0, 0}, torque{0, 0, 0};
    std::int64_t normal = 0, compressive = 0;
    unsigned contacts = 0;
    /// Adds another thread's load (an overflow flagged in beyond).
    void add(const WallLoad& o, std::int64_t& beyond) {
        addChecked(force, o.force, beyond);
        addChecked(torque, o.torque, beyond);
        addChecked(normal, o.normal, beyond);
        addChecked(compressive, o.compressive, beyond);
        contacts += o.contacts;
    }
};

std::string RangeRecord::what() const {
    if (!*quantity) return "a fixed-point sum of its particles' forces or torques beyond the 64-bit range";
    return fmt::format("a {} of {:.3g} {}, beyond the fixed-point range of one contact's ({:.3g} {}, 2^56 quanta)",
                       quantity, value, unit, range, unit);
}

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
            auto& e = spill->use(j);
            f = &e.f, t = &e.t;
        }
    }
};

/// The largest overlap of a force pass relative to the smaller radius of the pair, and who has it; and the first
/// contact found beyond the fixed-point range.
struct OverlapTally {
    double ratio = 0;
    std::uint32_t idP = 0, idI = 0;
    int wall = -1;
    RangeRecord range;
    void see(double r, std::uint32_t p, std::uint32_t i, int w) {
        if (r > ratio) ratio = r, idP = p, idI = i, wall = w;
    }
    /// A contact can be the largest only if its overlap exceeds screen() x its radius: a multiplication screens the
    /// contacts, and only those past it are divided (the screen is looser than any rounding of overlap / r)
    double screen() const { return ratio * 0.999; }
};

/// A quantity of a batch in fixed point: its name and unit, 1 / its quantum, its components' arrays (unused ones null).
struct Quantity {
    const char* name;
    const char* unit;
    double inv;
    std::array<const double*, 6> lanes;
};

/// The contact of a batch [0, nt) that set its `beyond` flag or made a sum overflow (the slow path, once a batch has
/// done so): the first, in list order, with a contribution beyond the range (fixedOf's own test), its quantity and
/// magnitude into r; else, a sum having overflowed, the one with the largest force (qs[0]), r's quantity left empty.
template <std::size_t N>
int blamedLane(const std::array<Quantity, N>& qs, int nt, RangeRecord& r) {
    for (int c = 0; c < nt; ++c)
        for (const Quantity& q : qs)
            for (const double* x : q.lanes) {
                std::int64_t beyond = 0;
                if (x) fixedOf(x[c] * q.inv, beyond);
                if (beyond) {
                    r.quantity = q.name, r.unit = q.unit, r.value = std::abs(x[c]), r.range = fixedRange / q.inv;
                    return c;
                }
            }
    int worst = 0;
    double largest = -1;
    for (int c = 0; c < nt; ++c)
        for (const double* x : qs[0].lanes)
            if (x && std::abs(x[c]) > largest) largest = std::abs(x[c]), worst = c;
    r.unit = qs[0].unit, r.value = largest, r.range = fixedRange / qs[0].inv;
    return worst;
}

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
/// another thread (Kernel::target). Checked: the particles' sums are checked for overflow (else bounded, FixedPoint.h).
template <bool Record, bool OneSpecies, bool CheckI, bool CheckJ, bool Checked>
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
    std::int64_t beyond = b.beyond;
    addChecked(dOut.normal, b.sumEN, beyond), addChecked(dOut.tangential, b.sumET, beyond);
    addChecked(dOut.sliding, b.sumES, beyond);
    OverlapTally o = oOut;
    for (int c = 0; c < nt; ++c) {
        const std::uint32_t a = is[c], j = js[c];
        *sp[c] = Vec3D(b.sx[c], b.sy[c], b.sz[c]);
        FixedVec *fa, *ta, *fj, *tj;
        k.target<CheckI>(a, fa, ta);
        k.target<CheckJ>(j, fj, tj);
        addSum<Checked>((*fa)[0], b.Fx[c], beyond), addSum<Checked>((*fa)[1], b.Fy[c], beyond);
        addSum<Checked>((*fa)[2], b.Fz[c], beyond);
        subSum<Checked>((*fj)[0], b.Fx[c], beyond), subSum<Checked>((*fj)[1], b.Fy[c], beyond);
        subSum<Checked>((*fj)[2], b.Fz[c], beyond);
        addSum<Checked>((*ta)[0], b.tix[c], beyond), addSum<Checked>((*ta)[1], b.tiy[c], beyond);
        addSum<Checked>((*ta)[2], b.tiz[c], beyond);
        addSum<Checked>((*tj)[0], b.tjx[c], beyond), addSum<Checked>((*tj)[1], b.tjy[c], beyond);
        addSum<Checked>((*tj)[2], b.tjz[c], beyond);
        // the overlap relative to the smaller radius, for the pairs the law flagged as possibly the largest
        if (b.deeper[c] != 0) o.see(b.overlap[c] / std::min(b.ri[c], b.rj[c]), k.id[a], k.id[j], -1);
        if constexpr (Record)
            rec->push_back({k.id[a], k.id[j], b.fn[c], Vec3D(b.ftx[c], b.fty[c], b.ftz[c]), *sp[c]});
    }
    if (beyond != 0) [[unlikely]] {
        dOut.beyond = 1;
        if (!o.range.found) {
            RangeRecord& r = o.range;
            const int c = blamedLane(std::array<Quantity, 3>{{
                                         {"force", "N", k.invqF, {b.Fdx, b.Fdy, b.Fdz}},
                                         {"torque", "N m", k.invqT, {b.tidx, b.tidy, b.tidz, b.tjdx, b.tjdy, b.tjdz}},
                                         {"dissipated energy", "J", k.invqT, {b.eN, b.eTS}},
                                     }},
                                     nt, r);
            r.found = true, r.overlap = b.overlap[c];
            r.contact = {b.overlap[c] / std::min(b.ri[c], b.rj[c]), k.id[is[c]], k.id[js[c]], -1};
        }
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
/// threads share the pass (a partner may be another thread's). Checked: as runBatch's.
template <bool Record, bool Shared, bool Checked>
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
        runBatch<Record, true, false, Shared, Checked>(k, b, nt, is, js, sp, d, o, rec);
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
        if (nt == B) runBatch<Record, false, true, true, true>(k, b, nt, is, js, sp, d, o, rec), nt = 0;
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
    runBatch<Record, false, true, true, true>(k, b, nt, is, js, sp, d, o, rec);
}
/// The contacts of one wall with its candidates [qb, qe) (its list, this thread's particles), batch by batch of
/// touching ones (WallBatch): the overlaps, the touching candidates' data gathered (a separated one's history ends),
/// the contact law (a branch-free loop per instruction set, with the scalar contact's operations lane by lane: the
/// same bits), then springs, recorded forces and fixed-point sums written back in list order. The wall's force,
/// torque and normal forces go to a, the dissipated energies to d.
template <class Accumulator>
void wallContacts(const Kernel& k, WallLawFunction law, const BaseWall& w, NeighbourList::WallContactList& l, int wi,
                  std::size_t qb, std::size_t qe,
                  Accumulator& a, FixedTally& d, OverlapTally& o, double invqTW) {
    constexpr int B = WallBatch::B;
    WallBatch b;
    const Plane pl = w.getPlane();
    b.nx = pl.normal.X, b.ny = pl.normal.Y, b.nz = pl.normal.Z;
    b.qx = pl.point.X, b.qy = pl.point.Y, b.qz = pl.point.Z;
    b.ux = pl.velocity.X, b.uy = pl.velocity.Y, b.uz = pl.velocity.Z;
    const WallLawConstants K{k.dt, k.invqF, k.invqT, invqTW, k.perMass};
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
        // write back, in list order, the sums checked for overflow (as the pairs')
        std::int64_t beyond = b.beyond;
        a.contacts += static_cast<unsigned>(nt);
        for (int e = 0; e < 3; ++e) subChecked(a.force[e], b.sumF[e], beyond), subChecked(a.torque[e], b.sumT[e], beyond);
        addChecked(a.normal, b.sumN, beyond), addChecked(a.compressive, b.sumC, beyond);
        addChecked(d.normal, b.sumEN, beyond), addChecked(d.tangential, b.sumET, beyond);
        addChecked(d.sliding, b.sumES, beyond);
        for (int c = 0; c < nt; ++c) {
            const std::uint32_t qc = qs[c], j = l.slot[qc];
            l.spring[qc] = Vec3D(b.sx[c], b.sy[c], b.sz[c]);
            l.fn[qc] = b.fn[c];
            l.ft[qc] = Vec3D(b.ftx[c], b.fty[c], b.ftz[c]);
            FixedVec &f = k.fAcc[j], &t = k.tAcc[j];
            addChecked(f[0], b.Fx[c], beyond), addChecked(f[1], b.Fy[c], beyond), addChecked(f[2], b.Fz[c], beyond);
            addChecked(t[0], b.tx[c], beyond), addChecked(t[1], b.ty[c], beyond), addChecked(t[2], b.tz[c], beyond);
            if (b.overlap[c] > o.screen() * b.r[c])
                o.see(b.overlap[c] / b.r[c], k.id[j], static_cast<std::uint32_t>(wi), wi);
        }
        if (beyond != 0) [[unlikely]] {
            d.beyond = 1;
            if (!o.range.found) {
                RangeRecord& r = o.range;
                const int c = blamedLane(std::array<Quantity, 4>{{
                                             {"force", "N", k.invqF, {b.Fdx, b.Fdy, b.Fdz, b.fn, b.fc}},
                                             {"torque", "N m", k.invqT, {b.tdx, b.tdy, b.tdz}},
                                             {"wall torque", "N m", invqTW, {b.Tdx, b.Tdy, b.Tdz}},
                                             {"dissipated energy", "J", k.invqT, {b.eN, b.eTS}},
                                         }},
                                         nt, r);
                r.found = true, r.overlap = b.overlap[c];
                r.contact = {b.overlap[c] / b.r[c], k.id[l.slot[qs[c]]], static_cast<std::uint32_t>(wi), wi};
            }
        }
    }
}
} // namespace

ForcePass::ForcePass() = default;
ForcePass::~ForcePass() = default;

ForcePassOutput ForcePass::run(const ForcePassInput& in, Threads& threads, bool record,
                               std::vector<PairRecord>& records) {
    using clock = std::chrono::steady_clock;
    const int T = std::max(1, threads.active());
    prepare(in, T, record);
    threads.particleShares.update(T, false);
    if (record) records.clear();
    cutRows(in.neighbours, T, record);
    law_ = pairLaw(); // may throw (DPM_SIMD): not inside the threaded region
    boundGrainSums(in);
    wallLaw_ = wallLaw();
    if (T > 1 && passDoneThreads_ != T) passDone_ = std::make_unique<PassSignal[]>(T), passDoneThreads_ = T;
    ++pass_;
    ForcePassOutput out;
    const auto passFrom = clock::now();
#pragma omp parallel num_threads(T) if (T > 1)
    threadPass(in, threadIndex(), T, record, records, out);
    if (T > 1) threads.timePass(pairShares_, std::chrono::duration<double>(clock::now() - passFrom).count());
    // a recording pass split its rows equally, not by the shares: its times are not a measurement of them (the
    // particle passes always follow their shares)
    if (record) std::fill(pairShares_.busy.begin(), pairShares_.busy.end(), 0.0);
    else pairShares_.update(T, true);
    threads.particleShares.update(T, true); // the integration passes' times
    finish(in, T, record, records, out);
    return out;
}

void ForcePass::prepare(const ForcePassInput& in, int T, bool record) {
    const std::size_t n = in.particles.getNumberOfObjects();
    if (threadRecords_.size() != static_cast<std::size_t>(T) || (T > 1 && spill_[0].at.size() != n)) {
        spill_.assign(T - 1, {}); // the last thread owns all the particles its pairs touch
        for (auto& s : spill_) s.resize(n);
        rollingT_.clear();
        threadRecords_.assign(T, {});
        bigRecords_.assign(T, {});
        bigRecordPlaces_.assign(T, {});
    }
    if (T > 1 && in.rolling && rollingT_.size() != n) rollingT_.assign(n, FixedVec{0, 0, 0});
    threadDiss_.assign(T, FixedTally{});
    pairShares_.update(T, false);
    threadOverlap_.assign(T, OverlapRecord{});
    threadRange_.assign(T, RangeRecord{});
    wallAcc_.assign(static_cast<std::size_t>(T) * in.walls.size(), WallLoad{});
}

void ForcePass::boundGrainSums(const ForcePassInput& in) {
    const NeighbourList& L = in.neighbours;
    if (L.getNumberOfBuilds() != degreeBuilds_[0] || L.getNumberOfLargeParticleBuilds() != degreeBuilds_[1] ||
        degree_.size() != L.nSmall) {
        // each grain's listed contacts: its half-list pairs and its large-particle pairs (at most one per listed
        // particle); counted again only when a list has changed
        degree_.assign(L.nSmall, 0);
        const std::uint32_t entries = L.rowStart.empty() ? 0 : L.rowStart[L.nSmall];
        for (std::uint32_t q = 0; q < entries; ++q) ++degree_[L.owner[q]], ++degree_[L.partner[q]];
        for (const auto& p : L.bigPairs)
            if (p.j < L.nSmall) ++degree_[p.j];
        maxDegree_ = degree_.empty() ? 0 : *std::max_element(degree_.begin(), degree_.end());
        degreeBuilds_ = {L.getNumberOfBuilds(), L.getNumberOfLargeParticleBuilds()};
    }
    grainSumsBounded_ = maxDegree_ + in.walls.size() <= 64; // FixedPoint.h: at most 128 contributions to a sum
}

void ForcePass::cutRows(const NeighbourList& L, int T, bool record) {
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

void ForcePass::threadPass(const ForcePassInput& in, int t, int T, bool record, std::vector<PairRecord>& records,
                           ForcePassOutput& out) {
    using clock = std::chrono::steady_clock;
    auto& P = in.particles;
    auto& L = in.neighbours;
    const auto busyFrom = clock::now();
    ForceSpill* spill = t < T - 1 ? &spill_[t] : nullptr;
    if (spill) spill->clear(); // its entries were added to their particles in the last pass
    // a half list of grains of one species (the study's) gives batches of one parameter set, without a look-up
    const std::uint32_t grainPair = L.grainSpecies != ~0u ? L.grainSpecies * in.nSpecies + L.grainSpecies : ~0u;
    const std::size_t n = P.getNumberOfObjects();
    Kernel k{P.x.data(), P.v.data(), P.w.data(), P.r.data(), P.invM.data(), P.species.data(), P.id.data(),
             P.fAcc.data(), P.tAcc.data(), t == T - 1 ? static_cast<std::uint32_t>(n) : rowCut_[t + 1],
             spill, in.table.data(), in.nSpecies, in.perMassDamping, grainPair, in.dt, in.q.invForce,
             in.q.invTorque, law_};
    FixedTally d; // thread-local: one shared cache line would bounce between the threads at every contact
    OverlapTally o;
    std::vector<PairRecord>* rec = record ? (t == 0 ? &records : &threadRecords_[t]) : nullptr;
    if (rec && t > 0) rec->clear();
    // the large-particle pairs' records apart, with their places in the grouped order (merged after the pass)
    std::vector<PairRecord>* bigRec = record ? &bigRecords_[t] : nullptr;
    std::vector<std::uint32_t>* bigPlaces = record ? &bigRecordPlaces_[t] : nullptr;
    if (record) bigRec->clear(), bigPlaces->clear();
    // the rows [rowCut_[t], uncheckedTo) reach no grain beyond the thread's own (reachBefore is a running maximum:
    // one past the largest partner of all the rows before; the last thread owns every grain)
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
        // them when one thread does the whole pass: the check costs 2.5 % of the rows' time, and only the rows next
        // to the next thread's need it)
        auto rows = [&](auto shared, std::uint32_t from, std::uint32_t to) {
            constexpr bool S = decltype(shared)::value;
            if (grainSumsBounded_) grainRows<R, S, false>(k, L, from, to, L.spring.data(), d, o, rec);
            else grainRows<R, S, true>(k, L, from, to, L.spring.data(), d, o, rec);
        };
        rows(std::false_type{}, rowCut_[t], uncheckedTo);
        rows(std::true_type{}, uncheckedTo, rowCut_[t + 1]);
        // the large-particle pairs of this thread's grains (a pair of two large particles: the last thread's)
        largeParticlePairs<R>(k, L, rowCut_[t], t == T - 1 ? ~0u : rowCut_[t + 1], d, o, bigRec, bigPlaces);
    };
    if (record) pairs(std::true_type{});
    else pairs(std::false_type{});
    if (t == 0) out.pairsDone = clock::now();

    // walls: each candidate against the wall's plane, the candidates among this thread's particles (the list is in
    // ascending slot order)
    const std::size_t nw = in.walls.size();
    for (std::size_t wi = 0; wi < nw; ++wi) {
        BaseWall* w = in.walls[wi];
        auto& l = L.wallLists[wi];
        WallLoad a; // thread-local, stored once per wall
        const auto slotFrom = [&](int u) {
            if (u == 0) return std::size_t(0);
            if (u == T) return l.slot.size();
            return static_cast<std::size_t>(std::lower_bound(l.slot.begin(), l.slot.end(), rowCut_[u]) -
                                            l.slot.begin());
        };
        wallContacts(k, wallLaw_, *w, l, static_cast<int>(wi), slotFrom(t), slotFrom(t + 1), a, d, o,
                     in.q.invWallTorque);
        wallAcc_[static_cast<std::size_t>(t) * nw + wi] = a;
    }
    // the rolling torques of all contacts, by thread 0 (into their own buffer when threads share the pass)
    if (in.rolling && t == 0) addRollingResistance(in, T > 1 ? rollingT_.data() : P.tAcc.data(), d, o.range);
    threadDiss_[t] = d;
    threadOverlap_[t] = {o.ratio, o.idP, o.idI, o.wall};
    threadRange_[t] = o.range;
    if (t == 0) out.wallsDone = clock::now();
    if (spill) spill->publish();
    if (T > 1) passDone_[t].pass.store(pass_, std::memory_order_release);
    const double waited = ownTotals(in, t, T);
    // this thread's working time (not its wait), for the load balance of the rows
    if (T > 1) pairShares_.addBusy(t, T, std::chrono::duration<double>(clock::now() - busyFrom).count() - waited);
}

double ForcePass::ownTotals(const ForcePassInput& in, int t, int T) {
    // the integer sums of this thread's particles (the grains of its rows; the last thread's also the large
    // particles), back to double, plus gravity
    const auto& L = in.neighbours;
    const std::uint32_t qBegin = rowCut_[t], grainsEnd = t == T - 1 ? L.nSmall : rowCut_[t + 1];
    const std::size_t qEnd = t == T - 1 ? in.particles.getNumberOfObjects() : grainsEnd;
    const bool rolling = T > 1 && in.rolling;
    std::int64_t& beyond = threadDiss_[t].beyond;
    if (t == 0) {
        totals(in, qBegin, qEnd, rolling, beyond); // no other thread's pairs reach the first thread's particles
        return 0;
    }
    // The threads below spill onto the grains their rows reach and onto the large particles (thread 0 also puts its
    // rolling torques onto every particle): the grains beyond first, then, once those threads are done, their spills
    // and the rest.
    const std::size_t reached = rolling || L.reachBefore.size() != L.nSmall + 1u
                                    ? grainsEnd
                                    : std::clamp<std::size_t>(L.reachBefore[qBegin], qBegin, grainsEnd);
    totals(in, reached, grainsEnd, rolling, beyond);
    const auto waitFrom = std::chrono::steady_clock::now();
    for (int u = 0; u < t; ++u)
        for (unsigned spins = 0; passDone_[u].pass.load(std::memory_order_acquire) != pass_; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#endif
            if ((spins & 0x3ff) == 0x3ff) std::this_thread::yield(); // more threads than cores
        }
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - waitFrom).count();
    auto& P = in.particles;
    for (int u = 0; u < t; ++u)
        for (const ForceSpill::Entry& e : spill_[u].published) {
            if (e.j < qBegin || e.j >= qEnd) continue;
            addChecked(P.fAcc[e.j], e.f, beyond);
            addChecked(P.tAcc[e.j], e.t, beyond);
        }
    totals(in, qBegin, reached, rolling, beyond);
    totals(in, grainsEnd, qEnd, rolling, beyond);
    return waited;
}

void ForcePass::totals(const ForcePassInput& in, std::size_t from, std::size_t to, bool addRolling,
                       std::int64_t& beyond) {
    auto& P = in.particles;
    for (std::size_t q = from; q < to; ++q) {
        if (addRolling) {
            addChecked(P.tAcc[q], rollingT_[q], beyond);
            rollingT_[q] = FixedVec{0, 0, 0};
        }
        P.f[q] = fromFixed<Vec3D>(P.fAcc[q], in.q.force);
        if (!P.fixed[q]) P.f[q] += P.m[q] * in.gravity;
        P.t[q] = fromFixed<Vec3D>(P.tAcc[q], in.q.torque);
        P.fAcc[q] = {0, 0, 0};
        P.tAcc[q] = {0, 0, 0};
    }
}

void ForcePass::finish(const ForcePassInput& in, int T, bool record, std::vector<PairRecord>& records,
                       ForcePassOutput& out) {
    const std::size_t nw = in.walls.size();
    for (std::size_t wi = 0; wi < nw; ++wi) {
        WallLoad sum;
        for (int t = 0; t < T; ++t) sum.add(wallAcc_[static_cast<std::size_t>(t) * nw + wi], out.dissipation.beyond);
        in.walls[wi]->setResults(fromFixed<Vec3D>(sum.force, in.q.force), fromFixed<Vec3D>(sum.torque, in.q.wallTorque),
                                 static_cast<double>(sum.normal) * in.q.force,
                                 static_cast<double>(sum.compressive) * in.q.force, sum.contacts);
    }
    for (const auto& x : threadOverlap_)
        if (x.ratio > out.worst.ratio) out.worst = x;
    FixedTally& d = out.dissipation;
    for (const auto& x : threadDiss_) {
        addChecked(d.normal, x.normal, d.beyond);
        addChecked(d.tangential, x.tangential, d.beyond);
        addChecked(d.sliding, x.sliding, d.beyond);
        d.beyond |= x.beyond;
    }
    if (d.beyond != 0) [[unlikely]] {
        // the first thread's contact beyond the range; if none saw one (only the sums of whole threads overflowed),
        // the pass's deepest contact
        for (const auto& r : threadRange_)
            if (r.found) {
                out.beyondRange = r;
                break;
            }
        if (!out.beyondRange.found) {
            const auto& P = in.particles;
            const double rp = P.r[P.slotOfId[out.worst.idP]];
            out.beyondRange.found = true;
            out.beyondRange.contact = out.worst;
            out.beyondRange.overlap =
                out.worst.ratio * (out.worst.wall >= 0 ? rp : std::min(rp, P.r[P.slotOfId[out.worst.idI]]));
        }
    }
    if (!record) return;
    // the grain pairs in row order (the threads' blocks of rows in order), then the large-particle pairs in the
    // grouped order, merged from the threads by their places: the order one thread makes, for any split
    for (int t = 1; t < T; ++t) records.insert(records.end(), threadRecords_[t].begin(), threadRecords_[t].end());
    std::vector<int> from(T, 0);
    for (;;) {
        int next = -1;
        for (int t = 0; t < T; ++t)
            if (from[t] < static_cast<int>(bigRecordPlaces_[t].size()) &&
                (next < 0 || bigRecordPlaces_[t][from[t]] < bigRecordPlaces_[next][from[next]]))
                next = t;
        if (next < 0) break;
        records.push_back(bigRecords_[next][from[next]++]);
    }
}

void ForcePass::addRollingResistance(const ForcePassInput& in, FixedVec* tAcc, FixedTally& d, RangeRecord& range) {
    const auto& P = in.particles;
    auto& L = in.neighbours;
    // a contact's rolling torque and energy into the sums, and, beyond the range (a scalar loop: a branch), the first
    // such contact into range
    auto add = [&](const RollingOutcome& o, std::uint32_t i, std::uint32_t j, int wall, double overlap, double r) {
        std::int64_t beyond = 0;
        const std::int64_t e = fixedOf(o.energy * in.q.invTorque, beyond);
        const bool energyBeyond = beyond != 0;
        addChecked(o.slips ? d.sliding : d.tangential, e, beyond);
        addFixed(tAcc[i], o.torque, in.q.invTorque, beyond);
        if (wall < 0) subFixed(tAcc[j], o.torque, in.q.invTorque, beyond);
        if (beyond == 0) [[likely]]
            return;
        d.beyond = 1;
        if (range.found) return;
        range.found = true, range.overlap = overlap;
        range.contact = {overlap / r, P.id[i], wall < 0 ? P.id[j] : static_cast<std::uint32_t>(wall), wall};
        range.quantity = energyBeyond ? "dissipated energy" : "rolling torque";
        range.unit = energyBeyond ? "J" : "N m";
        range.value = energyBeyond ? std::abs(o.energy)
                                   : std::max({std::abs(o.torque.X), std::abs(o.torque.Y), std::abs(o.torque.Z)});
        range.range = fixedRange * in.q.torque;
    };
    auto pair = [&](std::uint32_t i, std::uint32_t j, Vec3D& xi) {
        const Vec3D dx = P.x[i] - P.x[j];
        const double rs = P.r[i] + P.r[j];
        const double d2 = dx.getLengthSquared();
        if (d2 >= rs * rs) {
            xi = Vec3D{};
            return;
        }
        const ContactParameters& p = in.table[P.species[i] * in.nSpecies + P.species[j]];
        if (!(p.mur > 0)) return;
        const double dist = std::sqrt(d2);
        const Vec3D n = dx / dist;
        const double meff = reducedMass(P.invM[i], P.invM[j]);
        const double fn = p.k * (rs - dist) - (p.gammaConstant + p.gammaPerMass * meff) * Vec3D::dot(P.v[i] - P.v[j], n);
        const RollingOutcome o = rollingResistance(p, P.r[i] * P.r[j] / rs, n, P.w[i] - P.w[j], fn, meff, in.dt, xi);
        add(o, i, j, -1, rs - dist, std::min(P.r[i], P.r[j]));
    };
    for (std::uint32_t i = 0; i < L.nSmall; ++i)
        for (std::uint32_t q = L.rowStart[i]; q < L.rowStart[i + 1]; ++q) pair(i, L.partner[q], L.rollSpring[q]);
    // the large particles' and the fast grains' pairs (their own lists)
    for (auto& b : L.bigPairs) pair(b.i, b.j, b.rollSpring);
    for (std::size_t wi = 0; wi < in.walls.size(); ++wi) {
        const BaseWall* w = in.walls[wi];
        auto& l = L.wallLists[wi];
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
            const ContactParameters& p = in.table[P.species[j] * in.nSpecies + w->getSpeciesIndex()];
            if (!(p.mur > 0)) continue;
            const double meff = 1.0 / P.invM[j];
            const double fn = p.k * overlap - (p.gammaConstant + p.gammaPerMass * meff) * Vec3D::dot(P.v[j] - pl.velocity, n);
            const RollingOutcome o = rollingResistance(p, P.r[j], n, P.w[j], fn, meff, in.dt, l.rollSpring[q]);
            add(o, j, j, static_cast<int>(wi), overlap, P.r[j]);
        }
    }
}

} // namespace dpm
