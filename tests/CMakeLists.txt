find_package(GTest REQUIRED)
include(GoogleTest)

# Shared data (../shared) for conformance tests; CONTRACT.md section 1.
set(UNEVEN_SHARED_DIR_DEFAULT "${CMAKE_SOURCE_DIR}/../shared")

function(uneven_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uneven_tracking uneven_backend uneven_frontend uneven_mapping uneven_terrain uneven_config uneven_core
                        uneven_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    UNEVEN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    UNEVEN_SHARED_DIR_DEFAULT="${UNEVEN_SHARED_DIR_DEFAULT}"
    UNEVEN_BINARY="$<TARGET_FILE:uneven>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${name}")
endfunction()

uneven_test(test_core core/test_text.cpp)
uneven_test(test_config config/test_config.cpp)
uneven_test(test_terrain terrain/test_cloud_io.cpp terrain/test_cloud_layout.cpp terrain/test_scene.cpp
            terrain/test_surfaces.cpp terrain/test_las.cpp terrain/test_raster.cpp)
uneven_test(test_mapping mapping/test_plane_fit.cpp mapping/test_query.cpp mapping/test_cache.cpp
            mapping/test_conformance.cpp mapping/test_tiles.cpp)
uneven_test(test_frontend frontend/test_frontend.cpp frontend/test_xy_grid_nn.cpp
            frontend/test_sampler.cpp frontend/test_ompl_curves.cpp)
target_include_directories(test_frontend PRIVATE ${CMAKE_SOURCE_DIR}/src/frontend)
target_include_directories(test_frontend SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(test_frontend PRIVATE ${OMPL_LIBRARY})
uneven_test(test_backend backend/test_minco.cpp backend/test_problem.cpp backend/test_optimizer.cpp)
target_include_directories(test_backend PRIVATE ${CMAKE_SOURCE_DIR}/src/backend)
uneven_test(test_tracking tracking/test_tracking.cpp tracking/test_plant.cpp
            tracking/test_limits.cpp tracking/test_mpc_qp.cpp)
uneven_test(test_metrics metrics/test_summary.cpp)
target_link_libraries(test_metrics PRIVATE uneven_metrics)
target_include_directories(test_tracking PRIVATE ${CMAKE_SOURCE_DIR}/src)
uneven_test(test_cli cli/test_cli.cpp cli/test_bench_cli.cpp cli/test_bad_input.cpp
            cli/test_frames.cpp cli/test_field.cpp)
uneven_test(test_bench_faults cli/test_bench_faults.cpp cli/test_batches.cpp)
add_dependencies(test_bench_faults uneven)
add_dependencies(test_cli uneven)
target_link_libraries(test_cli PRIVATE uneven_metrics)
uneven_test(test_methods methods/test_wang.cpp methods/test_krusi.cpp methods/test_putn.cpp)
target_link_libraries(test_methods PRIVATE uneven_methods)
