cmake_minimum_required(VERSION 3.20)
project(clearstep VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Plan and certify humanoid step-over motions")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the clearstep libraries as shared libraries" ON)
option(CLEARSTEP_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(CLEARSTEP_BUILD_TESTS "Build the tests" ON)
option(CLEARSTEP_BUILD_TOOLS "Build the model generator and other tools" ON)
option(CLEARSTEP_FUZZ "Build the libFuzzer targets (tests/fuzz; clang only): every target is \
built with -fsanitize=fuzzer-no-link,address,undefined" OFF)
if(CLEARSTEP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CLEARSTEP_FUZZ=ON needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
# urdfdom's XML parser, used directly by the URDF loader to screen attributes before urdfdom.
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
find_package(CGAL REQUIRED)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Compile options shared by every clearstep target.
add_library(clearstep_warnings INTERFACE)
target_compile_options(clearstep_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<BOOL:${CLEARSTEP_WERROR}>:-Werror>)

# -O3 in the optimized configurations for the libraries whose inner loops plan() runs (forward
# kinematics, the leg IK, the sagittal and self-clearance checks): about 7 % fewer instructions
# per plan() than -O2, with the same floating-point results (no FMA contraction on the default
# x86-64 target, no reassociation without -ffast-math). It comes after CMAKE_CXX_FLAGS_<CONFIG>
# on the command line, so it wins over their -O2.
add_library(clearstep_optimize INTERFACE)
target_compile_options(clearstep_optimize INTERFACE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)

# Where the bundled data lives, for the command line's defaults and the tests.
set(CLEARSTEP_SOURCE_MESHES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/meshes")
set(CLEARSTEP_INSTALL_MESHES_DIR "${CMAKE_INSTALL_FULL_DATADIR}/clearstep/meshes")
set(CLEARSTEP_MESHES_RELDIR "${CMAKE_INSTALL_DATADIR}/clearstep/meshes")

add_subdirectory(geometry)
add_subdirectory(planner)
add_subdirectory(verify)
add_subdirectory(reports)

install(DIRECTORY meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/clearstep/meshes)

install(EXPORT clearstepTargets NAMESPACE clearstep::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clearstep)
configure_package_config_file(clearstepConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/clearstepConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clearstep
  PATH_VARS CLEARSTEP_MESHES_RELDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/clearstepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/clearstepConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/clearstepConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clearstep)

if(CLEARSTEP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CLEARSTEP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
