// SPDX-License-Identifier: MIT
// The batch contact law for AVX2 (compile flags in CMakeLists.txt; see PairBatch.h).
#include "../PairBatch.h"
#define DPM_PAIR_LAW pairLawAvx2
#define DPM_WALL_LAW wallLawAvx2
#include "PairLaw.inc"
