# Google Benchmark suite (docs/performance.md). Timings are never
# tests: ctest only runs each binary briefly (label "benchmark_smoke") so
# that the suite cannot rot.
find_package(benchmark 1.7 REQUIRED)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _fingersmc_bench_config)
set(FINGERSMC_BENCH_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_fingersmc_bench_config}}")
string(STRIP "${FINGERSMC_BENCH_CXX_FLAGS}" FINGERSMC_BENCH_CXX_FLAGS)

# Runs one benchmark binary for a few milliseconds per benchmark: it must
# start, pass its own start-up checks and finish without error.
function(fingersmc_add_benchmark_smoke_test name)
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.002 ${ARGN})
  set_tests_properties(${name}_smoke PROPERTIES LABELS "benchmark_smoke" TIMEOUT 60)
endfunction()

# fingersmc_add_benchmark(name SOURCES ... [LIBS ...] [OPTIONS ...] [SMOKE_ARGS ...])
function(fingersmc_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;OPTIONS;SMOKE_ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE fingersmc::core benchmark::benchmark fingersmc_warnings ${ARG_LIBS})
  target_compile_options(${name} PRIVATE ${ARG_OPTIONS})
  string(REPLACE ";" " " _opts "${ARG_OPTIONS}")
  string(STRIP "${FINGERSMC_BENCH_CXX_FLAGS} ${_opts}" _flags)
  target_compile_definitions(${name} PRIVATE "FINGERSMC_BENCH_CXX_FLAGS=\"${_flags}\"")
  if(FINGERSMC_BUILD_TESTS)
    fingersmc_add_benchmark_smoke_test(${name} ${ARG_SMOKE_ARGS})
  endif()
endfunction()


fingersmc_add_benchmark(fingersmc_bench_core SOURCES bench_core.cpp)

# ---- peers: Pinocchio and MuJoCo on the same finger (optional) -------------
# Off by default: the library and its tests never need them. Install them
# with scripts/install-bench-peers.sh <build dir>, then configure with
# -DFINGERSMC_BENCH_PEERS=ON.
option(FINGERSMC_BENCH_PEERS "Build fingersmc_bench_peers against Pinocchio and MuJoCo" OFF)
set(FINGERSMC_PINOCCHIO_PREFIX "${PROJECT_BINARY_DIR}/peers/pinocchio/cmeel.prefix" CACHE PATH
    "cmeel.prefix folder of the unpacked libpinocchio wheel (headers only are used)")
if(FINGERSMC_BENCH_PEERS)
  set(_peer_sources bench_peers.cpp)
  set(_peer_libs "")
  set(_peer_defs "")
  # Pinocchio: its CMake config needs urdfdom_headers, which the wheel lacks,
  # so use its headers directly with the compile definitions of its
  # header-only target pinocchio::pinocchio_headers (pinocchioTargets.cmake).
  if(EXISTS "${FINGERSMC_PINOCCHIO_PREFIX}/include/pinocchio/multibody.hpp")
    find_package(Boost 1.71 REQUIRED)
    add_library(fingersmc_bench_pinocchio INTERFACE)
    target_include_directories(fingersmc_bench_pinocchio SYSTEM INTERFACE "${FINGERSMC_PINOCCHIO_PREFIX}/include")
    target_compile_definitions(fingersmc_bench_pinocchio INTERFACE
      BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30 BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
      BOOST_FUSION_INVOKE_MAX_ARITY=12)
    target_link_libraries(fingersmc_bench_pinocchio INTERFACE Eigen3::Eigen Boost::boost)
    list(APPEND _peer_sources peer_pinocchio.cpp)
    list(APPEND _peer_libs fingersmc_bench_pinocchio)
    list(APPEND _peer_defs FINGERSMC_BENCH_HAVE_PINOCCHIO)
    message(STATUS "fingersmc_bench_peers: Pinocchio headers from ${FINGERSMC_PINOCCHIO_PREFIX}")
  else()
    message(WARNING "FINGERSMC_BENCH_PEERS: no Pinocchio headers under ${FINGERSMC_PINOCCHIO_PREFIX} "
                    "(run scripts/install-bench-peers.sh); building without Pinocchio")
  endif()
  # MuJoCo: Debian 12's mujoco::mujoco target lists a missing qhull include
  # folder, which CMake rejects; the header and the library suffice.
  find_path(FINGERSMC_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(FINGERSMC_MUJOCO_LIBRARY mujoco)
  if(FINGERSMC_MUJOCO_INCLUDE_DIR AND FINGERSMC_MUJOCO_LIBRARY)
    add_library(fingersmc_bench_mujoco INTERFACE)
    target_include_directories(fingersmc_bench_mujoco SYSTEM INTERFACE "${FINGERSMC_MUJOCO_INCLUDE_DIR}")
    target_link_libraries(fingersmc_bench_mujoco INTERFACE "${FINGERSMC_MUJOCO_LIBRARY}")
    list(APPEND _peer_sources peer_mujoco.cpp)
    list(APPEND _peer_libs fingersmc_bench_mujoco)
    list(APPEND _peer_defs FINGERSMC_BENCH_HAVE_MUJOCO)
    message(STATUS "fingersmc_bench_peers: MuJoCo from ${FINGERSMC_MUJOCO_LIBRARY}")
  else()
    message(WARNING "FINGERSMC_BENCH_PEERS: MuJoCo not found (Debian libmujoco-dev); building without MuJoCo")
  endif()
  if(_peer_defs)
    fingersmc_add_benchmark(fingersmc_bench_peers SOURCES ${_peer_sources} LIBS ${_peer_libs})
    target_compile_definitions(fingersmc_bench_peers PRIVATE ${_peer_defs})
    # Each peer built in must appear once in the JSON's context (and no
    # context key may be refused as a duplicate).
    if(FINGERSMC_BUILD_TESTS)
      set(_peer_expect "")
      foreach(_def IN LISTS _peer_defs)
        string(REPLACE "FINGERSMC_BENCH_HAVE_PINOCCHIO" "Pinocchio" _def "${_def}")
        string(REPLACE "FINGERSMC_BENCH_HAVE_MUJOCO" "MuJoCo" _def "${_def}")
        list(APPEND _peer_expect --expect ${_def})
      endforeach()
      find_program(FINGERSMC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
      add_test(NAME fingersmc_bench_peers_context
        COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_peer_context.py
                $<TARGET_FILE:fingersmc_bench_peers> ${_peer_expect})
      set_tests_properties(fingersmc_bench_peers_context PROPERTIES LABELS "benchmark_smoke" TIMEOUT 300)
    endif()
  endif()
endif()

# ---- the closed loop (needs fingersmc::sim and fingersmc::io) --------------
if(TARGET fingersmc::sim AND TARGET fingersmc::io)
  # The smoke run times the default rate and tolerance only (a few seconds).
  # bench_plain_cvode.cpp is the same loop as a plain CVODE program, and
  # bench_batched_erk.cpp many runs of it in one ARKODE instance: both call
  # SUNDIALS themselves and use the plant's internal right-hand side.
  find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunnonlinsolfixedpoint)
  fingersmc_add_benchmark(fingersmc_bench_closed_loop
    SOURCES bench_closed_loop.cpp bench_plain_cvode.cpp bench_batched_erk.cpp
    LIBS fingersmc::sim fingersmc::io SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
         SUNDIALS::sunnonlinsolfixedpoint
    SMOKE_ARGS "--benchmark_filter=(BM_closedLoop/.*|BM_plainCvode)/rtol:1e-08/rate_Hz:1000|BM_ownErkNoFault/.*|BM_batchedErk/.*/runs:8")
  target_include_directories(fingersmc_bench_closed_loop PRIVATE "${PROJECT_SOURCE_DIR}/src/sim")
  target_compile_definitions(fingersmc_bench_closed_loop PRIVATE
    "FINGERSMC_DEFAULT_REFERENCE_CSV=\"${PROJECT_SOURCE_DIR}/data/index_finger_closing.csv\"")
endif()
