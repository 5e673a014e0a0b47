cmake_minimum_required(VERSION 3.20)
project(aeromol VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEROMOL_NATIVE "Compile with -march=native" OFF)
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
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)

# The solver library: one folder per responsibility (see docs/layout.md).
file(GLOB AEROMOL_SOURCES CONFIGURE_DEPENDS
  src/mesh/*.cpp src/structure/*.cpp src/time/*.cpp src/motion/*.cpp src/flow/*.cpp src/io/*.cpp src/coupling/*.cpp src/analysis/*.cpp)
add_library(aeromol_lib ${AEROMOL_SOURCES})
target_include_directories(aeromol_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${KLU_INCLUDE_DIR})
target_compile_definitions(aeromol_lib PRIVATE AEROMOL_DEFAULT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/airfoils")
target_link_libraries(aeromol_lib PUBLIC
  SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::kinsol_shared SUNDIALS::ida_shared
  SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
  SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspgmr_shared
  ${KLU_LIBRARY} Eigen3::Eigen PkgConfig::TOMLPP PkgConfig::FFTW fmt::fmt nlohmann_json::nlohmann_json)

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
