// SPDX-License-Identifier: MIT
#include "core/ParticleHandler.h"

#include "core/DPMBase.h"
#include "core/Error.h"
#include "core/engine/HugePages.h"
#include "core/Species.h"
#include "core/engine/ThreadIndex.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>

namespace dpm {

void ParticleHandler::completePendingKick() {
    if (pendingHalfKick_ != 0 && owner_) owner_->completePendingKick();
}

SphericalParticle* ParticleHandler::copyAndAddObject(const SphericalParticle& p) {
    completePendingKick(); // the new particle takes no part in the last step's kick
    if (!p.getSpecies()) fail("particle {} has no species; call setSpecies before adding it", x.size());
    if (!(p.getRadius() > 0)) fail("particle radius {} m is invalid; a radius must be > 0", p.getRadius());
    const auto newId = static_cast<std::uint32_t>(x.size());
    x.push_back(p.getPosition());
    v.push_back(p.getVelocity());
    w.push_back(p.getAngularVelocity());
    f.emplace_back();
    t.emplace_back();
    fAcc.push_back({0, 0, 0});
    tAcc.push_back({0, 0, 0});
    r.push_back(p.getRadius());
    m.push_back(p.getMass());
    invM.push_back(0);
    invI.push_back(0);
    species.push_back(p.getSpecies()->getIndex());
    id.push_back(newId);
    fixed.push_back(p.isFixed() ? 1 : 0);
    xRef.push_back(p.getPosition());
    slotOfId.push_back(newId);
    auto view = std::make_unique<SphericalParticle>(p);
    view->handler_ = this;
    view->id_ = newId;
    view->massOverride_ = p.massOverride_ || p.isBound();
    if (!view->massOverride_) view->m_ = 0;
    else m.back() = p.getMass();
    view->updateMass();
    if (!(m.back() > 0)) fail("particle {} has mass {} kg; a mass must be > 0 (check the species density)", newId,
                              m.back());
    ptrs_.push_back(view.get());
    views_.push_back(std::move(view));
    needsRebuild = true;
    return ptrs_.back();
}

SphericalParticle* ParticleHandler::getObject(unsigned i) const {
    if (i >= ptrs_.size()) fail("particle index {} out of range (there are {} particles)", i, ptrs_.size());
    return ptrs_[i];
}

SphericalParticle* ParticleHandler::getLastObject() const {
    if (ptrs_.empty()) fail("getLastObject: there are no particles");
    return ptrs_.back();
}

void ParticleHandler::clear() {
    completePendingKick();
    for (auto* vec : {&x, &v, &w, &f, &t, &xRef}) vec->clear();
    fAcc.clear();
    tAcc.clear();
    for (auto* vec : {&r, &m, &invM, &invI}) vec->clear();
    species.clear();
    id.clear();
    fixed.clear();
    slotOfId.clear();
    views_.clear();
    ptrs_.clear();
    needsRebuild = true;
}

// The sums run over the ids, not the storage slots: storage follows the cells at the last list build, so a resumed
// run (its lists built at other steps) would round them otherwise; in id order they are the same bits in any run.
template <class Term>
double ParticleHandler::sumInIdOrder(Term term) const {
    double s = 0;
    for (std::size_t id = 0; id < x.size(); ++id) s += term(slotOfId[id]);
    return s;
}

double ParticleHandler::getMass() const {
    return sumInIdOrder([&](std::size_t k) { return fixed[k] ? 0.0 : m[k]; });
}

Vec3D ParticleHandler::getMassTimesPosition() const {
    Vec3D s;
    for (std::size_t id = 0; id < x.size(); ++id) {
        const std::size_t k = slotOfId[id];
        if (!fixed[k]) s += m[k] * x[k];
    }
    return s;
}

double ParticleHandler::getKineticEnergy() const {
    return sumInIdOrder([&](std::size_t k) { return fixed[k] ? 0.0 : 0.5 * m[k] * getVelocity(k).getLengthSquared(); });
}

double ParticleHandler::getRotationalEnergy() const {
    return sumInIdOrder(
        [&](std::size_t k) { return invI[k] > 0 ? 0.5 / invI[k] * getAngularVelocity(k).getLengthSquared() : 0.0; });
}

double ParticleHandler::getVolume() const {
    return sumInIdOrder([&](std::size_t k) { return 4.0 / 3.0 * M_PI * r[k] * r[k] * r[k]; });
}

double ParticleHandler::getSmallestRadius() const {
    return r.empty() ? 0.0 : *std::min_element(r.begin(), r.end());
}

double ParticleHandler::getLargestRadius() const {
    return r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
}

double ParticleHandler::getHighestPositionZ() const {
    double h = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < x.size(); ++k) h = std::max(h, x[k].Z + r[k]);
    return h;
}

template <class V>
void ParticleHandler::permute(std::vector<V>& a, const std::vector<std::uint32_t>& perm, const void*& renewed,
                              std::vector<double>& scratch) {
    if (a.data() != renewed) {
        // A buffer reorder() did not make (the first build, or an array that has grown since): made anew, on huge
        // pages where it spans some (HugePages.h), so that every array is on them from its first build on.
        std::vector<V> tmp;
        renewOnHugePages(tmp, a.size());
        for (std::size_t k = 0; k < perm.size(); ++k) tmp[k] = a[perm[k]];
        a.swap(tmp);
        renewed = a.data();
        return;
    }
    // Else in place, through the thread's scratch: new arrays at every build cost more than the copy back, most on
    // two threads, whose allocations queue for the process's memory map (the shared bed's re-ordering took 0.48 ms
    // on two threads that way, 0.30 ms in place; 0.31 and 0.30 ms on one).
    static_assert(std::is_trivially_copyable_v<V> && alignof(V) <= alignof(double));
    const std::size_t words = (a.size() * sizeof(V) + sizeof(double) - 1) / sizeof(double);
    if (scratch.size() < words) scratch.resize(words);
    V* tmp = reinterpret_cast<V*>(scratch.data());
    for (std::size_t k = 0; k < perm.size(); ++k) tmp[k] = a[perm[k]];
    std::copy_n(tmp, a.size(), a.data());
}

void ParticleHandler::reorder(const std::vector<std::uint32_t>& perm, int threads, bool resetReference) {
    // the arrays are independent: threads take them in turns (the larger ones first)
    const int T = std::max(1, threads);
    if (permuteScratch_.size() < static_cast<std::size_t>(T)) permuteScratch_.resize(T);
    auto task = [&](int a) {
        const void*& renewed = renewed_[a];
        std::vector<double>& scratch = permuteScratch_[threadIndex()];
        switch (a) {
        case 0: permute(x, perm, renewed, scratch); break;
        case 1: permute(v, perm, renewed, scratch); break;
        case 2: permute(w, perm, renewed, scratch); break;
        case 3: permute(f, perm, renewed, scratch); break;
        case 4: permute(t, perm, renewed, scratch); break;
        // The accumulators are zero between force passes (each pass zeroes them as it converts them), so there is
        // nothing to move; but an array reorder() did not make is made anew, on huge pages (the force loop adds into
        // them at every pair's partner, anywhere in the arrays).
        case 5:
        case 6: {
            std::vector<FixedVec>& acc = a == 5 ? fAcc : tAcc;
            assert(std::all_of(acc.begin(), acc.end(), [](const FixedVec& q) { return q == FixedVec{0, 0, 0}; }));
            if (acc.data() != renewed) permute(acc, perm, renewed, scratch);
            break;
        }
        case 7: if (!resetReference) permute(xRef, perm, renewed, scratch); break;
        case 8: permute(r, perm, renewed, scratch); break;
        case 9: permute(m, perm, renewed, scratch); break;
        case 10: permute(invM, perm, renewed, scratch); break;
        case 11: permute(invI, perm, renewed, scratch); break;
        case 12: permute(species, perm, renewed, scratch); break;
        case 13: permute(id, perm, renewed, scratch); break;
        default: permute(fixed, perm, renewed, scratch); break;
        }
    };
    constexpr int tasks = 15;
#pragma omp parallel for schedule(dynamic, 1) num_threads(T) if (T > 1)
    for (int a = 0; a < tasks; ++a) task(a);
    if (resetReference) {
        if (xRef.size() != x.size() || xRef.data() != renewed_[7]) { // made anew, as permute does
            renewOnHugePages(xRef, x.size());
            renewed_[7] = xRef.data();
        }
        xRef.assign(x.begin(), x.end());
    }
    for (std::size_t k = 0; k < id.size(); ++k) slotOfId[id[k]] = static_cast<std::uint32_t>(k);
}

} // namespace dpm
