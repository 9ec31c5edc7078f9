# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(dpm_impact VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DPM_BUILD_TESTS "Build the doctest suite" ON)
option(DPM_BUILD_DRIVERS "Build the driver programs in drivers/" ON)
option(DPM_NATIVE "Optimise for this machine (-march=native); for benchmarks only, the default build runs on any x86-64" OFF)
option(DPM_LIBGOMP_STATIC "Link GCC's libgomp statically where GCC ships it; OFF: the compiler's own OpenMP runtime, \
shared (LLVM's libomp with clang, which the thread-sanitizer build needs for its race detection, tests/tsan.sh)" ON)

find_package(fmt REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(DPM_NATIVE)
  add_compile_options(-march=native)
endif()

# ---- core + walls: the engine ----
add_library(dpm
  # the user's API
  core/Checks.cc
  core/DPMBase.cc
  core/Particle.cc
  core/ParticleHandler.cc
  core/RNG.cc
  core/Species.cc
  # the engine: neighbour search, the code compiled per instruction set, threads' memory
  core/engine/Cells.cc
  core/engine/ContactHistory.cc
  core/engine/ContactRecords.cc
  core/engine/ForcePass.cc
  core/engine/HugePages.cc
  core/engine/InstructionSet.cc
  core/engine/Integration.cc
  core/engine/ListedParticles.cc
  core/engine/NeighbourList.cc
  core/engine/Threads.cc
  core/engine/VerletList.cc
  core/engine/simd/InstructionSetSse2.cc
  core/engine/simd/InstructionSetAvx2.cc
  core/engine/simd/InstructionSetAvx512.cc
  # files: outputs, restarts, bed files
  core/io/BedFile.cc
  core/io/File.cc
  core/io/MercuryRestartWriter.cc
  core/io/OutputFiles.cc
  core/io/RunOutputs.cc
  core/io/RestartFile.cc
  core/io/TextIO.cc
  core/io/VtkWriter.cc
  # walls: geometry and results
  walls/BaseWall.cc
  walls/MovableWall.cc
)
target_include_directories(dpm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# libgomp linked statically where GCC ships it (libgcc-12-dev on Debian), so that the engine's default spin of the
# OpenMP threads (core/engine/Threads.cc, defaultOpenMPSpin) is set before libgomp reads its environment: a shared libgomp
# reads it before any constructor of the program runs
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a OUTPUT_VARIABLE DPM_LIBGOMP_A
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(DPM_LIBGOMP_STATIC AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND IS_ABSOLUTE "${DPM_LIBGOMP_A}"
   AND EXISTS "${DPM_LIBGOMP_A}")
  set(DPM_STATIC_LIBGOMP ON)
  find_package(Threads REQUIRED)
  target_compile_options(dpm PUBLIC ${OpenMP_CXX_FLAGS})
  target_link_libraries(dpm PUBLIC fmt::fmt "${DPM_LIBGOMP_A}" Threads::Threads ${CMAKE_DL_LIBS})
else()
  set(DPM_STATIC_LIBGOMP OFF)
  message(STATUS "OpenMP linked as a shared library (no libgomp.a, not GCC, or DPM_LIBGOMP_STATIC off); libgomp's "
                 "threads then spin as long as its default (set GOMP_SPINCOUNT=3000 when the cores are shared)")
  target_link_libraries(dpm PUBLIC fmt::fmt OpenMP::OpenMP_CXX)
endif()
# Lets the compiler vectorise the contact-law loop (sqrt without errno, selects computed on both sides); neither flag
# changes a computed value: IEEE operations stay IEEE operations, in the same order.
target_compile_options(dpm PRIVATE -fno-math-errno -fno-trapping-math)
# The batch contact law and the cell search once per instruction set, chosen at run time (core/engine/InstructionSet.h): the default build still runs
# on any x86-64. No fused multiply-adds (-mavx512f implies -mfma): they would change the bits.
set(DPM_LAW_FLAGS_SSE2 "-ffp-contract=off")
set(DPM_LAW_FLAGS_AVX2 "-mavx2;-ffp-contract=off")
set(DPM_LAW_FLAGS_AVX512 "-mavx512f;-mavx512dq;-mavx512vl;-mprefer-vector-width=512;-ffp-contract=off")
set_source_files_properties(core/engine/simd/InstructionSetSse2.cc PROPERTIES COMPILE_OPTIONS "${DPM_LAW_FLAGS_SSE2}")
set_source_files_properties(core/engine/simd/InstructionSetAvx2.cc PROPERTIES COMPILE_OPTIONS "${DPM_LAW_FLAGS_AVX2}")
set_source_files_properties(core/engine/simd/InstructionSetAvx512.cc PROPERTIES COMPILE_OPTIONS "${DPM_LAW_FLAGS_AVX512}")

# ---- analysis: readers and reducers of the output files ----
add_library(dpm_analysis
  analysis/BedStatistics.cc
  analysis/Fits.cc
  analysis/Readers.cc
  analysis/Reduce.cc
)
target_include_directories(dpm_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dpm_analysis PUBLIC dpm Eigen3::Eigen)

# Where drivers and tests find data/ and the shared bench bed.
set(DPM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(core/Paths.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dpm/Paths.h @ONLY)
target_include_directories(dpm PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

# One executable per driver: add_driver(name) builds drivers/name.cpp.
function(add_driver name)
  add_executable(${name} drivers/${name}.cpp)
  target_link_libraries(${name} PRIVATE dpm dpm_analysis Boost::program_options)
  target_compile_definitions(${name} PRIVATE DPM_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endfunction()

if(DPM_BUILD_DRIVERS)
  include(drivers/drivers.cmake)
endif()

if(DPM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
