// SPDX-License-Identifier: MIT
#pragma once
// The calling thread's number in the enclosing OpenMP team (0 outside one, or in a build without OpenMP).
#ifdef _OPENMP
#include <omp.h>
#endif

namespace dpm {

inline int threadIndex() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

} // namespace dpm
