// SPDX-License-Identifier: MIT
#pragma once
/// \file ImpactScene.h
/// The scene's header moved to drivers/scene/ImpactScene.h; this one remains for tests/test_reference.cpp, which
/// includes it by its former path.
#include "scene/ImpactScene.h"
