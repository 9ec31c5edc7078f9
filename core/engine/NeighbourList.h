// SPDX-License-Identifier: MIT
#pragma once
/// \file NeighbourList.h
/// Contact detection: linked cells plus a Verlet list with a skin.
///
/// - Grains ("small" particles) are binned into cells of edge >= 2 r_max,small + outer skin (3 skins by default); the
///   cells give an outer half list of every pair closer than r_i + r_j + outer skin, and the force loop's half list
///   holds those closer than r_i + r_j + skin. The latter is re-made, by filtering the outer list (springs carried by
///   outer entry), when the two grains that have moved most since it was made have together moved the skin (which
///   bounds what any pair has: twice the largest displacement, the textbook criterion, is looser). Everything is
///   rebuilt from the cells (a full build) when the two largest displacements since the full build, measured at the
///   last filtering, plus the two since, reach the outer skin, or a wall has moved more than the outer skin minus
///   the largest grain displacement. At each full build the particles are re-ordered by cell: layer by layer
///   across the longer horizontal axis, each layer along a Morton (space-filling) curve, so neighbours sit close in
///   memory and the threads' blocks of rows meet along a plane (in a box whose layers hold more than 1 000 cells,
///   column by column of about 200 cells in cross-section, each column layer by layer).
/// - Particles much larger than the grains (radius > 1.5 x the median; the projectile), and grains that would cross
///   half the skin within 50 steps at their speed and acceleration of the last step (ejecta, and the grains a
///   projectile is about to throw), are kept out of the cells: each gets its own list from the cells its reach
///   covers, rebuilt on its own displacement criterion with twice the skin, so a large or fast projectile and its
///   ejecta neither inflate the cells nor force rebuilds of the whole grain list. At most max(8, N / 20) particles
///   are listed so: the large ones (while they are few) and the fastest grains.
/// - Every wall keeps the list of grains within radius + outer skin of its plane (rebuilt at full builds), followed by
///   the large and fast particles within radius + their skin (rebuilt with their lists, and when the wall has moved
///   that skin minus their largest displacement).
/// - Tangential springs live beside the list entries and are carried over, by particle id at full builds and by
///   outer entry at filterings.
#include "walls/BaseWall.h"
#include "core/ParticleHandler.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dpm {

/// The two largest squared displacements of grains since the last build. A grain pair missing from the list was at
/// least the skin beyond contact at the build, so it can only be within reach once its two grains have moved the skin
/// together: the sum of the two largest displacements bounds every pair's.
struct Displacements {
    double firstSq = 0, secondSq = 0;
    void see(double d2) {
        if (d2 > secondSq) [[unlikely]] {
            if (d2 > firstSq) secondSq = firstSq, firstSq = d2;
            else secondSq = d2;
        }
    }
};

class NeighbourList {
public:
    /// Verlet skin [m]; 0 = choose at the first build (0.1 x the mean grain diameter).
    void setSkin(double s) { skin_ = s; }
    /// The outer list's skin in units of the skin (>= 1). The cells hold an outer list with this larger skin, rebuilt
    /// (with re-ordering, cell search and the contact history carried by particle id) only when the grains may
    /// have moved it; in between, the force loop's list is re-made by filtering the outer list with the skin, its
    /// springs carried by position in the outer list. 1: every rebuild is a full one.
    void setOuterSkinFactor(double f) { outerFactor_ = f; }
    double getOuterSkinFactor() const { return outerFactor_; }
    /// The cells' order in a wide box: a box whose layers hold more than layerCells cells is cut into columns of
    /// about columnCells cells in cross-section, each layer by layer (defaults 1000 and 200: two layers of 1000
    /// cells of the study's bed, some 7 000 grains, outgrow a 1 MB L2 cache; a column's 200 do not). The same
    /// physics for any values; they take effect at the next full build.
    void setCellColumns(std::size_t layerCells, std::size_t columnCells) {
        columnLayerCells_ = layerCells, columnCells_ = std::max<std::size_t>(1, columnCells), rankOf_.clear();
    }
    /// The time step, which sets the speed above which a grain counts as fast.
    void setTimeStep(double dt) { dt_ = dt; }
    /// Threads of the rebuild (pair build, filtering, spring history, re-ordering, wall lists); the list is the same
    /// for any number.
    void setThreads(int t) { threads_ = t; }
    double getSkin() const { return skin_; }
    /// Full rebuild: re-orders the particles, rebuilds grain pairs, large-particle pairs and wall lists.
    void build(ParticleHandler& p, const std::vector<BaseWall*>& walls);
    /// Rebuilds what the grains' displacements since the last build require; returns true if anything was rebuilt.
    bool update(ParticleHandler& p, const std::vector<BaseWall*>& walls, const Displacements& grains);

    // ---- grain half list (CSR over storage slots 0..nSmall-1) ----
    std::vector<std::uint32_t> rowStart, partner;
    std::vector<std::uint32_t> owner; ///< the row of each entry (the force loop runs over the entries, not the rows)
    /// With several threads: reachBefore[r] is one past the largest partner of the rows before r (0 for r = 0), so
    /// the grains from reachBefore[r] on take no contribution from those rows (nSmall + 1 places; empty on one
    /// thread).
    std::vector<std::uint32_t> reachBefore;
    std::vector<Vec3D> spring;
    std::vector<Vec3D> rollSpring; ///< rolling springs beside `spring` (empty unless `rolling`)
    std::uint32_t nSmall = 0;
    /// The grains' common species (slots 0..nSmall-1), or ~0u if they differ; set at each full build, which a change
    /// of species asks for (SphericalParticle::setSpecies), so the force pass need not scan the grains every step.
    std::uint32_t grainSpecies = ~0u;
    /// Keep rolling springs for every pair and wall contact (set by the engine when a species has rolling friction).
    bool rolling = false;
    // ---- each wall's candidates: the grains near its plane (ascending slots), then the listed particles ----
    struct WallContactList {
        std::vector<std::uint32_t> slot;   ///< candidate particles (storage index)
        std::vector<Vec3D> spring;         ///< tangential spring per candidate
        std::vector<Vec3D> rollSpring;     ///< rolling spring per candidate (empty without rolling friction)
        std::vector<double> fn;            ///< recorded signed normal force (0 when not in contact)
        std::vector<Vec3D> ft;             ///< recorded tangential force
        Vec3D builtAt;                     ///< wall position when the list was built
        Vec3D tailBuiltAt;                 ///< wall position when its listed particles' part was built
    };
    std::vector<WallContactList> wallLists; ///< by wall index (made at full builds)
    // ---- large-particle pairs ----
    struct BigPair {
        std::uint32_t i, j; ///< storage slots, i is the large particle
        Vec3D spring;
        Vec3D rollSpring; ///< rolling spring (zero unless `rolling`)
    };
    /// Stored in order of their second particle j (a grain, or a later large particle), so that a thread of the
    /// force pass finds the pairs of its grains as one contiguous range and writes their springs without sharing a
    /// cache line with another thread's pairs but at the range's ends: bigPairs[bigStartBySecond[s] ...) are the
    /// pairs with j >= s (bigStartBySecond has a place per particle and one beyond). Pairs of one j come in the order
    /// of their large particle i.
    std::vector<BigPair> bigPairs;
    std::vector<std::uint32_t> bigStartBySecond;
    /// The pairs grouped by their large particle i, each group in the order its cells were searched (the order of the
    /// contacts in the .fstat and restart files): indices into bigPairs.
    std::vector<std::uint32_t> bigByFirst;
    std::vector<std::uint32_t> bigSlots() const;

    /// Contact history to carry into the next build (from a restart file): a pair's spring (oriented as the force on
    /// idA), or a wall contact's spring and recorded force.
    void addPendingPair(std::uint32_t idA, std::uint32_t idB, const Vec3D& spring, const Vec3D& rolling = {}) {
        pending_.push_back({idA, idB, spring, rolling});
    }
    void addPendingWall(std::uint32_t id, std::uint32_t wall, const Vec3D& spring, double fn, const Vec3D& ft,
                        const Vec3D& rolling = {}) {
        pendingWall_.push_back({id, wall, spring, fn, ft, rolling});
    }
    /// Rebuilds of the grain list (full ones and filterings of the outer list).
    std::uint64_t getNumberOfBuilds() const { return builds_; }
    /// Full rebuilds (the outer list, the cells, the wall lists and the large particles' lists).
    std::uint64_t getNumberOfFullBuilds() const { return fullBuilds_; }
    std::uint64_t getNumberOfLargeParticleBuilds() const { return bigBuilds_; }
    /// Wall-clock time [s] spent in the full builds, in the filterings between them, and in the listed particles'
    /// own rebuilds between full builds (two clock readings per build: for the benchmark's breakdown).
    double getFullBuildSeconds() const { return fullSeconds_; }
    double getFilteringSeconds() const { return filterSeconds_; }
    double getLargeParticleBuildSeconds() const { return bigSeconds_; }
    double getCellSize() const { return cell_; }
    std::size_t getNumberOfPairs() const { return partner.size() + bigPairs.size(); }

private:
    struct SavedPair {
        std::uint32_t idA, idB; ///< particle ids
        Vec3D spring;           ///< oriented as the force on idA
        Vec3D rolling;          ///< rolling spring (symmetric in the pair's order)
    };
    struct Saved {
        std::uint32_t idA, idB; ///< particle id and wall index
        Vec3D spring;
        double fn;              ///< recorded normal force
        Vec3D ft;               ///< recorded tangential force
        Vec3D rolling;          ///< rolling spring
    };
    // the phases of a full build (Cells.cc)
    /// Marks the particles that get their own lists (ownList_): the large ones (radius > 1.5 x the median) unless
    /// they are many, and the fastest grains.
    void classifyListed(const ParticleHandler& p);
    /// The grains' extent, the skins and the cells' grid; returns the number of grains (in the cells).
    std::size_t makeGrid(const ParticleHandler& p, int blocks);
    /// The cell of a position (linear index, clamped to the grid).
    std::uint32_t cellOf(const Vec3D& x) const;
    /// rankOf_: each cell's place in the cells' order (layers, columns in wide boxes, a Morton curve in each).
    void makeCellOrder(std::size_t nCells);
    /// Re-orders the particles by cell (the listed ones last) in a stable counting sort on `blocks` threads.
    void sortByCell(ParticleHandler& p, std::size_t grains, int blocks);
    void saveHistory(const ParticleHandler& p, const std::vector<BaseWall*>& walls);
    /// The saved pairs' springs into the lists: the grain pairs' (savedPairs_, unless !grainPairs) and the large
    /// particles' (savedBig_).
    void restorePairHistory(const ParticleHandler& p, bool grainPairs);
    void restoreWallHistory(const ParticleHandler& p, const std::vector<BaseWall*>& walls);
    void buildGrainPairs(ParticleHandler& p);
    /// The force loop's list from the outer list: the pairs within r_i + r_j + skin; carry: their springs from the
    /// previous filtering of the same outer list (else zero).
    void filterGrainPairs(const ParticleHandler& p, bool carry);
    void buildBigPairs(const ParticleHandler& p, double grainDisplacement);
    void buildWallLists(const ParticleHandler& p, const std::vector<BaseWall*>& walls);
    /// The part of each wall's list that holds the listed (large and fast) particles: those within radius + the
    /// large-particle skin of the plane, with the contact history of those that were listed before.
    void buildWallTails(const ParticleHandler& p, const std::vector<BaseWall*>& walls);
    void saveBigHistory(const ParticleHandler& p);

    double skin_ = 0, bigSkin_ = 0, cell_ = 0, dt_ = 0;
    double outerFactor_ = 3, outerSkin_ = 0;
    std::size_t columnLayerCells_ = 1000, columnCells_ = 200; ///< setCellColumns
    // the outer list (CSR over the grain slots, as the list), and the outer entry of each entry of the list
    std::vector<std::uint32_t> outerStart_, outerPartner_, innerOf_, oldInnerOf_;
    std::vector<Vec3D> oldSpring_, oldRoll_; ///< scratch of filterGrainPairs
    std::vector<std::size_t> filterCounts_;  ///< scratch of filterGrainPairs and saveHistory: counts per block of rows
    // The grains' positions at the last full build and at the large particles' last list build (by slot), and, as of
    // the last filtering: the two largest grain displacements since the full build summed (with those since the
    // filtering, this bounds what any pair has moved), the largest (bounds any grain's), and the largest since the
    // large particles' build [m]
    std::vector<Vec3D> xFull_, xBig_;
    std::vector<double> soaX_, soaY_, soaZ_; ///< scratch of buildGrainPairs: the grains' x, y and z
    double travelledPair_ = 0, travelledGrain_ = 0, travelledSinceBig_ = 0;
    double rSmallMax_ = 0;
    Vec3D lo_;
    int n_[3] = {1, 1, 1};
    std::vector<std::uint32_t> cellStart_, cellOf_, order_;
    std::vector<std::uint32_t> rankOf_; ///< place of each cell (linear index) in the cells' order (layers, Morton in each)
    int rankDims_[3] = {0, 0, 0};       ///< grid dimensions rankOf_ was made for
    std::vector<std::uint8_t> isBig_;  ///< per slot
    std::vector<std::uint8_t> ownList_; ///< scratch of build(): per particle, whether it gets its own list
    std::vector<double> radiiSeen_; ///< the radii (by slot) when medianRadius_ was last valid
    double medianRadius_ = 0;
    std::vector<double> reach_, reachScratch_; ///< scratch of build(): each particle's reach in 50 steps; the fast ones'
    std::vector<std::uint32_t> cellCounts_;  ///< scratch of build(): the counting sort's counts per block of particles
    std::vector<std::uint32_t> cellScratch_; ///< scratch of build(): the cells in the order before re-ordering
    std::vector<std::pair<std::uint32_t, std::uint32_t>> bigBigScratch_; ///< scratch: pairs of two listed particles
    std::vector<std::uint32_t> bigBigFrom_, bigBigNext_, bigBigSorted_; ///< scratch: those pairs grouped by the first
    struct ListedGrain {
        Vec3D x;
        double r;
        std::uint32_t slot;
        bool fixed;
    };
    std::vector<ListedGrain> bigByX_; ///< scratch of buildBigPairs: the listed grains in order of x
    std::vector<Vec3D> bigRef_;        ///< position of each large particle at its last list build
    std::vector<std::uint32_t> bigFrom_; ///< where each large particle's pairs start in bigByFirst (history restore)
    std::vector<SavedPair> savedPairs_, savedBig_, pending_;
    std::vector<Saved> savedWall_, pendingWall_;
    std::vector<Saved> tailScratch_; ///< scratch of buildWallTails: a wall's old entries of listed particles (idA = slot)
    std::uint64_t builds_ = 0, bigBuilds_ = 0, fullBuilds_ = 0;
    double fullSeconds_ = 0, filterSeconds_ = 0, bigSeconds_ = 0;
    int threads_ = 1;
    std::vector<std::vector<std::uint32_t>> blockBuffers_; ///< partners of the row blocks of threads 1..T-1
    std::vector<std::vector<BigPair>> bigParts_;          ///< pairs of the listed particles of threads 1..T-1
    std::vector<BigPair> bigGrouped_; ///< scratch of buildBigPairs: the pairs grouped by their large particle
    std::vector<std::uint32_t> bigPlaces_; ///< scratch of buildBigPairs: each stored pair's place in bigGrouped_
};

} // namespace dpm
