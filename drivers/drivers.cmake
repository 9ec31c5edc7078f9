# SPDX-License-Identifier: MIT
# The study's scene and phases, shared by the drivers: drivers/scene/, a static library every driver links.
add_library(dpm_scene STATIC
  drivers/scene/Analyse.cc
  drivers/scene/BedLoading.cc
  drivers/scene/Bench.cc
  drivers/scene/DriverCommon.cc
  drivers/scene/Fill.cc
  drivers/scene/Impact.cc
  drivers/scene/ImpactScene.cc
  drivers/scene/Prepare.cc
  drivers/scene/Release.cc
  drivers/scene/ResumedOptions.cc
  drivers/scene/Settling.cc
  drivers/scene/Stability.cc
)
# drivers/scene on the include path too: a tutorial driver includes "DriverCommon.h" as it did before the library
target_include_directories(dpm_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/drivers/scene)
target_link_libraries(dpm_scene PUBLIC dpm dpm_analysis Boost::program_options)

# One line per driver: add_driver(Name) builds drivers/Name.cpp into the program Name.
foreach(program BouncingBall bench fill release impact stability prepare analyse)
  add_driver(${program})
  target_link_libraries(${program} PRIVATE dpm_scene)
endforeach()
