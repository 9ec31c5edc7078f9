// SPDX-License-Identifier: MIT
// The batch contact law for AVX-512 (compile flags in CMakeLists.txt; see PairBatch.h).
#include "../PairBatch.h"
#define DPM_PAIR_LAW pairLawAvx512
#define DPM_WALL_LAW wallLawAvx512
#include "PairLaw.inc"
