cmake_minimum_required(VERSION 3.20)
project(ccflutter VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: the studies are numerics-heavy.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CCFLUTTER_MPI "Build the MPI case distributor (Debian OpenMPI)" OFF)
option(CCFLUTTER_TESTS "Build the Catch2 tests" ON)
option(CCFLUTTER_BENCH "Build the Google Benchmark benchmarks" OFF)
option(CCFLUTTER_FUZZ "Build the libFuzzer config-loader target (clang only)" OFF)
option(CCFLUTTER_FUZZ_CLI "Build the libFuzzer command-line target (clang, with the sanitized library)" OFF)
set(CCFLUTTER_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined or thread")
set(CCFLUTTER_NO_SANITIZE "" CACHE STRING "Checks left out of CCFLUTTER_SANITIZE, e.g. alignment,object-size")

# Unity (jumbo) build by default: Eigen, CLI11 and Catch2 are header-only, and compiling them once
# per batch of six sources instead of once per source halves the compile time (468 against 270
# CPU-seconds on the 2-core machine; CI builds the library three times). For quick rebuilds while
# editing one file: -DCMAKE_UNITY_BUILD=OFF. Sources must not repeat file-local names.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 6)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)   # HL: H5DS dimension scales
find_package(Spectra 1.0 REQUIRED CONFIG)     # libspectra-dev ships spectra-config.cmake
# Start-up time (issue 14): Debian's libhdf5.so needs libcurl (its read-only S3 driver) and with
# it TLS, Kerberos and LDAP: 29 of the 54 shared libraries the executable loaded, about half of
# what `ccflutter validate` cost. Debian's static archive links only the drivers ccflutter uses.
option(CCFLUTTER_STATIC_HDF5 "Link Debian's static libhdf5 (faster start-up)" ON)
set(CCFLUTTER_HDF5_LIBRARIES ${HDF5_C_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
if(CCFLUTTER_STATIC_HDF5)
  list(GET HDF5_C_LIBRARIES 0 hdf5_first_library)
  get_filename_component(hdf5_library_dir ${hdf5_first_library} DIRECTORY)
  find_library(CCFLUTTER_HDF5_STATIC NAMES libhdf5_serial.a libhdf5.a
               HINTS ${hdf5_library_dir} ${hdf5_library_dir}/.. NO_DEFAULT_PATH)
  # the high-level library too (H5DS), else the shared libhdf5_hl.so brings the shared libhdf5
  find_library(CCFLUTTER_HDF5_HL_STATIC NAMES libhdf5_serial_hl.a libhdf5_hl.a
               HINTS ${hdf5_library_dir} ${hdf5_library_dir}/.. NO_DEFAULT_PATH)
  find_library(CCFLUTTER_SZ_A NAMES libsz.a sz)
  find_library(CCFLUTTER_AEC_A NAMES libaec.a aec)
  find_library(CCFLUTTER_Z_A NAMES libz.a z)
  if(CCFLUTTER_HDF5_STATIC AND CCFLUTTER_HDF5_HL_STATIC AND CCFLUTTER_SZ_A AND CCFLUTTER_AEC_A AND CCFLUTTER_Z_A)
    set(CCFLUTTER_HDF5_LIBRARIES ${CCFLUTTER_HDF5_HL_STATIC} ${CCFLUTTER_HDF5_STATIC} ${CCFLUTTER_SZ_A}
        ${CCFLUTTER_AEC_A} ${CCFLUTTER_Z_A} ${CMAKE_DL_LIBS} m)
  endif()
endif()
# The same for yaml-cpp, CHOLMOD (with AMD, CAMD, COLAMD, CCOLAMD, SuiteSparse_config, the
# reference LAPACK and BLAS and GCC's Fortran and OpenMP run-times) and OpenSSL's libcrypto:
# Debian's static archives. 11 fewer shared libraries to map and relocate: `ccflutter --version`
# 18.4 -> 11.7 ms and `validate configs/baseline.yaml` 30.7 -> 23.7 ms CPU (perf stat -r 10,
# loaded machine). Debian ships no libmetis.a: METIS stays shared. A missing archive falls back
# to the shared library.
option(CCFLUTTER_STATIC_LIBS "Link Debian's static yaml-cpp, CHOLMOD and libcrypto (faster start-up)" ON)
set(CCFLUTTER_YAML_LIBRARIES yaml-cpp)
set(CCFLUTTER_CHOLMOD_LIBRARIES SuiteSparse::cholmod)
if(CCFLUTTER_STATIC_LIBS)
  find_library(CCFLUTTER_YAML_STATIC NAMES libyaml-cpp.a)
  if(CCFLUTTER_YAML_STATIC)
    set(CCFLUTTER_YAML_LIBRARIES ${CCFLUTTER_YAML_STATIC})
  endif()
  set(cholmod_archives)
  set(cholmod_complete TRUE)
  foreach(name cholmod amd camd colamd ccolamd suitesparseconfig metis lapack blas gfortran quadmath gomp)
    if(name STREQUAL "metis")
      find_library(CCFLUTTER_LIB_${name} NAMES metis libmetis.so.5)
    else()
      find_library(CCFLUTTER_LIB_${name} NAMES lib${name}.a HINTS ${CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES})
    endif()
    if(NOT CCFLUTTER_LIB_${name})
      set(cholmod_complete FALSE)
    endif()
    list(APPEND cholmod_archives ${CCFLUTTER_LIB_${name}})
  endforeach()
  if(cholmod_complete)
    find_package(Threads REQUIRED)
    set(CCFLUTTER_CHOLMOD_LIBRARIES ${cholmod_archives} Threads::Threads ${CMAKE_DL_LIBS} m)
  endif()
  find_library(CCFLUTTER_CRYPTO_A NAMES libcrypto.a)
endif()
find_package(SuiteSparseCholmod REQUIRED)   # cmake/FindSuiteSparseCholmod.cmake (no config shipped)
find_package(OpenSSL REQUIRED)            # SHA-256 for case keys and file content hashes
set(CCFLUTTER_CRYPTO_LIBRARIES OpenSSL::Crypto)
if(CCFLUTTER_STATIC_LIBS AND CCFLUTTER_CRYPTO_A)
  find_package(Threads REQUIRED)
  set(CCFLUTTER_CRYPTO_LIBRARIES ${CCFLUTTER_CRYPTO_A} Threads::Threads ${CMAKE_DL_LIBS})
endif()
find_package(nlohmann_json 3 REQUIRED)   # JSON output (summary --json, modes --json, ...)

if(CCFLUTTER_SANITIZE)
  # -g1: line tables are all a sanitizer report needs, and they compile much faster than -g.
  add_compile_options(-fsanitize=${CCFLUTTER_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${CCFLUTTER_SANITIZE})
  if(CCFLUTTER_NO_SANITIZE)
    # after -fsanitize: clang applies these flags in order, so an earlier -fno-sanitize is undone
    add_compile_options(-fno-sanitize=${CCFLUTTER_NO_SANITIZE})
    add_link_options(-fno-sanitize=${CCFLUTTER_NO_SANITIZE})
  endif()
endif()

# Version and commit, recorded as provenance in every result file and case ("-dirty" when tracked
# files differ from the commit; `make build` reconfigures, so this is current at every build).
execute_process(COMMAND git rev-parse HEAD
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE CCFLUTTER_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT CCFLUTTER_GIT_COMMIT)
  set(CCFLUTTER_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no
                  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE ccflutter_git_changes OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(ccflutter_git_changes)
    string(APPEND CCFLUTTER_GIT_COMMIT "-dirty")
  endif()
endif()
configure_file(cmake/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp @ONLY)

# The numerics hash in every case key (docs/DESIGN.md §4): computed at build time from the
# sources of cmake/numerics_sources.cmake and the toolchain, so that no one has to remember to
# bump a version when a result changes. Its own source is kept out of the unity build: a new
# hash recompiles one small file.
include(numerics_sources)
ccflutter_numerics_sources(${CMAKE_CURRENT_SOURCE_DIR} ccflutter_numerics_relative)
list(TRANSFORM ccflutter_numerics_relative PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/
     OUTPUT_VARIABLE ccflutter_numerics_sources)
string(TOUPPER "${CMAKE_BUILD_TYPE}" ccflutter_build_type)
set(CCFLUTTER_TOOLCHAIN
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} [${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${ccflutter_build_type}}] Eigen ${Eigen3_VERSION}")
set(ccflutter_numerics_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/numerics_hash.cpp)
add_custom_command(
  OUTPUT ${ccflutter_numerics_cpp}
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} "-DTOOLCHAIN=${CCFLUTTER_TOOLCHAIN}"
          -DOUTPUT=${ccflutter_numerics_cpp}
          -DMANIFEST=${CMAKE_CURRENT_BINARY_DIR}/generated/numerics_manifest.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/numerics_hash.cmake
  DEPENDS ${ccflutter_numerics_sources} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/numerics_hash.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/numerics_sources.cmake
  COMMENT "Numerics hash of the sources that can change a result"
  VERBATIM)
set_source_files_properties(${ccflutter_numerics_cpp} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

file(GLOB_RECURSE CCFLUTTER_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/structure/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/aero/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/stability/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/study/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp)

# The MPI distributor is the only MPI-aware source: compiled apart, so that switching
# CCFLUTTER_MPI on in an existing build recompiles one file instead of the whole library.
list(REMOVE_ITEM CCFLUTTER_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/study/mpi_runner.cpp)
add_library(ccflutter_mpi OBJECT src/study/mpi_runner.cpp)
target_compile_features(ccflutter_mpi PRIVATE cxx_std_17)
target_compile_options(ccflutter_mpi PRIVATE -Wall -Wextra)
target_include_directories(ccflutter_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ccflutter_mpi SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(ccflutter_mpi PRIVATE Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                      ${CCFLUTTER_YAML_LIBRARIES} TBB::tbb)

add_library(ccflutter_core STATIC ${CCFLUTTER_CORE_SOURCES}
            ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp ${ccflutter_numerics_cpp}
            $<TARGET_OBJECTS:ccflutter_mpi>)
add_library(ccflutter::core ALIAS ccflutter_core)
target_compile_features(ccflutter_core PUBLIC cxx_std_17)
target_compile_options(ccflutter_core PRIVATE -Wall -Wextra)
target_include_directories(ccflutter_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ccflutter_core SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(ccflutter_core
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE ${CCFLUTTER_YAML_LIBRARIES} TBB::tbb ${CCFLUTTER_HDF5_LIBRARIES} Spectra::Spectra
          ${CCFLUTTER_CHOLMOD_LIBRARIES} ${CCFLUTTER_CRYPTO_LIBRARIES})
target_include_directories(ccflutter_core SYSTEM PRIVATE ${SuiteSparseCholmod_INCLUDE_DIR})
target_compile_definitions(ccflutter_core PRIVATE ${HDF5_DEFINITIONS})
if(CCFLUTTER_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_compile_definitions(ccflutter_mpi PRIVATE CCFLUTTER_HAVE_MPI=1)
  target_link_libraries(ccflutter_mpi PRIVATE MPI::MPI_C)
  # link-only: MPI's include paths and flags must not reach (and rebuild) the other sources
  target_link_libraries(ccflutter_core INTERFACE $<LINK_ONLY:MPI::MPI_C>)
endif()

file(GLOB CCFLUTTER_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(ccflutter ${CCFLUTTER_CLI_SOURCES})
if(CCFLUTTER_FUZZ_CLI)
  # libFuzzer target of the command line (fuzz/fuzz_cli.cpp; scripts/ci_hardening.sh fuzz): the
  # CLI sources but main.cpp, with coverage, on the library of this (sanitizer) build.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CCFLUTTER_FUZZ_CLI needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(fuzz_cli_sources ${CCFLUTTER_CLI_SOURCES})
  list(REMOVE_ITEM fuzz_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
  add_executable(fuzz_cli fuzz/fuzz_cli.cpp ${fuzz_cli_sources})
  target_compile_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_cli PRIVATE ccflutter::core CLI11::CLI11 ${CCFLUTTER_YAML_LIBRARIES} nlohmann_json::nlohmann_json)
  target_compile_definitions(fuzz_cli PRIVATE CCFLUTTER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
target_compile_options(ccflutter PRIVATE -Wall -Wextra)
target_link_libraries(ccflutter PRIVATE ccflutter::core CLI11::CLI11 ${CCFLUTTER_YAML_LIBRARIES} nlohmann_json::nlohmann_json)
# Start-up (issue 14): a position-dependent executable has no relative relocations to apply at
# each start (19 000 of them wrote 100 pages of .data.rel.ro: 100 copy-on-write page faults, the
# dearest thing a process does on this VM). `ccflutter --version` 15.4 -> 14.0 ms task-clock.
# The price is no address randomisation of the executable's own image (the libraries keep it).
option(CCFLUTTER_NO_PIE "Link the ccflutter executable position-dependent (faster start-up)" ON)
if(CCFLUTTER_NO_PIE AND NOT CCFLUTTER_SANITIZE)
  target_link_options(ccflutter PRIVATE -no-pie)
endif()

if(CCFLUTTER_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_library(ccflutter_test_main STATIC tests/test_main.cpp)
  # Catch2's runner (CATCH_CONFIG_MAIN: the framework's implementation, not a test) needs neither
  # the optimiser nor a sanitizer, and was the costliest single file of the sanitizer builds: at -O0
  # and uninstrumented it compiles in 6 CPU-s instead of 44 (clang, ASan+UBSan -O1 -g1) and in 13
  # instead of 26 (gcc -O3). The tests themselves stay instrumented and optimised.
  set(test_main_options -O0)
  if(CCFLUTTER_SANITIZE)
    list(APPEND test_main_options -fno-sanitize=all)
  endif()
  set_source_files_properties(tests/test_main.cpp PROPERTIES COMPILE_OPTIONS "${test_main_options}"
                              SKIP_UNITY_BUILD_INCLUSION ON)
  target_link_libraries(ccflutter_test_main PUBLIC Catch2::Catch2 ccflutter::core)
  target_compile_definitions(ccflutter_test_main PUBLIC
    CCFLUTTER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    CCFLUTTER_EXECUTABLE="$<TARGET_FILE:ccflutter>"
    CCFLUTTER_CMAKE_COMMAND="${CMAKE_COMMAND}"
    CCFLUTTER_NUMERICS_MANIFEST="${CMAKE_CURRENT_BINARY_DIR}/generated/numerics_manifest.txt")
  foreach(layer core structure aero stability study io integration regression)
    file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${layer}/test_*.cpp)
    if(layer_tests)
      add_executable(test_${layer} ${layer_tests})
      target_compile_options(test_${layer} PRIVATE -Wall -Wextra)
      target_link_libraries(test_${layer} PRIVATE ccflutter_test_main ${CCFLUTTER_YAML_LIBRARIES} TBB::tbb nlohmann_json::nlohmann_json
                            ${CCFLUTTER_HDF5_LIBRARIES})
      target_include_directories(test_${layer} SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
      add_dependencies(test_${layer} ccflutter)
      # --warn NoTests: a name ctest cannot pass back to Catch (CatchAddTests splits names at
      # ';' and CMake lists group '[...]') must fail, not pass having run nothing.
      catch_discover_tests(test_${layer} TEST_PREFIX "${layer}: "
                           EXTRA_ARGS --warn NoTests
                           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                           PROPERTIES TIMEOUT 900)
    endif()
  endforeach()
  # CI regression of study outputs against committed baselines (tests/regression/README.md).
  add_test(NAME "regression: reduced paper studies equal their baselines"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/run_regression.sh
                   $<TARGET_FILE:ccflutter> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("regression: reduced paper studies equal their baselines"
                       PROPERTIES TIMEOUT 900)
  # Outcome tables and design plots (issue 15): pandas reads `ccflutter table` and its numbers
  # equal `summary --json` for the regression baselines and a fresh run; plot_design.py draws
  # every kind of plot with the case ids beside it.
  add_test(NAME "scripts: ccflutter table loads in pandas and equals summary --json"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/test_outcome_tables.py
                   $<TARGET_FILE:ccflutter>
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/baselines/reg_fig06_cantilever_high_blowing.h5
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/baselines/reg_fig10_aircraft_sweep_at_cg.h5
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/baselines/reg_r09_static_stability.h5
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/studies/reg_fig10_aircraft_sweep_at_cg.yaml
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME "scripts: plot_design.py draws trend, map, search, boundary and envelope plots"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/test_plot_design.py
                   $<TARGET_FILE:ccflutter> ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME "scripts: plot_study.py draws every plot of a result file"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/test_plot_study.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/baselines/reg_fig10_aircraft_sweep_at_cg.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME "scripts: make_report.py reaches every verdict of every claim from synthetic files"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/test_make_report.sh $<TARGET_FILE:ccflutter>
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/regression/baselines/reg_fig10_aircraft_sweep_at_cg.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME "scripts: explore.py decimation, outcomes, bad inputs and a hostile study YAML"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/test_explore.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("scripts: explore.py decimation, outcomes, bad inputs and a hostile study YAML"
                       PROPERTIES ENVIRONMENT "CCFLUTTER=$<TARGET_FILE:ccflutter>")
  # The study explorer's pages in headless Chromium (tests/browser/, docs/EXPLORER.md): pages of
  # the reduced studies run here, and of the paper's results/*.h5 when `make paper` has made them.
  add_test(NAME "browser: explorer pages of the reduced studies in headless Chromium"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/run_browser_tests.sh
                   $<TARGET_FILE:ccflutter> ${CMAKE_CURRENT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/browser-tests)
  add_test(NAME "browser: explorer pages of the paper results (after make paper)"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/run_browser_tests.sh
                   $<TARGET_FILE:ccflutter> ${CMAKE_CURRENT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/browser-tests-paper --paper)
  set_tests_properties("browser: explorer pages of the reduced studies in headless Chromium"
                       "browser: explorer pages of the paper results (after make paper)"
                       PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# The MPI build's test (make test-mpi): mpirun -np 2 and 3 equal the threaded output.
if(CCFLUTTER_MPI AND CCFLUTTER_TESTS)
  add_test(NAME "mpi: mpirun -np 2 and -np 3 equal the threaded output"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/test_mpi.sh
                   $<TARGET_FILE:ccflutter> ${MPIEXEC_EXECUTABLE}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("mpi: mpirun -np 2 and -np 3 equal the threaded output"
                       PROPERTIES TIMEOUT 600 LABELS mpi)
endif()

if(CCFLUTTER_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(ccflutter_bench ${bench_sources})
  target_link_libraries(ccflutter_bench PRIVATE ccflutter::core benchmark::benchmark)
  target_compile_definitions(ccflutter_bench PRIVATE
    CCFLUTTER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(CCFLUTTER_FUZZ)
  # libFuzzer target of the config loader (fuzz/fuzz_config.cpp; scripts/ci_hardening.sh fuzz).
  # The loader's own sources are compiled into it with coverage instrumentation, so the fuzzer
  # sees their branches (the library's copies are not instrumented for it) and the rest of the
  # library is not rebuilt.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CCFLUTTER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_executable(fuzz_config fuzz/fuzz_config.cpp
    src/core/error.cpp src/core/units.cpp src/core/atmosphere.cpp
    src/study/value.cpp src/study/config.cpp src/study/study.cpp src/study/loader.cpp
    src/study/adaptive_spec.cpp src/io/outcome_table.cpp src/stability/case_result.cpp
    src/aero/airfoil_table.cpp src/io/files.cpp src/stability/structural_key.cpp)
  target_compile_features(fuzz_config PRIVATE cxx_std_17)
  target_include_directories(fuzz_config PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_compile_options(fuzz_config PRIVATE ${fuzz_flags} -fno-omit-frame-pointer -g1)
  target_link_options(fuzz_config PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_config PRIVATE Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                        ${CCFLUTTER_YAML_LIBRARIES} ${CCFLUTTER_CRYPTO_LIBRARIES})
  target_compile_definitions(fuzz_config PRIVATE CCFLUTTER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
