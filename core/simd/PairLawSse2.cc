// SPDX-License-Identifier: MIT
// The batch contact law for SSE2 (compile flags in CMakeLists.txt; see PairBatch.h).
#include "../PairBatch.h"
#define DPM_PAIR_LAW pairLawSse2
#define DPM_WALL_LAW wallLawSse2
#include "PairLaw.inc"
