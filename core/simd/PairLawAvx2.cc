// SPDX-License-Identifier: MIT
// The batch contact law and the cells' candidate search for AVX2 (compile flags in CMakeLists.txt; see PairBatch.h).
#include "../PairBatch.h"
#define DPM_PAIR_LAW pairLawAvx2
#define DPM_WALL_LAW wallLawAvx2
#include "PairLaw.inc"
#define DPM_CELL_ROWS cellRowsAvx2
#include "CellRows.inc"
