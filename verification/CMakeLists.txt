# Long verification runs (CTest label "verification"): ctest --test-dir build -L verification
find_program(SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SYSTEM_PYTHON)
  find_program(SYSTEM_PYTHON python3)
endif()
set(VOUT ${CMAKE_BINARY_DIR}/verification)

add_test(NAME verification_steady_naca0012
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/steady_naca0012/check.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/steady_naca0012)
add_test(NAME verification_grid_convergence
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/grid_convergence/run.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/grid_convergence)
add_executable(aeromol_verify_invariants invariants/verify_invariants.cpp)
target_link_libraries(aeromol_verify_invariants PRIVATE aeromol_lib)
target_compile_definitions(aeromol_verify_invariants PRIVATE
  AEROMOL_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/models/airfoils")
add_test(NAME verification_invariants
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/invariants/plot.py
          $<TARGET_FILE:aeromol_verify_invariants> ${VOUT}/invariants)
set_tests_properties(verification_steady_naca0012 verification_grid_convergence verification_invariants
  PROPERTIES LABELS verification TIMEOUT 3600)

add_executable(aeromol_fig1_plunge deforming_mesh/fig1_plunge.cpp)
target_link_libraries(aeromol_fig1_plunge PRIVATE aeromol_lib)
target_compile_definitions(aeromol_fig1_plunge PRIVATE AEROMOL_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/models/airfoils")
add_test(NAME verification_fig1_deforming_mesh
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/deforming_mesh/plot_fig1.py
          $<TARGET_FILE:aeromol_fig1_plunge> ${VOUT}/deforming_mesh)
set_tests_properties(verification_fig1_deforming_mesh PROPERTIES LABELS verification)

add_executable(aeromol_verify_gcl gcl/verify_gcl.cpp)
target_link_libraries(aeromol_verify_gcl PRIVATE aeromol_lib)
target_compile_definitions(aeromol_verify_gcl PRIVATE AEROMOL_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/models/airfoils")
add_test(NAME verification_gcl
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gcl/plot.py $<TARGET_FILE:aeromol_verify_gcl> ${VOUT}/gcl)
set_tests_properties(verification_gcl PROPERTIES LABELS verification TIMEOUT 3600)

# Time-step convergence of the coupled problem: partitioned vs monolithic (docs/monolithic.md).
add_test(NAME verification_coupled_convergence
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/coupled/run.py $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR}
          ${VOUT}/coupled_convergence)
set_tests_properties(verification_coupled_convergence PROPERTIES LABELS verification TIMEOUT 7200)

# Linear flutter against small-amplitude time marching (docs/linear-flutter.md).
add_test(NAME verification_linear_flutter
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/run.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter)
set_tests_properties(verification_linear_flutter PROPERTIES LABELS verification TIMEOUT 5400)

# The p-k and g methods on GAF tables alone (flutter.gaf_tables): the linear analysis' own table
# read back, coarser samplings of it, the pulse runs' tables of Fig. 4 (issue 15 item 4).
add_test(NAME verification_linear_flutter_gaf_tables
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/gaf_tables.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_gaf_tables)
set_tests_properties(verification_linear_flutter_gaf_tables PROPERTIES LABELS verification TIMEOUT 3600)

# Flutter sensitivities against finite differences of whole analyses (docs/linear-flutter.md).
add_test(NAME verification_flutter_sensitivity
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/flutter_sensitivity/run.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/flutter_sensitivity)
set_tests_properties(verification_flutter_sensitivity PROPERTIES LABELS verification TIMEOUT 3600)

# Linear flutter against the far-field distance and on nested meshes (issue 15 item 6), and the
# linear frequency-domain GAFs against Fig. 4's harmonic and pulse runs (item 2).
add_test(NAME verification_linear_flutter_far_field
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field 159 49 --distances 15,20,30,50)
add_test(NAME verification_linear_flutter_far_field_point_vortex
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_point_vortex 159 49
          --distances 15,20,30,50 --far-field point-vortex)
# The same with the shed wake kept resolved out to the outflow (mesh.wake_max_spacing = 1 chord),
# drawn beside the plain geometric wake of the first test's reference.
add_test(NAME verification_linear_flutter_far_field_wake
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_wake 159 49
          --distances 15,20,30,50 --wake-max-spacing 1
          --compare ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/reference/far_field_159x49.csv)
# The same with the outer field resolved (outward steps <= 1 chord) and a sponge layer in the outer
# half of every domain (scheme.sponge_length = D/2), drawn beside the capped meshes without one
# (about 2.5 h on one core; 100 chords alone 36 min).
add_test(NAME verification_linear_flutter_far_field_sponge
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_sponge 159 49
          --distances 15,20,25,30,35,40,45,50,60,70,80,100 --normal-max-spacing 1 --sponge-fraction 0.5
          --compare ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/reference/far_field_capped_159x49.csv)
set_tests_properties(verification_linear_flutter_far_field_sponge PROPERTIES LABELS verification TIMEOUT 14400)
# The same layer from 100 to 400 chords, by the iterative path (GMRES and the greedy basis; the
# 100-chord point equals the direct path's to 1e-7), drawn beside the direct path's 15-100 chords.
add_test(NAME verification_linear_flutter_far_field_sponge_large
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_sponge_large 159 49
          --distances 100,150,200,300,400 --normal-max-spacing 1 --sponge-fraction 0.5 --linear-solver iterative
          --qbar-range 0.35,0.55
          --compare ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/reference/far_field_sponge_159x49.csv)
set_tests_properties(verification_linear_flutter_far_field_sponge_large PROPERTIES LABELS verification TIMEOUT 10800)
# The linear mode-1 eigenvalue at Qbar 0.5 against time marching with the far field at 100 chords
# (item 6's second time-marching check; the first is at 20 chords), from the committed transient
# (with --run it reruns the analysis and the 3000-step transient, about 25 min on one core).
add_test(NAME verification_linear_flutter_far_field_time_marching
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field_time_marching.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_time_marching)
set_tests_properties(verification_linear_flutter_far_field_time_marching PROPERTIES LABELS verification TIMEOUT 600)
add_test(NAME verification_linear_flutter_far_field_capped_time_marching
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field_time_marching.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_capped_time_marching
          --domain capped30)
set_tests_properties(verification_linear_flutter_far_field_capped_time_marching PROPERTIES LABELS verification TIMEOUT 600)
# The same on that domain with a sponge layer in its outer 15 chords (scheme.sponge_length).
add_test(NAME verification_linear_flutter_far_field_sponge_time_marching
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field_time_marching.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_sponge_time_marching
          --domain sponge30)
set_tests_properties(verification_linear_flutter_far_field_sponge_time_marching PROPERTIES LABELS verification TIMEOUT 600)
# At 200 chords with a sponge in the outer 100, where Qbar_f has settled in the far-field distance
# (with --run: the iterative analysis, 2 min, and the 3000-step transient, 27 min on one core).
add_test(NAME verification_linear_flutter_far_field_sponge200_time_marching
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field_time_marching.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_sponge200_time_marching
          --domain sponge200)
set_tests_properties(verification_linear_flutter_far_field_sponge200_time_marching PROPERTIES LABELS verification TIMEOUT 600)
# The steady lift against the far-field distance with and without the point vortex (issue 14 item 2).
add_test(NAME verification_point_vortex_lift
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/point_vortex_lift.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/point_vortex_lift)
set_tests_properties(verification_point_vortex_lift PROPERTIES LABELS verification TIMEOUT 1800)
# The transonic dip of Isogai Case A on the NACA 64A010 (issue 15 item 7).
add_test(NAME verification_linear_flutter_boundary
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/boundary.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_boundary)
add_test(NAME verification_linear_flutter_boundary_0012
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/boundary.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_boundary_0012
          --case models/isogai_case_a.toml)
add_test(NAME verification_linear_flutter_mesh
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/mesh_convergence.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_mesh)
# The same nested family on the 200-chord domain with the sponge (reference
# linear_flutter/reference/mesh_convergence_D200.*; about 10 min on one core).
add_test(NAME verification_linear_flutter_mesh_200
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/mesh_convergence.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_mesh_200 --domain200)
# One mesh direction refined at a time on the 200-chord domain (chordwise points, normal
# distribution, outward step cap), each against the base 159x237 (issue 15 item 6).
add_test(NAME verification_linear_flutter_separated_200
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/separated_refinement.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_separated_200)
set_tests_properties(verification_linear_flutter_separated_200 PROPERTIES LABELS verification TIMEOUT 14400)
# The leading edge's first cells (0.004 ... 0.0005 over its first 0.1 chord) on 159 and 321 points,
# mirror against curvature-corrected wall, 200 chords (issue 15 item 6; about 100 min, one member at a time).
add_test(NAME verification_linear_flutter_leading_edge
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/leading_edge.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_leading_edge)
set_tests_properties(verification_linear_flutter_leading_edge PROPERTIES LABELS verification TIMEOUT 14400)
add_test(NAME verification_linear_flutter_surface_points
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/surface_points.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_surface_points)
set_tests_properties(verification_linear_flutter_surface_points PROPERTIES LABELS verification TIMEOUT 14400)
add_test(NAME verification_linear_flutter_limiter_epsilon
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/limiter_epsilon.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_limiter_epsilon)
set_tests_properties(verification_linear_flutter_limiter_epsilon PROPERTIES LABELS verification TIMEOUT 14400)
add_test(NAME verification_gaf_linear
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gaf/compare_linear.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/gaf_linear)
set_tests_properties(verification_linear_flutter_far_field verification_linear_flutter_far_field_point_vortex
  verification_linear_flutter_far_field_wake
  verification_linear_flutter_boundary verification_linear_flutter_boundary_0012
  verification_linear_flutter_mesh verification_linear_flutter_mesh_200 verification_gaf_linear
  PROPERTIES LABELS verification TIMEOUT 7200)

# The AGARD 445.6 wing (issue 14): the C-H mesh against the planform and the FE points (Figs. 8, 12).
add_test(NAME verification_wing_mesh
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/mesh.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_mesh)
set_tests_properties(verification_wing_mesh PROPERTIES LABELS verification TIMEOUT 600)
# The four finite-element modes on the wing's wall (Figs. 10, 11).
add_test(NAME verification_wing_modes
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/modes.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_modes)
set_tests_properties(verification_wing_modes PROPERTIES LABELS verification TIMEOUT 600)
# The wing's modal model with the air taken away: the four structural frequencies (issue 14 item 4).
add_test(NAME verification_wing_wind_off
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/wind_off.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_wind_off)
set_tests_properties(verification_wing_wind_off PROPERTIES LABELS verification TIMEOUT 3600)
# Wing transients and flutter from a Q/Q_exp sweep (Figs. 13, 14): the committed coarse-mesh sweep,
# re-identified and plotted (with --run it reruns the sweep, about 30 min per point).
add_test(NAME verification_wing_transients
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/transients.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_transients)
set_tests_properties(verification_wing_transients PROPERTIES LABELS verification TIMEOUT 600)
# The wing's coupling schemes side by side: STM against monolithic IMEX on the coarse mesh, from
# the committed sweeps (with --run it reruns both, about 10 and 20 min per point on one core).
add_test(NAME verification_wing_coupling
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/coupling.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_coupling)
set_tests_properties(verification_wing_coupling PROPERTIES LABELS verification TIMEOUT 600)
# The paper-mesh transient at the linear flutter point (M 0.901): identified from the committed
# history, damping within 2e-4 omega_alpha of zero and frequency within 0.2 % of the linear one.
add_test(NAME verification_wing_at_flutter_point
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/at_flutter_point.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_at_flutter_point)
set_tests_properties(verification_wing_at_flutter_point PROPERTIES LABELS verification TIMEOUT 600)
# The wing's linearized flutter against time marching (M 0.901 sweep, M 0.678 at the linear point)
# and the flutter boundary over Mach, from the committed results (with --run it reruns the
# M 0.901 analysis on the coarse mesh, about 10 min).
add_test(NAME verification_wing_linear_flutter
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wing/linear_flutter.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/wing_linear_flutter)
set_tests_properties(verification_wing_linear_flutter PROPERTIES LABELS verification TIMEOUT 1800)
# Issue 13 item 10: the Isogai transient on 159x49 with the scheme, integrator, flux, limiter and
# far-field combinations not in docs/reliability.md's first table (about 25 min on 2 cores).
add_test(NAME verification_robustness_transients
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robustness/transients.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/robustness_transients)
set_tests_properties(verification_robustness_transients PROPERTIES LABELS verification TIMEOUT 7200)

# Paper Table 1 on the resolved case (issue 15 item 6, session 36): about 1.5 h on two cores.
add_test(NAME verification_linear_flutter_far_field_resolved
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/linear_flutter/far_field_resolved.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/linear_flutter_far_field_resolved)
set_tests_properties(verification_linear_flutter_far_field_resolved PROPERTIES LABELS verification TIMEOUT 21600)
add_test(NAME verification_aeroelastic_resolved_case
  COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/aeroelastic/resolved_case.py
          $<TARGET_FILE:aeromol> ${PROJECT_SOURCE_DIR} ${VOUT}/aeroelastic_resolved_case)
set_tests_properties(verification_aeroelastic_resolved_case PROPERTIES LABELS verification TIMEOUT 14400)
