# SPDX-License-Identifier: MIT
find_package(doctest REQUIRED)
add_executable(unit_tests main.cpp test_collisions.cpp test_friction.cpp test_many.cpp test_restart.cpp test_movable_wall.cpp)
target_link_libraries(unit_tests PRIVATE dpm dpm_analysis doctest::doctest)
add_test(NAME unit COMMAND unit_tests)
