// SPDX-License-Identifier: MIT
// The batch contact law and the cells' candidate search for SSE2 (compile flags in CMakeLists.txt; see PairBatch.h).
#include "../PairBatch.h"
#define DPM_PAIR_LAW pairLawSse2
#define DPM_WALL_LAW wallLawSse2
#include "PairLaw.inc"
#define DPM_CELL_ROWS cellRowsSse2
#include "CellRows.inc"
