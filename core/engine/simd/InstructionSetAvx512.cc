// SPDX-License-Identifier: MIT
// The code compiled for AVX-512 (flags in CMakeLists.txt; see core/engine/InstructionSet.h): the batch contact law for
// pairs and walls, and the cells' candidate search.
#include "core/engine/InstructionSet.h"
#define DPM_PAIR_LAW pairLawAvx512
#define DPM_WALL_LAW wallLawAvx512
#include "core/contact/BatchLaw.inc"
#define DPM_CELL_ROWS cellRowsAvx512
#include "core/engine/CellRows.inc"
