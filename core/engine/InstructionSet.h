// SPDX-License-Identifier: MIT
#pragma once
/// \file InstructionSet.h
/// The code compiled once per instruction set (core/engine/simd/: SSE2, the x86-64 baseline; AVX2; AVX-512): the batch
/// contact law for pairs and walls (core/contact/BatchLaw.inc) and the cells' candidate search (CellRows.inc). One
/// variant is chosen at run time from what the processor supports; all give the same bits.
#include "core/contact/PairBatch.h"
#include "core/engine/CellRows.h"

namespace dpm {

/// The variant in use: the widest the processor supports, or the one named by the environment variable DPM_SIMD
/// (sse2, avx2, avx512; an unsupported name is an error) or by setPairLaw.
PairLawFunction pairLaw();
/// The wall law of the same variant.
WallLawFunction wallLaw();
/// The cells' candidate search of the same variant.
CellRowsFunction cellRows();
/// Selects a variant by name ("sse2", "avx2", "avx512", or "auto"); fails if the processor lacks it.
void setPairLaw(const char* name);
/// The name of the variant in use.
const char* pairLawName();
/// Whether the processor runs a variant.
bool pairLawSupported(const char* name);

} // namespace dpm
