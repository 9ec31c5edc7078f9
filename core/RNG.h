// SPDX-License-Identifier: MIT
#pragma once
/// \file RNG.h
/// The simulation's random generator (MercuryDPM: DPMBase::random). xoshiro256** with a splitmix64 seeding; its whole
/// state is four 64-bit words, written to and read from the restart file, so a continued run draws the same numbers.
#include <array>
#include <cstdint>

namespace dpm {

class RNG {
public:
    explicit RNG(std::uint64_t seed = 0) { setRandomSeed(seed); }
    void setRandomSeed(std::uint64_t seed);
    std::uint64_t next();
    /// Uniform in [min, max).
    double getRandomNumber(double min = 0, double max = 1) {
        return min + (max - min) * (static_cast<double>(next() >> 11) * 0x1.0p-53);
    }
    const std::array<std::uint64_t, 4>& getState() const { return s_; }
    void setState(const std::array<std::uint64_t, 4>& s) { s_ = s; }

private:
    std::array<std::uint64_t, 4> s_{};
};

} // namespace dpm
