# SPDX-License-Identifier: MIT
# Bad input to the programs: one-line error naming the value and the limit, non-zero exit, nothing left behind.
# Included by tests/CMakeLists.txt. Each command runs in a fresh temporary folder (expect_error.sh), @TMP@ in its
# arguments, removed when the test passes.
set(E ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
function(cli_error name regex)
  add_test(NAME cli_${name} COMMAND ${E} ${name} "${regex}" -- ${ARGN})
endfunction()
cli_error(bounce_restitution "restitution coefficient 1.5 must be in \\(0, 1\\]"
          $<TARGET_FILE:BouncingBall> --restitution 1.5 --out @TMP@/bounce_restitution)
cli_error(impact_v0 "--v0 -3 m/s is out of range; allowed: \\[0, 100\\] m/s"
          $<TARGET_FILE:impact> --v0 -3 --out @TMP@/impact_v0)
cli_error(impact_missing_restart "cannot open '.*nonexistent.restart'"
          $<TARGET_FILE:impact> --from @TMP@/nonexistent.restart --out @TMP@/impact_missing_restart)
cli_error(impact_corrupt_restart "is corrupt|truncated"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/truncated.restart --out @TMP@/impact_corrupt_restart)
cli_error(impact_time_step "exceeds the stability limit"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --time-step-factor 0.9
          --out @TMP@/impact_time_step)
# no grain beneath the impact point (the tiny bed's centre): the projectile's centre is placed r_p + --placement-gap
# above the base (5.1 mm; 2.1 mm with r_p = 2 mm), read from the refusal of a release height just below it
cli_error(impact_place_on_base "centre would be placed at z = 0.0051 m, above its release height h0 = 0.00509 m \\(0.0001 m above the base beneath it\\)"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --h0 0.00509 --rest-window 1e-5
          --out @TMP@/impact_place_on_base)
cli_error(impact_place_radius "centre would be placed at z = 0.0021 m, above its release height h0 = 0.00209 m"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --projectile-radius 0.002
          --h0 0.00209 --rest-window 1e-5 --out @TMP@/impact_place_radius)
cli_error(fill_option "unrecognised option '--bogus'"
          $<TARGET_FILE:fill> --bogus 3 --out @TMP@/fill_option)
cli_error(fill_radius "--r-min -0.001 m is out of range; it must be > 0"
          $<TARGET_FILE:fill> --r-min -0.001 --out @TMP@/fill_radius)
# a bed file's grain beyond a side wall by more than its radius
cli_error(impact_bed_outside "bed file '.*outside-bed.txt': grain 2 at \\(0.2, 0.08, 0.01\\) m lies outside the box"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/outside-bed.txt --out @TMP@/impact_bed_outside)
# a restart keeps its species: --damping is for a bed file only
cli_error(impact_damping_restart "--damping applies to an 'x y z r' bed file; the restart file '.*' keeps its species' damping"
          $<TARGET_FILE:impact> --damping reduced-mass --out @TMP@/impact_damping_restart)
cli_error(release_mass "--wall-mass 0 kg is out of range; allowed: \\[0.001, 1000\\] kg"
          $<TARGET_FILE:release> --wall-mass 0 --out @TMP@/release_mass)
cli_error(release_static_ratio "--wall-static-ratio 0.5 is out of range; allowed: \\[1, 1000\\]$"
          $<TARGET_FILE:release> --wall-static-ratio 0.5 --out @TMP@/release_static_ratio)
# a released bed keeps the static ratio its wall was released with (data/released-3.4914.restart: the scene's 1)
cli_error(impact_static_ratio_released "released with a wall static friction ratio 1; --wall-static-ratio 3 differs"
          $<TARGET_FILE:impact> --wall-static-ratio 3 --out @TMP@/impact_static_ratio_released)
cli_error(sweep_static_ratio "--wall-static-ratio 0.5 is out of range; allowed: \\[1, 1000\\]$"
          python3 ${PROJECT_SOURCE_DIR}/drivers/sweep.py reduced --wall-static-ratio 0.5 --out @TMP@/sweep_static_ratio)
cli_error(release_resume_missing "cannot open restart file '.*release_resume_missing/release.restart'"
          $<TARGET_FILE:release> --resume --out @TMP@/release_resume_missing)
cli_error(release_time_step "time step 4.95e-05 s exceeds the stability limit"
          $<TARGET_FILE:release> --time-step-factor 0.9 --out @TMP@/release_time_step)
cli_error(impact_simd "unknown SIMD variant 'neon' \\(auto, avx512, avx2, sse2\\)"
          ${CMAKE_COMMAND} -E env DPM_SIMD=neon $<TARGET_FILE:impact>
          --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --out @TMP@/impact_simd)
cli_error(bench_threads "number of threads 0 is out of range; allowed: \\[1, 256\\]"
          $<TARGET_FILE:bench> --threads 0 --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt)
# more threads than the OpenMP runtime may start: before, the passes silently did only the first threads' blocks
cli_error(impact_thread_limit "number of threads 2 is out of range; allowed: \\[1, 1\\] \\(the OpenMP thread limit, OMP_THREAD_LIMIT\\)"
          ${CMAKE_COMMAND} -E env OMP_THREAD_LIMIT=1 $<TARGET_FILE:impact> --threads 2
          --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --out @TMP@/impact_thread_limit)
cli_error(impact_adapt_threads "DPM_ADAPT_THREADS='yes' must be 0 \\(every thread at every step\\) or 1 \\(the default\\)"
          ${CMAKE_COMMAND} -E env DPM_ADAPT_THREADS=yes $<TARGET_FILE:impact> --threads 2
          --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --out @TMP@/impact_adapt_threads)
cli_error(prepare_drop "--base-drop 0.05 m is out of range; allowed: \\[0, 0.01\\] m"
          $<TARGET_FILE:prepare> --base-drop 0.05 --out @TMP@/prepare_drop)
cli_error(prepare_not_restart "is not a restart file of fill"
          $<TARGET_FILE:prepare> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --out @TMP@/prepare_not_restart)
# A write that fails (DPM_FAIL_OUTPUT=<name>: every write to that output fails as on a full disk) at each of an
# impact's outputs (a short impact on the shipped bed, slow enough that no overlap warning joins the error line): the
# run removes the files it had already finished, so nothing is left
foreach(output impact.fstat impact.ene impact.log impact.data impact.restart summary.json impact.ini)
  # test and folder names without the output's name (DPM_FAIL_OUTPUT matches any part of the path)
  string(REPLACE "." "_" tag ${output})
  cli_error(impact_write_${tag} "cannot write output file .*/out/${output}.*: No space left on device"
            ${CMAKE_COMMAND} -E env DPM_FAIL_OUTPUT=${output} $<TARGET_FILE:impact> --data-every 1000 --threads 1
            --from ${PROJECT_SOURCE_DIR}/data/released-3.4914.restart --v0 3 --rest-window 0.001 --after-peak 0.0005
            --out @TMP@/out)
endforeach()
# --save-count sets the three files together: a separate count beside it is refused, not silently overridden
cli_error(impact_save_count_mix "--save-count 10 sets .data, .fstat and .ene together; give it or --data-every/--fstat-every, not both"
          $<TARGET_FILE:impact> --save-count 10 --fstat-every 5 --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt
          --out @TMP@/impact_save_count_mix)
# Not bad input, but beside the impact's outputs above: --fstat-pairs (each pair twice, walls once, against the
# contacts of the .data frame), --save-count's frames in step, deltat's sign, impact.restart and --no-restart.
add_test(NAME impact_outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/impact_outputs.sh $<TARGET_FILE:impact>
         ${PROJECT_SOURCE_DIR}/data/released-3.4914.restart)
set_tests_properties(impact_outputs PROPERTIES TIMEOUT 120)
cli_error(release_write_checkpoint "cannot write output file .*release.restart.*: No space left on device"
          ${CMAKE_COMMAND} -E env DPM_FAIL_OUTPUT=release.restart $<TARGET_FILE:release>
          --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --out @TMP@/release_write_checkpoint)
# a negative count is refused, not wrapped to 4294967295
cli_error(impact_negative_count "--fstat-every -1 is out of range; it must be a whole number >= 0"
          $<TARGET_FILE:impact> --fstat-every -1 --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt
          --out @TMP@/impact_negative_count)
cli_error(release_negative_count "--check-every -5 is out of range; it must be a whole number >= 0"
          $<TARGET_FILE:release> --check-every -5 --out @TMP@/release_negative_count)
# inputs that are not regular files: refused at once, not read as empty or forever
cli_error(impact_config_folder "config file '.*' is not a regular file"
          $<TARGET_FILE:impact> --config ${CMAKE_CURRENT_SOURCE_DIR}/data --out @TMP@/impact_config_folder)
cli_error(impact_from_device "cannot read bed or restart file '/dev/zero': not a regular file"
          $<TARGET_FILE:impact> --from /dev/zero --out @TMP@/impact_from_device)
cli_error(analyse_device "cannot read .* '/dev/zero': not a regular file" $<TARGET_FILE:analyse> reduce /dev/zero)
# analyse export: a missing input, a file that is not our restart (a bed file, MercuryDPM's own restart), a format
# it does not write; no output file either way
cli_error(analyse_export_missing "cannot open restart file '.*nonexistent.restart'"
          $<TARGET_FILE:analyse> export @TMP@/nonexistent.restart --format mercurydpm --out @TMP@/out.restart)
cli_error(analyse_export_not_restart "restart file '.*tiny-bed.txt' is truncated or not a restart file of this code"
          $<TARGET_FILE:analyse> export ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --format mercurydpm
          --out @TMP@/out.restart)
cli_error(analyse_export_mercury_input "restart file '.*NewtonsCradleSelfTest.restart' is truncated or not a restart file of this code"
          $<TARGET_FILE:analyse> export ${CMAKE_CURRENT_SOURCE_DIR}/data/mercurydpm/NewtonsCradleSelfTest.restart
          --format mercurydpm --out @TMP@/out.restart)
cli_error(analyse_export_format "--format 'liggghts' is unknown; the formats: mercurydpm"
          $<TARGET_FILE:analyse> export ${PROJECT_SOURCE_DIR}/data/released-3.4914.restart --format liggghts
          --out @TMP@/out.restart)
# an output folder that cannot be made (even root cannot write into /proc)
cli_error(impact_folder_unwritable "cannot create output directory '/proc/dpm-impact-out'"
          $<TARGET_FILE:impact> --from ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-bed.txt --out /proc/dpm-impact-out)
