# SPDX-License-Identifier: MIT
# Labels: (none) the default suite; long: opt-in checks that take minutes to hours (ctest -L long);
# paraview: opens the VTK output in Debian's ParaView (ctest -L paraview).
find_package(doctest REQUIRED)
add_executable(unit_tests main.cpp test_collisions.cpp test_friction.cpp test_many.cpp test_restart.cpp
               test_movable_wall.cpp test_readers.cpp)
target_link_libraries(unit_tests PRIVATE dpm dpm_analysis doctest::doctest)
add_test(NAME unit COMMAND unit_tests)

# Bad input to the programs: one-line error naming the value and the limit, non-zero exit, nothing left behind.
set(E ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
set(T ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
function(cli_error name regex)
  add_test(NAME cli_${name} COMMAND ${E} ${T}/${name} "${regex}" -- ${ARGN})
endfunction()
cli_error(bounce_restitution "restitution coefficient 1.5 must be in \\(0, 1\\]"
          $<TARGET_FILE:BouncingBall> --restitution 1.5 --out ${T}/bounce_restitution)
cli_error(impact_v0 "--v0 -3 m/s is out of range; allowed: \\[0, 100\\] m/s"
          $<TARGET_FILE:impact> --v0 -3 --out ${T}/impact_v0)
cli_error(impact_missing_restart "cannot open '.*nonexistent.restart'"
          $<TARGET_FILE:impact> --from ${T}/nonexistent.restart --out ${T}/impact_missing_restart)
cli_error(impact_corrupt_restart "is corrupt|truncated"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/truncated.restart --out ${T}/impact_corrupt_restart)
cli_error(impact_time_step "exceeds the stability limit"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --time-step-factor 0.9
          --out ${T}/impact_time_step)
cli_error(fill_option "unrecognised option '--bogus'"
          $<TARGET_FILE:fill> --bogus 3 --out ${T}/fill_option)
cli_error(fill_radius "--r-min -0.001 m is out of range; it must be > 0"
          $<TARGET_FILE:fill> --r-min -0.001 --out ${T}/fill_radius)
cli_error(release_mass "--wall-mass 0 kg is out of range; allowed: \\[0.001, 1000\\] kg"
          $<TARGET_FILE:release> --wall-mass 0 --out ${T}/release_mass)
cli_error(bench_threads "--threads 0"
          $<TARGET_FILE:bench> --threads 0 --bed ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt)
