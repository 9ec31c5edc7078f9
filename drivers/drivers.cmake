# SPDX-License-Identifier: MIT
# One line per driver: add_driver(Name) builds drivers/Name.cpp into the program Name.
add_driver(BouncingBall)
add_driver(bench)
add_driver(fill)
add_driver(release)
add_driver(impact)
add_driver(stability)
add_driver(prepare)
add_driver(analyse)
