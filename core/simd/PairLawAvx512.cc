// SPDX-License-Identifier: MIT
// The batch contact law and the cells' candidate search for AVX-512 (compile flags in CMakeLists.txt; see PairBatch.h).
#include "../PairBatch.h"
#define DPM_PAIR_LAW pairLawAvx512
#define DPM_WALL_LAW wallLawAvx512
#include "PairLaw.inc"
#define DPM_CELL_ROWS cellRowsAvx512
#include "CellRows.inc"
