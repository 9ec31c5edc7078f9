// SPDX-License-Identifier: MIT
#pragma once
/// \file BedLoading.h
/// Starting a phase from a previous phase's restart file or from a plain "x y z r" bed (e.g. data/bed-12568.txt): the
/// same species and box either way, the movable wall at index 4.
#include "ImpactScene.h"
#include "walls/MovableWall.h"

#include <string>

namespace dpm::scene {

/// True if `path` is a restart file of this code (judged by its first word), false for a bed file.
bool isRestartFile(const std::string& path);

/// Builds the scene from a bed file: grains at rest, five walls (the x = X0 one a fixed MovableWall).
void buildFromBedFile(DPMBase& sim, const SceneParameters& p, const std::string& path);

/// The movable wall of a scene built by fill (index 4), or a clear error.
MovableWall* movableWall(DPMBase& sim);

} // namespace dpm::scene
