# One Boost.Test executable per test file, in a folder per module (tests/<module>/test_<name>.cpp,
# mirroring src/). Label "fast" runs in CI; "verification" are long runs.
function(aeromol_test src)
  get_filename_component(stem ${src} NAME_WE)
  string(REPLACE "test_" "" name ${stem})
  add_executable(test_${name} ${src})
  target_link_libraries(test_${name} PRIVATE aeromol_lib Boost::unit_test_framework)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE BOOST_TEST_DYN_LINK)
  add_test(NAME ${name} COMMAND test_${name})
  # One thread per test: ctest -j2 already runs two tests on the two cores.
  set_tests_properties(${name} PROPERTIES LABELS fast
    ENVIRONMENT "AEROMOL_BIN=$<TARGET_FILE:aeromol>;AEROMOL_SOURCE=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
endfunction()

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(src ${test_sources})
  aeromol_test(${src})
endforeach()

# docs/case-reference.md must be what the schema renders.
add_test(NAME docs_case_reference
  COMMAND ${CMAKE_COMMAND} -DAEROMOL=$<TARGET_FILE:aeromol> -DDOC=${PROJECT_SOURCE_DIR}/docs/case-reference.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/case-reference.md -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_keys.cmake)
set_tests_properties(docs_case_reference PROPERTIES LABELS fast)

# Bit-for-bit guard of refactors (tests/bitwise/README.md): reference outputs of every analysis.
add_test(NAME bitwise COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bitwise/check.sh $<TARGET_FILE:aeromol>
         ${CMAKE_CURRENT_BINARY_DIR}/bitwise_out)
set_tests_properties(bitwise PROPERTIES LABELS fast TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1")

# The fuzz loops 20 times longer on other seeds (label verification; run it in the sanitizer
# build: ctest --test-dir build-sanitize -R fuzz_long).
add_test(NAME fuzz_long COMMAND test_fuzz)
set_tests_properties(fuzz_long PROPERTIES LABELS verification TIMEOUT 3600
  ENVIRONMENT "AEROMOL_SOURCE=${PROJECT_SOURCE_DIR};AEROMOL_FUZZ_SCALE=20;OMP_NUM_THREADS=1")
