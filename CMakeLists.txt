# LatentWalk: latent-space control for ANYmal C (Mitchell et al., IROS 2020).
# One project, one target per folder; dependencies point app -> widgets -> render -> planner.
cmake_minimum_required(VERSION 3.25)
project(LatentWalk VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LATENTWALK_WERROR "Treat warnings as errors (CI)" OFF)
option(LATENTWALK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LATENTWALK_PYTHON "Build the Python module (pybind11, python3-numpy) into build/python/" ON)
option(LATENTWALK_FUZZ "Build the libFuzzer targets (clang; checksums are skipped in this build)" OFF)

add_library(latentwalk_warnings INTERFACE)
# GCC 12 at -O3 reports false stringop/restrict/array-bounds warnings inside libstdc++
# (std::string and std::vector inlining, GCC bug 105329) and maybe-uninitialized inside the
# AVX-512 intrinsics Eigen uses: those stay warnings only.
target_compile_options(latentwalk_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
  $<$<BOOL:${LATENTWALK_WERROR}>:-Werror -Wno-error=stringop-overflow -Wno-error=restrict -Wno-error=array-bounds -Wno-error=maybe-uninitialized>)
# setup.sh and .ci/run build in unity mode (CMAKE_UNITY_BUILD=ON: a target's sources compiled in
# batches of 8, its headers parsed once per batch; a fresh build takes about half the time). In a
# batch every .cpp is an included file, so GCC's warning on anonymous-namespace members of types
# that could be shared between files fires on what is private to one file: it is off there.
if(CMAKE_UNITY_BUILD)
  target_compile_options(latentwalk_warnings INTERFACE -Wno-subobject-linkage)
endif()
if(LATENTWALK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(LATENTWALK_FUZZING)
endif()
if(LATENTWALK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3 -march=x86-64-v3)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# MuJoCo 2.2.2 (libmujoco-dev): its CMake package names /usr/include/libqhull_r/, which Debian
# does not ship with it, so the library is found by hand.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(latentwalk_mujoco INTERFACE)
target_include_directories(latentwalk_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(latentwalk_mujoco INTERFACE ${MUJOCO_LIBRARY})

# Where the project's own data lives; the binaries look here for assets and the robot.
set(LATENTWALK_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(planner)
add_subdirectory(render)
add_subdirectory(widgets)
add_subdirectory(app)

include(CTest)
if(LATENTWALK_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()
