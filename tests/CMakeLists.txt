# SPDX-License-Identifier: MIT
# Labels: (none) the default suite; long: opt-in checks that take minutes to hours (ctest -L long);
# root: mounts a tmpfs, so it needs root (ctest -L root; skipped otherwise);
# paraview: opens the VTK output in Debian's ParaView (ctest -L paraview); fuzz: 10 000 mutated inputs per parser
# (ctest -L fuzz); sanitize, tsan: sanitizer builds of their own (ctest -L sanitize, ctest -L tsan);
# slurm: the sweep through a one-node Slurm cluster it starts, so it needs root (ctest -L slurm; skipped otherwise).
# liggghts: this code against LIGGGHTS on the same bed (ctest -L liggghts; installs Debian's liggghts when missing,
# which needs root; skipped otherwise).
find_package(doctest REQUIRED)
# One file per subject; shared set-up in TestHelpers.h.
add_executable(unit_tests main.cpp
  test_bad_input.cpp       # bad values through the API
  test_batch_law.cpp       # the batch contact law against the scalar one, in every SIMD variant
  test_cell_order.cpp      # the cells' order of the grains in storage
  test_contact_law.cpp     # normal, tangential and rolling law against analytic solutions
  test_determinism.cpp     # the same bits whatever the skin, the outer list, the threads
  test_energy.cpp          # energy conservation without dissipation
  test_fits.cpp            # the paper's fits and the reductions of the logs
  test_format.cpp          # the outputs' number format
  test_half_kicks.cpp      # merged half-kicks
  test_mercury_restart.cpp # our restart in MercuryDPM's layout and read back
  test_neighbour_list.cpp  # the neighbour list against brute force, its rebuild criteria
  test_outputs.cpp         # outputs and contact records, whatever the threads
  test_overlaps.cpp        # the largest overlap, the overlap limit
  test_readers.cpp         # the analysis readers
  test_restart.cpp         # restart round trips and bad restart files
  test_species.cpp         # contact parameters per species pair
  test_stability.cpp       # stability limit, blow-ups, integrators
  test_threads.cpp         # the thread governor, threaded builds, nested parallel regions
  test_walls.cpp           # the movable wall
)
target_link_libraries(unit_tests PRIVATE dpm dpm_analysis doctest::doctest)
add_test(NAME unit COMMAND unit_tests)
# the contact law vectorised in every variant (a scalar law gives the same bits, so only this test would notice)
add_test(NAME law_vectorised COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/law_vectorised.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}
         "${DPM_LAW_FLAGS_SSE2}" "${DPM_LAW_FLAGS_AVX2}" "${DPM_LAW_FLAGS_AVX512}")

# Every test works in a fresh temporary folder of its own (mkdtemp, mktemp -d) under $TMPDIR, removed when it passes
# and kept, its path printed, when it fails: TempDir in TestHelpers.h, work_folder.sh for the shell tests.

# Bad input to the programs (cli_*): test_cli.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/test_cli.cmake)
# Mutated input to every parser (fuzz_parsers*): fuzz/CMakeLists.txt.
add_subdirectory(fuzz)

# OpenMP's idle threads spin about 50 us (GOMP_SPINCOUNT=3000, set by the engine before libgomp reads its environment)
# rather than libgomp's 300 000 spins, unless the user sets OMP_WAIT_POLICY or GOMP_SPINCOUNT; libgomp prints what it
# uses with OMP_DISPLAY_ENV=verbose. Fails when libgomp reads its environment before the engine's constructor runs
# (a shared libgomp), or when the engine overrides the user's setting.
if(DPM_STATIC_LIBGOMP)
  add_test(NAME openmp_spin_default COMMAND ${CMAKE_COMMAND} -E env --unset=OMP_WAIT_POLICY --unset=GOMP_SPINCOUNT
           OMP_DISPLAY_ENV=verbose $<TARGET_FILE:bench> --help)
  set_tests_properties(openmp_spin_default PROPERTIES PASS_REGULAR_EXPRESSION "GOMP_SPINCOUNT = '3000'")
  add_test(NAME openmp_spin_user COMMAND ${CMAKE_COMMAND} -E env --unset=GOMP_SPINCOUNT OMP_WAIT_POLICY=passive
           OMP_DISPLAY_ENV=verbose $<TARGET_FILE:impact> --help)
  set_tests_properties(openmp_spin_user PROPERTIES PASS_REGULAR_EXPRESSION "GOMP_SPINCOUNT = '0'")
endif()

# A run killed twice at random steps and resumed writes the uninterrupted run's files byte for byte (resume_outputs.sh),
# with cadences other than the defaults; the release and prepare on the small bed below.
set(RESUME ${CMAKE_CURRENT_SOURCE_DIR}/resume_outputs.sh)
add_test(NAME resume_outputs_fill COMMAND ${RESUME} fill $<TARGET_FILE:fill> 11 - --
         --N 3000 --t-max 0.03 --checkpoint-every 0.004 --check-every 200 --settle-tolerance 1e-6 --seed 7)

# The study's regression from the shipped bed (data/): pinned reference impact, log vs .fstat, the same bits on one
# and two threads, analytic vs simulated flight, weight on the walls. One ctest per case so that they run in parallel
# (each filter matches one case; a filter that matches none would pass silently).
add_executable(reference_tests main.cpp test_reference.cpp)
target_link_libraries(reference_tests PRIVATE dpm dpm_analysis doctest::doctest)
target_include_directories(reference_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(reference_tests PRIVATE DPM_SOURCE_DATA="${PROJECT_SOURCE_DIR}/data"
                           DPM_IMPACT_PROGRAM="$<TARGET_FILE:impact>")
add_dependencies(reference_tests impact)
add_test(NAME reference_impact COMMAND reference_tests -tc=reference*)
add_test(NAME reference_threads COMMAND reference_tests "-tc=the reference impact gives*")
add_test(NAME reference_short COMMAND reference_tests "-tc=stopping 3 ms*")
add_test(NAME reference_flight COMMAND reference_tests -tc=starting*)
add_test(NAME reference_weight COMMAND reference_tests -tc=with*)
set_tests_properties(reference_impact reference_threads reference_short reference_flight reference_weight
                     PROPERTIES LABELS regression)

# Long (opt-in): the shipped beds in data/ are still what the drivers produce.
add_test(NAME regenerate_data COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_data.sh ${PROJECT_BINARY_DIR})
set_tests_properties(regenerate_data PROPERTIES LABELS long TIMEOUT 14400)

# Opt-in: the ParaView output opens and renders in a real client.
add_test(NAME paraview_render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.sh $<TARGET_FILE:impact>)
set_tests_properties(paraview_render PROPERTIES LABELS paraview)

# Opt-in: the unit tests and a small impact built with AddressSanitizer and UndefinedBehaviorSanitizer, and the
# threaded tests and a two-thread impact with ThreadSanitizer (clang, LLVM's libomp and its archer tool), each in a
# build folder of its own; no finding allowed.
add_test(NAME sanitize COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sanitize.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(sanitize PROPERTIES LABELS sanitize TIMEOUT 7200)
add_test(NAME tsan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tsan.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tsan PROPERTIES LABELS tsan TIMEOUT 7200)

# A small settled bed (2000 grains, about 1.7 cm deep) shared by the prepare and release tests below: made in a
# temporary folder whose path small_bed.folder holds while the tests run; small_bed_remove removes both after them.
set(SMALL_BED ${CMAKE_CURRENT_BINARY_DIR}/small_bed.folder)
add_test(NAME small_bed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/small_bed.sh $<TARGET_FILE:fill> ${SMALL_BED})
set_tests_properties(small_bed PROPERTIES FIXTURES_SETUP small_bed)
add_test(NAME small_bed_remove COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/small_bed.sh --remove ${SMALL_BED})
set_tests_properties(small_bed_remove PROPERTIES FIXTURES_CLEANUP small_bed)

# prepare's base lowering moves weight onto the side walls and leaves the bed in static equilibrium.
add_test(NAME prepare_protocol COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/prepare_protocol.sh ${SMALL_BED}
         $<TARGET_FILE:prepare>)
# A release resumed with another cadence or time step than its checkpoint's is refused.
add_test(NAME release_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/release_resume.sh ${SMALL_BED}
         $<TARGET_FILE:release>)
add_test(NAME resume_outputs_release COMMAND ${RESUME} release $<TARGET_FILE:release> 21 ${SMALL_BED} --
         --from @BED@/fill.restart --wall-mass 0.1 --t-max 0.03 --checkpoint-every 0.004 --check-every 100
         --log-every 50 --min-time 0.01 --settle-tolerance 1e-6)
add_test(NAME resume_outputs_prepare COMMAND ${RESUME} prepare $<TARGET_FILE:prepare> 31 ${SMALL_BED} --
         --from @BED@/fill.restart --wall-friction 1 --base-drop 5e-4 --drop-speed 0.02 --t-max 0.04
         --checkpoint-every 0.004 --check-every 200 --settle-tolerance 1e-6)
set_tests_properties(prepare_protocol release_resume resume_outputs_release resume_outputs_prepare
                     PROPERTIES FIXTURES_REQUIRED small_bed)

# --damping in impact and release for a bed built from a bed file: it reaches the species and changes the peak.
add_test(NAME damping_bed_file COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/damping_bed_file.sh $<TARGET_FILE:impact>
         $<TARGET_FILE:release> ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt)

# The sweep runner end to end on a reduced sweep (two wall masses, one velocity): results table, resume, analysis.
add_test(NAME sweep_reduced COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_reduced.sh ${PROJECT_BINARY_DIR})

# The performance goals' evaluation (scripts/bench-goals.py) on synthetic runs whose goals are known.
add_test(NAME bench_goals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_goals_test.sh
         ${PROJECT_SOURCE_DIR}/scripts/bench-goals.py)
# The report generator (scripts/report.py) on a tiny synthetic sweep: figures, fitted alpha, trend checks.
add_test(NAME report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh ${PROJECT_SOURCE_DIR}/scripts/report.py
         $<TARGET_FILE:analyse>)
set_tests_properties(report PROPERTIES TIMEOUT 120)
# scripts/wall-stress.py on a short impact: the walls' forces at rest balance the weight, K at rest in Rankine's range.
add_test(NAME wall_stress COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wall_stress.sh $<TARGET_FILE:impact> ${PROJECT_SOURCE_DIR})
set_tests_properties(wall_stress PROPERTIES TIMEOUT 180)
# ... and its comparison table reads "undetermined" for a degenerate fit, not a value beside the paper's.
add_test(NAME report_degenerate_fit COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_degenerate_fit.py ${PROJECT_SOURCE_DIR})
# `analyse inspect` on MercuryDPM's own files (tests/data/mercurydpm) and on ours, against values read off their text.
add_test(NAME analyse_inspect COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analyse_inspect.sh $<TARGET_FILE:analyse>
         $<TARGET_FILE:impact> ${PROJECT_SOURCE_DIR})
set_tests_properties(analyse_inspect PROPERTIES TIMEOUT 120)
# The Python readers (analysis/python/dpmimpact, pytest) on a short impact against its summary.json, on MercuryDPM
# samples and on broken files; the example plot script on a sweep's results.csv (about 40 s, mostly the impact).
add_test(NAME python_readers COMMAND ${CMAKE_COMMAND} -E env DPM_BUILD=$<TARGET_FILE_DIR:impact>
         ${PROJECT_SOURCE_DIR}/analysis/python/tests/run_tests.sh)
set_tests_properties(python_readers PROPERTIES TIMEOUT 300)

# The repository stands alone: no reference outside it, relative names in data/, bench's default bed shipped.
add_test(NAME standalone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/standalone.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:bench>)
# Long (opt-in): a clone alone in a temporary folder builds and runs the reference impact, bench and analyse.
add_test(NAME standalone_clone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/standalone_clone.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(standalone_clone PROPERTIES LABELS long TIMEOUT 3600)

# --threads defaults to the cores the process may use: OMP_NUM_THREADS when set (else its CPU affinity, capped by the
# OpenMP thread limit); and the sweep divides them between its --jobs (each of 2 jobs gets 4 / 2 = 2 threads).
foreach(program impact fill release prepare bench)
  add_test(NAME threads_default_${program} COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=3 $<TARGET_FILE:${program}> --help)
  set_tests_properties(threads_default_${program} PROPERTIES PASS_REGULAR_EXPRESSION "--threads arg \\(=3\\)")
endforeach()
add_test(NAME threads_default_limit COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=8 OMP_THREAD_LIMIT=2
         $<TARGET_FILE:impact> --help)
set_tests_properties(threads_default_limit PROPERTIES PASS_REGULAR_EXPRESSION "--threads arg \\(=2\\)")
add_test(NAME output_lock COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_lock.sh $<TARGET_FILE:fill> $<TARGET_FILE:impact>
         ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt)
# Opt-in (root: mounts a tmpfs; skipped otherwise): at every level of free space, in 2 KB steps (16 KB for the 2 MB
# impact) from where the outputs fit to nearly none, a short impact, one of 2 MB and a release either end complete or
# fail with one line and leave no output; a release resumed from a checkpoint either ends complete or fails leaving
# the folder resumable, as the kill left it.
foreach(kind impact impact_large release resume)
  set(program release)
  if(kind MATCHES "^impact")
    set(program impact)
  endif()
  add_test(NAME disk_full_${kind} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/disk_full.sh ${kind}
           $<TARGET_FILE:${program}> ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt)
  set_tests_properties(disk_full_${kind} PROPERTIES LABELS root SKIP_RETURN_CODE 77 TIMEOUT 1200)
endforeach()
# A folder that takes no new files (immutable, which binds root too) is refused at once, in one line naming it.
add_test(NAME read_only COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/read_only.sh $<TARGET_FILE:impact> $<TARGET_FILE:analyse>
         ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt)
set_tests_properties(read_only PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME sweep_eta COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_eta.py ${PROJECT_SOURCE_DIR})
# scripts/release-vs-eq9.py on made-up releases: the push at rest, the critical mass, Eq. 9's slide.
add_test(NAME release_vs_eq9 COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/release_vs_eq9.py ${PROJECT_SOURCE_DIR})
# scripts/friction-readings.py on two made-up ensemble sweeps: agreement with Eq. 9, F_max's mean, s.e. and pairs
# (Debian's Python: the readers need numpy and pandas, as in wall_stress.sh).
add_test(NAME friction_readings COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/friction_readings.py ${PROJECT_SOURCE_DIR})
# scripts/alpha-over-beds.py on made-up fig9 sweeps that follow Eq. 7 exactly: every fit recovers alpha.
add_test(NAME alpha_over_beds COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/alpha_over_beds.py ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:analyse>)
# The sweep's Slurm scripts without Slurm: #SBATCH options, quoted paths, logs, each impact on its own release.
add_test(NAME sweep_slurm_scripts COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_scripts.py
         ${PROJECT_SOURCE_DIR})
# Opt-in (root; ctest -L slurm): the reduced sweep through a one-node Slurm cluster of Debian's slurm-wlm equals the
# same sweep run here.
add_test(NAME slurm_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep.sh ${PROJECT_BINARY_DIR})
set_tests_properties(slurm_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 3600)
# Opt-in (ctest -L liggghts): this code and LIGGGHTS on data/bed-12568.txt with the same scene, --damping constant at
# 10/sqrt(8) and 10 m/s: W*, F_base^max and its time after contact within docs/validation.md's tolerances.
add_test(NAME liggghts_validation COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/liggghts_validation.sh ${PROJECT_BINARY_DIR})
set_tests_properties(liggghts_validation PROPERTIES LABELS liggghts SKIP_RETURN_CODE 77 TIMEOUT 1800)
add_test(NAME sweep_threads_per_job COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=4 python3
         ${PROJECT_SOURCE_DIR}/drivers/sweep.py reduced --out ${CMAKE_CURRENT_BINARY_DIR}/sweep-dry-run --jobs 2 --dry-run)
set_tests_properties(sweep_threads_per_job PROPERTIES PASS_REGULAR_EXPRESSION "release .*--threads 2[^0-9]"
                     FAIL_REGULAR_EXPRESSION "--threads [13-9]")
# --wall-static-ratio and --eta reach every release and no impact (an impact's wall keeps its released bed's)
add_test(NAME sweep_static_ratio_args COMMAND python3 ${PROJECT_SOURCE_DIR}/drivers/sweep.py reduced
         --out ${CMAKE_CURRENT_BINARY_DIR}/sweep-dry-run --wall-static-ratio 3 --eta 0.5 --dry-run)
set_tests_properties(sweep_static_ratio_args PROPERTIES
                     PASS_REGULAR_EXPRESSION "release --from [^\n]*--wall-mass 1.0474 [^\n]*--wall-static-ratio 3 --eta 0.5 "
                     FAIL_REGULAR_EXPRESSION "impact [^\n]*(--wall-static-ratio|--eta)")
