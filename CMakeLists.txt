cmake_minimum_required(VERSION 3.20)
project(aeromol VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEROMOL_NATIVE "Compile with -march=native" OFF)
option(AEROMOL_OPENMP "Share the residual and vector operations among threads (OpenMP)" ON)
option(AEROMOL_SANITIZE "Build with AddressSanitizer and UBSan (for tests)" OFF)

add_compile_options(-Wall -Wextra)
if(AEROMOL_NATIVE)
  add_compile_options(-march=native)
endif()
if(AEROMOL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUNDIALS 6.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
if(AEROMOL_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  set(AEROMOL_OPENMP_TARGET OpenMP::OpenMP_CXX)
endif()
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)

# The solver: one static library per folder (docs/layout.md), each linked only to the layers below
#   app -> analysis -> coupling -> flow, motion, io -> time, mesh, structure -> base
# so a call that reaches up a layer fails to link. aeromol_lib is the whole solver for programs.
add_library(aeromol_base INTERFACE)
target_include_directories(aeromol_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Each layer is also linked whole into a small program with only its declared dependencies: a
# symbol of a higher layer used from it is an undefined reference there, and the build fails.
function(aeromol_layer name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(aeromol_${name} STATIC ${sources})
  target_link_libraries(aeromol_${name} PUBLIC aeromol_base ${ARGN})
  add_executable(aeromol_layer_check_${name} tests/layer_check.cpp)
  target_link_libraries(aeromol_layer_check_${name} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,aeromol_${name}>")
  set_target_properties(aeromol_layer_check_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/layer_check)
endfunction()
aeromol_layer(mesh fmt::fmt)
aeromol_layer(structure Eigen3::Eigen fmt::fmt)
aeromol_layer(time Eigen3::Eigen fmt::fmt
  SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::kinsol_shared SUNDIALS::ida_shared
  SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
  SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspgmr_shared ${KLU_LIBRARY} ${AEROMOL_OPENMP_TARGET})
target_include_directories(aeromol_time PUBLIC ${KLU_INCLUDE_DIR})
aeromol_layer(flow aeromol_mesh aeromol_time)
aeromol_layer(motion aeromol_mesh Eigen3::Eigen)
aeromol_layer(io aeromol_mesh PkgConfig::TOMLPP nlohmann_json::nlohmann_json fmt::fmt)
aeromol_layer(coupling aeromol_flow aeromol_motion aeromol_io aeromol_structure)
aeromol_layer(analysis aeromol_coupling PkgConfig::FFTW)
# The code version that checkpoints record: the project version and, in a git checkout, the commit.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE AEROMOL_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(AEROMOL_VERSION_TEXT "${PROJECT_VERSION}")
if(AEROMOL_COMMIT)
  set(AEROMOL_VERSION_TEXT "${PROJECT_VERSION}-${AEROMOL_COMMIT}")
endif()
target_compile_definitions(aeromol_analysis PRIVATE AEROMOL_DEFAULT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/airfoils"
                           AEROMOL_VERSION="${AEROMOL_VERSION_TEXT}")
add_library(aeromol_lib INTERFACE)
target_link_libraries(aeromol_lib INTERFACE aeromol_analysis)

file(GLOB AEROMOL_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(aeromol ${AEROMOL_APP_SOURCES})
target_link_libraries(aeromol PRIVATE aeromol_lib CLI11::CLI11)
set_target_properties(aeromol PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(aeromol_bench verification/bench/bench_steady.cpp)
target_link_libraries(aeromol_bench PRIVATE aeromol_lib)
target_compile_definitions(aeromol_bench PRIVATE AEROMOL_DEFAULT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/airfoils")

enable_testing()
add_subdirectory(tests)
add_subdirectory(verification)
add_executable(aeromol_bench_aeroelastic verification/bench/bench_aeroelastic.cpp)
target_link_libraries(aeromol_bench_aeroelastic PRIVATE aeromol_lib)
target_compile_definitions(aeromol_bench_aeroelastic PRIVATE AEROMOL_DEFAULT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/airfoils")
add_executable(aeromol_bench_coupled_jacobian verification/bench/bench_coupled_jacobian.cpp)
target_link_libraries(aeromol_bench_coupled_jacobian PRIVATE aeromol_lib)
target_compile_definitions(aeromol_bench_coupled_jacobian PRIVATE AEROMOL_DEFAULT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/airfoils")
add_executable(aeromol_bench_unsteady verification/bench/bench_unsteady.cpp)
target_link_libraries(aeromol_bench_unsteady PRIVATE aeromol_lib)
target_compile_definitions(aeromol_bench_unsteady PRIVATE AEROMOL_DEFAULT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/airfoils")
