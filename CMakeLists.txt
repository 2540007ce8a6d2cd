cmake_minimum_required(VERSION 3.22)
project(uneven VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default, not a forced value: -DCMAKE_BUILD_TYPE=... always wins.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UNEVEN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UNEVEN_BUILD_BENCHMARKS "Build the benchmark programs (bench_frontend, bench_planner)" ON)
option(UNEVEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UNEVEN_FUZZ "Build the libFuzzer harnesses (clang; instruments every library)" OFF)

# Warnings live on an interface target so that nothing overwrites CMAKE_CXX_FLAGS.
add_library(uneven_warnings INTERFACE)
target_compile_options(uneven_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(UNEVEN_SANITIZE)
  target_compile_options(uneven_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(uneven_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(UNEVEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UNEVEN_FUZZ needs clang: CXX=clang++ CC=clang cmake -DUNEVEN_FUZZ=ON ...")
  endif()
  target_compile_options(uneven_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                   -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(uneven_warnings INTERFACE -fsanitize=address,undefined)
endif()

# --- Third-party packages (Debian 12). See README "Dependencies" and ../shared/STACK.md. ---
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenMP)  # before PCL: PCL prepends its own FindOpenMP
# PCL drags in VTK (and with it MPI) unless told not to; we only need common/io/filters.
foreach(pkg VTK OpenNI OpenNI2 Pcap libusb ENSENSO davidSDK DSSDK RSSDK RSSDK2)
  set(CMAKE_DISABLE_FIND_PACKAGE_${pkg} ON)
endforeach()
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters)
# OMPL 1.5's CMake package has no imported target and hard-codes Boost paths: use the library
# and headers directly (../shared/STACK.md).
find_package(ompl REQUIRED)
find_package(GDAL 3.6 REQUIRED)
find_library(OMPL_LIBRARY ompl REQUIRED)
# Bullet's double-precision build (../shared/STACK.md: mixing it with the float headers breaks the
# ABI silently); only the tracking module's bullet plant uses it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)

# --- Version and git commit, baked in at configure time. ---
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE UNEVEN_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT UNEVEN_GIT_COMMIT)
  set(UNEVEN_GIT_COMMIT "unknown")
endif()
# Re-configure when the commit moves (HEAD, or the branch it points to), so that a build in an
# existing folder does not stamp results with a stale commit.
execute_process(COMMAND git rev-parse --absolute-git-dir WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE UNEVEN_GIT_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git symbolic-ref -q HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE UNEVEN_GIT_REF OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(UNEVEN_GIT_DIR AND EXISTS "${UNEVEN_GIT_DIR}/HEAD")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${UNEVEN_GIT_DIR}/HEAD")
  if(UNEVEN_GIT_REF AND EXISTS "${UNEVEN_GIT_DIR}/${UNEVEN_GIT_REF}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${UNEVEN_GIT_DIR}/${UNEVEN_GIT_REF}")
  endif()
endif()
configure_file(src/core/version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp @ONLY)

# --- One library per module; dependencies point one way (README "Architecture"). ---
add_library(uneven_core
  src/core/log.cpp
  src/core/files.cpp
  src/core/progress.cpp
  src/core/hash.cpp
  src/core/text.cpp
  src/core/path.cpp
  src/core/trajectory.cpp
  src/core/kinematics.cpp
  src/core/csv.cpp
  src/core/frame.cpp
  src/core/clock.cpp
  src/core/cpus.cpp
  src/core/install.cpp
  ${CMAKE_BINARY_DIR}/generated/version.cpp)
target_include_directories(uneven_core PUBLIC include)
target_link_libraries(uneven_core PUBLIC Eigen3::Eigen PRIVATE uneven_warnings spdlog::spdlog
                      ${XXHASH_LIBRARY})
target_include_directories(uneven_core PRIVATE ${XXHASH_INCLUDE_DIR})

add_library(uneven_config
  src/config/config.cpp
  src/config/yaml_loader.cpp
  src/config/schema.cpp
  src/config/scenario.cpp
  src/config/pairs_csv.cpp)
target_link_libraries(uneven_config PUBLIC uneven_core PRIVATE uneven_warnings yaml-cpp)

add_library(uneven_terrain
  src/terrain/cloud_io.cpp
  src/terrain/cloud_layout.cpp
  src/terrain/las_io.cpp
  src/terrain/raster_io.cpp
  src/terrain/preprocess.cpp
  src/terrain/scene_generator.cpp
  src/terrain/surfaces.cpp
  src/terrain/lattice.cpp)
target_link_libraries(uneven_terrain PUBLIC uneven_core uneven_config
                      PRIVATE uneven_warnings pcl_common pcl_io pcl_filters GDAL::GDAL)
target_include_directories(uneven_terrain SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(uneven_terrain PRIVATE ${PCL_DEFINITIONS})

add_library(uneven_mapping
  src/mapping/point_index.cpp
  src/mapping/plane_fit.cpp
  src/mapping/pose_map.cpp
  src/mapping/builder.cpp
  src/mapping/cache.cpp
  src/mapping/query.cpp
  src/mapping/components.cpp
  src/mapping/tiles.cpp
  src/mapping/tile_files.cpp
  src/mapping/obtain.cpp
  src/mapping/surface.cpp
  src/mapping/voxel_surface.cpp)
target_link_libraries(uneven_mapping PUBLIC uneven_core uneven_config uneven_terrain
                      PRIVATE uneven_warnings TBB::tbb)
target_include_directories(uneven_mapping PRIVATE ${XXHASH_INCLUDE_DIR})

add_library(uneven_frontend
  src/frontend/validity.cpp
  src/frontend/dubins.cpp
  src/frontend/ompl_planner.cpp
  src/frontend/xy_guide.cpp
  src/frontend/guide_chain.cpp
  src/frontend/hybrid_astar.cpp
  src/frontend/initial_guess.cpp
  src/frontend/factory.cpp
  src/frontend/surface_astar.cpp
  src/frontend/krusi_search.cpp
  src/frontend/pf_rrt_star.cpp)
target_link_libraries(uneven_frontend PUBLIC uneven_mapping uneven_core uneven_config
                      PRIVATE uneven_warnings ${OMPL_LIBRARY})
target_include_directories(uneven_frontend SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

find_package(NLopt REQUIRED)
add_library(uneven_backend
  src/backend/minco.cpp
  src/backend/problem.cpp
  src/backend/assess.cpp
  src/backend/optimizer.cpp
  src/backend/drivers.cpp
  src/backend/penalty_minco.cpp
  src/backend/offset_graph.cpp
  src/backend/gpr.cpp
  src/backend/nmpc_rollout.cpp)
target_link_libraries(uneven_backend PUBLIC uneven_mapping uneven_core uneven_config
                      PRIVATE uneven_warnings NLopt::nlopt)

add_library(uneven_tracking
  src/tracking/reference.cpp
  src/tracking/simulator.cpp
  src/tracking/plant.cpp
  src/tracking/bullet_plant.cpp
  src/tracking/mpc.cpp
  src/tracking/mpc_qp.cpp
  src/tracking/dense_qp.cpp
  src/tracking/track.cpp)
target_link_libraries(uneven_tracking PUBLIC uneven_mapping uneven_core uneven_config
                      PRIVATE uneven_warnings NLopt::nlopt PkgConfig::BULLET)

# Metrics: the per-pair record, runs.csv/summary.csv and the per-pair output files.
add_library(uneven_metrics src/metrics/record.cpp src/metrics/summary.cpp)
target_link_libraries(uneven_metrics PUBLIC uneven_backend uneven_tracking uneven_mapping uneven_core
                      PRIVATE uneven_warnings)

# Methods: the planning methods of the benchmark, each a composition of stages.
add_library(uneven_methods src/methods/method.cpp src/methods/proposed.cpp src/methods/wang.cpp
            src/methods/krusi.cpp src/methods/putn.cpp)
target_link_libraries(uneven_methods PUBLIC uneven_frontend uneven_backend uneven_mapping
                      uneven_core uneven_config PRIVATE uneven_warnings)

# Pipeline: the world of a scenario, and one pair through every stage.
add_library(uneven_pipeline src/pipeline/world.cpp
            src/pipeline/evaluate.cpp src/pipeline/outputs.cpp src/pipeline/tools.cpp)
target_link_libraries(uneven_pipeline PUBLIC uneven_metrics uneven_methods uneven_frontend
                      uneven_backend uneven_tracking PRIVATE uneven_warnings)

# Bench: batches (tasks, threads, resume, shards, results folder), merge and the check gate.
add_library(uneven_bench src/bench/runner.cpp src/bench/merge.cpp src/bench/report.cpp
  src/bench/folder_text.cpp src/bench/ompl_log.cpp src/bench/signals.cpp src/bench/spawn.cpp
  src/bench/check.cpp src/bench/folder.cpp)
target_link_libraries(uneven_bench PUBLIC uneven_pipeline
                      PRIVATE uneven_warnings yaml-cpp Threads::Threads)
target_compile_definitions(uneven_bench PRIVATE UNEVEN_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")

add_executable(uneven src/cli/main.cpp src/cli/commands.cpp)
# The CLI parses arguments and calls the library: pipeline, bench, config and core only.
target_link_libraries(uneven PRIVATE uneven_bench uneven_pipeline uneven_config uneven_core
                      uneven_warnings CLI11::CLI11 Threads::Threads)
set_target_properties(uneven PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `cmake --install build [--prefix P]`: the tool, its configurations, bundled scenes and plotting
# scripts (scripts/setup.sh installs to /usr/local so that `uneven` is on PATH).
include(GNUInstallDirs)
install(TARGETS uneven RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY configs scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/uneven)
install(PROGRAMS scripts/plot_run.py scripts/plot_mapping.py scripts/compare_runs.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/uneven/scripts)
install(FILES scripts/uneven_files.py DESTINATION ${CMAKE_INSTALL_DATADIR}/uneven/scripts)

if(UNEVEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer harnesses (tests/fuzz/, seed corpora committed beside them; .ci/run runs each 30 s).
if(UNEVEN_FUZZ)
  foreach(target config pairs_csv trajectory_csv cache cloud)
    add_executable(fuzz_${target} tests/fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE uneven_tracking uneven_mapping uneven_config uneven_core
                          uneven_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# Benchmarks, run on demand (scripts/), not part of the test suite.
if(UNEVEN_BUILD_BENCHMARKS)
  add_executable(bench_frontend src/tools/bench_frontend.cpp)
  target_link_libraries(bench_frontend PRIVATE uneven_pipeline uneven_backend uneven_frontend uneven_mapping uneven_config uneven_core
                        uneven_warnings)

  add_executable(bench_planner src/tools/bench_planner.cpp)
  target_link_libraries(bench_planner PRIVATE uneven_pipeline uneven_mapping uneven_config uneven_core
                        uneven_warnings)
endif()
