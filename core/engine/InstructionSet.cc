// SPDX-License-Identifier: MIT
#include "core/engine/InstructionSet.h"

#include "core/Error.h"

#include <cstdlib>
#include <cstring>

namespace dpm {

namespace {
struct Variant {
    const char* name;
    PairLawFunction law;
    WallLawFunction wall;
    CellRowsFunction rows;
    bool (*supported)();
};
const Variant variants[] = {
    {"avx512", pairLawAvx512, wallLawAvx512, cellRowsAvx512,
     [] { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"); }},
    {"avx2", pairLawAvx2, wallLawAvx2, cellRowsAvx2, [] { return static_cast<bool>(__builtin_cpu_supports("avx2")); }},
    {"sse2", pairLawSse2, wallLawSse2, cellRowsSse2, [] { return true; }},
};

const Variant* find(const char* name) {
    for (const Variant& v : variants)
        if (std::strcmp(v.name, name) == 0) return &v;
    fail("unknown SIMD variant '{}' (auto, avx512, avx2, sse2)", name);
}

const Variant* choose(const char* name) {
    if (!name || !*name || std::strcmp(name, "auto") == 0) {
        for (const Variant& v : variants)
            if (v.supported()) return &v;
    }
    const Variant* v = find(name);
    if (!v->supported()) fail("SIMD variant '{}' is not supported by this processor (DPM_SIMD or setPairLaw)", name);
    return v;
}

const Variant*& current() {
    static const Variant* v = choose(std::getenv("DPM_SIMD"));
    return v;
}
} // namespace

PairLawFunction pairLaw() { return current()->law; }
WallLawFunction wallLaw() { return current()->wall; }
CellRowsFunction cellRows() { return current()->rows; }
void setPairLaw(const char* name) { current() = choose(name); }
const char* pairLawName() { return current()->name; }
bool pairLawSupported(const char* name) { return find(name)->supported(); }

} // namespace dpm
