cmake_minimum_required(VERSION 3.25)
project(hydroservo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache keeps CI's two full builds and every rebuild short where the machine is reused.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HYDROSERVO_WERROR "Treat warnings as errors" ON)
option(HYDROSERVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HYDROSERVO_BUILD_TESTS "Build the tests" ON)
option(HYDROSERVO_BUILD_BENCH "Build the benchmarks" ON)
option(HYDROSERVO_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
# Debian's interpreter, not whatever `python3` is first on PATH (a pyenv shim may lack numpy).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built for")
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(HYDROSERVO_PYTHON_DEFAULT ON)
else()
  set(HYDROSERVO_PYTHON_DEFAULT OFF)
endif()
option(HYDROSERVO_PYTHON "Build the Python module (python/), on when pybind11 is found"
       ${HYDROSERVO_PYTHON_DEFAULT})

add_compile_options(-Wall -Wextra -Wpedantic)
if(HYDROSERVO_WERROR)
  add_compile_options(-Werror)
endif()
if(HYDROSERVO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HYDROSERVO_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HYDROSERVO_SANITIZE)
  # -O1, as the sanitizers' documentation advises: Eigen and the solvers at -O0 ran the tests 10 to
  # 40 times slower than Release, most of CI's time. Assertions stay on (a Debug build has no
  # NDEBUG).
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  # GCC 12 at -O1 with the sanitizers flags libstdc++'s own std::regex internals (std::function in
  # _StateT) as maybe uninitialized, a known false positive (GCC bug 105562); the Release build
  # keeps the warning for our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# SHA-256 of a run's files (io/sha256.cc), from OpenSSL's libcrypto (Debian: libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(NLopt REQUIRED)
# CVODE's BDF for stiff parameter sets (src/simulation/bdf_stepper.cc), Debian's libsundials-dev.
find_package(SUNDIALS 6 REQUIRED CONFIG)

# The microcontroller firmware: plain C99, built as C, linked into the simulator as it is.
add_library(hydroservo_firmware STATIC firmware/hs_pid.c)
target_include_directories(hydroservo_firmware PUBLIC firmware)
if(HYDROSERVO_PYTHON)
  # Both static libraries are linked into the Python module, a shared object.
  set_target_properties(hydroservo_firmware PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# Processor in the loop: the firmware's ELF for the ATmega328P, built by avr-gcc, run by
# simavr's library (Debian's libsimavr-dev) inside the closed loop.
# (find_* rather than pkg-config: simavr.pc names libelf.pc, which only libelf-dev brings.)
find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr REQUIRED)
find_library(SIMAVR_LIBRARY simavr REQUIRED)
find_program(AVR_GCC avr-gcc REQUIRED)
set(HYDROSERVO_AVR_FIRMWARE ${CMAKE_BINARY_DIR}/firmware/hs_pid_atmega328p.elf)
add_custom_command(
  OUTPUT ${HYDROSERVO_AVR_FIRMWARE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/firmware
  COMMAND ${AVR_GCC} -mmcu=atmega328p -Os -std=c99 -Wall -Wextra -Werror
          -I${CMAKE_CURRENT_SOURCE_DIR}/firmware -I${SIMAVR_INCLUDE_DIR}
          -o ${HYDROSERVO_AVR_FIRMWARE} ${CMAKE_CURRENT_SOURCE_DIR}/firmware/avr/hs_avr_main.c
          ${CMAKE_CURRENT_SOURCE_DIR}/firmware/hs_pid.c
  DEPENDS firmware/avr/hs_avr_main.c firmware/avr/hs_avr_link.h firmware/hs_pid.c
          firmware/hs_pid.h
  COMMENT "avr-gcc: the closed-loop firmware for the ATmega328P")
add_custom_target(hydroservo_avr_firmware ALL DEPENDS ${HYDROSERVO_AVR_FIRMWARE})

add_library(hydroservo_core STATIC
  src/mcu/avr_target.cc
  src/mcu/installed_file.cc
  src/mcu/avr_targets.cc
  src/model/parameters.cc
  src/model/catalog_inputs.cc
  src/model/derived.cc
  src/model/plant.cc
  src/model/spool_valve.cc
  src/model/load_pressure_plant.cc
  src/model/two_chamber_parameters.cc
  src/model/external_force.cc
  src/model/two_chamber_plant.cc
  src/model/two_chamber_derived.cc
  src/model/linearize.cc
  src/model/plant_linearization.cc
  src/model/steady_motion.cc
  src/model/plausible_values.cc
  src/model/load_pressure_kind.cc
  src/model/two_chamber_kind.cc
  src/model/plant_kinds.cc
  src/model/plant_description.cc
  src/model/supply_options.cc
  src/model/supply_unit.cc
  src/model/supplied_plant.cc
  src/linear/balance.cc
  src/linear/polynomial.cc
  src/linear/transfer_function.cc
  src/linear/state_space.cc
  src/linear/time_response.cc
  src/linear/frequency_response.cc
  src/linear/routh.cc
  src/linear/discretize.cc
  src/linear/pole_placement.cc
  src/linear/sampled_loop.cc
  src/sensors/potentiometer.cc
  src/sensors/pressure_transducer.cc
  src/control/continuous_pd.cc
  src/control/sample_timing.cc
  src/control/microcontroller_pd.cc
  src/control/firmware_gains.cc
  src/control/firmware_report.cc
  src/control/firmware_pd.cc
  src/control/anti_windup.cc
  src/control/control_law.cc
  src/control/sampled_law.cc
  src/control/controller.cc
  src/control/sampled_law_controller.cc
  src/control/continuous_law_controller.cc
  src/control/firmware_controller.cc
  src/control/press_cycle_controller.cc
  src/simulation/reference.cc
  src/simulation/solver_options.cc
  src/simulation/simulation_error.cc
  src/simulation/plant_integrator.cc
  src/simulation/stepper.cc
  src/simulation/dopri5_stepper.cc
  src/simulation/rk4_stepper.cc
  src/simulation/rosenbrock_stepper.cc
  src/simulation/bdf_stepper.cc
  src/simulation/state_jacobian.cc
  src/simulation/solver_choice.cc
  src/simulation/scenario.cc
  src/simulation/controller_keys.cc
  src/simulation/controller_descriptors.cc
  src/simulation/simulator.cc
  src/simulation/components.cc
  src/simulation/scenario_firmware.cc
  src/simulation/signal_log.cc
  src/simulation/kept_signals.cc
  src/simulation/work_estimate.cc
  src/simulation/metrics.cc
  src/simulation/energy_balance.cc
  src/simulation/force_metrics.cc
  src/simulation/end_stop_contacts.cc
  src/simulation/result_warnings.cc
  src/simulation/supply_extremes.cc
  src/simulation/excitation.cc
  src/simulation/experiment.cc
  src/io/closest_name.cc
  src/io/toml_reader.cc
  src/io/toml_nesting.cc
  src/io/echo.cc
  src/io/scenario_file.cc
  src/io/plant_file.cc
  src/io/supply_file.cc
  src/io/atomic_file.cc
  src/io/output_folder.cc
  src/io/run_manifest.cc
  src/io/whole_file.cc
  src/io/number_text.cc
  src/io/output_file.cc
  src/io/sha256.cc
  src/io/signals_csv.cc
  src/io/streamed_run.cc
  src/io/metrics_json.cc
  src/io/run_metrics_json.cc
  src/io/scenario_toml.cc
  src/io/csv_table.cc
  src/io/record_csv.cc
  src/io/record_from_signals.cc
  src/identification/record.cc
  src/identification/decimate_record.cc
  src/identification/detrend.cc
  src/identification/frf_estimate.cc
  src/identification/tf_fit.cc
  src/identification/identify.cc
  src/identification/srivc.cc
  src/identification/delay.cc
  src/identification/discrete_fit.cc
  src/identification/state_variable_filter.cc
  src/identification/model_checks.cc
  src/identification/order_selection.cc
  src/identification/fit_status.cc
  src/report/plot.cc
  src/report/html_report.cc
  src/report/render.cc
  src/report/child_process.cc
  src/report/figure_files.cc
  src/report/tuning_text.cc
  src/report/reproduction.cc
  src/report/reproduction_json.cc
  src/report/verdict.cc
  src/report/csv_figures.cc
  src/report/decimate.cc
  src/io/scenario_override.cc
  src/io/sweep_manifest.cc
  src/study/spread.cc
  src/study/sweep.cc
  src/study/sweep_row_check.cc
  src/study/sweep_resume.cc
  src/study/compare.cc
  src/study/tuning.cc
  src/study/loop_models.cc
)
target_include_directories(hydroservo_core PUBLIC src)
if(HYDROSERVO_PYTHON)
  set_target_properties(hydroservo_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_link_libraries(hydroservo_core PUBLIC hydroservo_firmware fmt::fmt Boost::headers Eigen3::Eigen tomlplusplus::tomlplusplus
                                             nlohmann_json::nlohmann_json Threads::Threads NLopt::nlopt)
target_link_libraries(hydroservo_core PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                                             SUNDIALS::sunmatrixdense_shared
                                             SUNDIALS::sunlinsoldense_shared)
target_include_directories(hydroservo_core SYSTEM PRIVATE ${SIMAVR_INCLUDE_DIR})
target_link_libraries(hydroservo_core PRIVATE ${SIMAVR_LIBRARY} OpenSSL::Crypto)
# The version only where it is written, so that a new version recompiles one file.
set_source_files_properties(src/io/run_metrics_json.cc PROPERTIES
  COMPILE_DEFINITIONS HYDROSERVO_VERSION="${PROJECT_VERSION}")
set_source_files_properties(src/mcu/avr_target.cc PROPERTIES
  COMPILE_DEFINITIONS HYDROSERVO_AVR_FIRMWARE="${HYDROSERVO_AVR_FIRMWARE}")
add_dependencies(hydroservo_core hydroservo_avr_firmware)

add_executable(hydroservo
  src/cli/main.cc
  src/cli/params_command.cc
  src/cli/simulate_command.cc
  src/cli/bench_command.cc
  src/cli/analyze_command.cc
  src/cli/c2d_command.cc
  src/cli/coefficients.cc
  src/cli/progress.cc
  src/cli/help_examples.cc
  src/cli/suggestion.cc
  src/cli/format.cc
  src/cli/experiment_command.cc
  src/cli/identify_command.cc
  src/cli/reproduce_command.cc
  src/cli/plot_command.cc
  src/cli/sweep_command.cc
  src/cli/sweep_press_figure.cc
  src/cli/compare_command.cc
  src/cli/tune_command.cc
  src/cli/firmware_command.cc
  src/cli/keys_command.cc
)
target_link_libraries(hydroservo PRIVATE hydroservo_core CLI11::CLI11)
target_compile_definitions(hydroservo PRIVATE HYDROSERVO_VERSION="${PROJECT_VERSION}")

if(HYDROSERVO_FUZZ)
  # Each harness: random input to one reader; the committed corpus in fuzz/corpus seeds it.
  add_executable(fuzz_scenario fuzz/scenario_fuzz.cc)
  target_link_libraries(fuzz_scenario PRIVATE hydroservo_core)
  add_executable(fuzz_ranges fuzz/ranges_fuzz.cc src/cli/coefficients.cc src/io/number_text.cc)
  target_include_directories(fuzz_ranges PRIVATE src)
  target_link_libraries(fuzz_ranges PRIVATE fmt::fmt)
  add_executable(fuzz_csv fuzz/csv_fuzz.cc)
  target_link_libraries(fuzz_csv PRIVATE hydroservo_core)
  foreach(harness fuzz_scenario fuzz_ranges fuzz_csv)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(HYDROSERVO_BUILD_BENCH)
  add_executable(hydroservo_bench_baseline bench/baseline_comparison.cc)
  target_link_libraries(hydroservo_bench_baseline PRIVATE hydroservo_core)
  add_executable(hydroservo_bench_identify bench/identify_long_record.cc)
  target_link_libraries(hydroservo_bench_identify PRIVATE hydroservo_core)
  add_executable(hydroservo_bench_stiff bench/stiff_corners.cc)
  target_link_libraries(hydroservo_bench_stiff PRIVATE hydroservo_core)
  add_executable(hydroservo_bench_pil bench/pil_closed_loop.cc)
  target_link_libraries(hydroservo_bench_pil PRIVATE hydroservo_core)
  add_executable(hydroservo_bench_sweep bench/sweep_throughput.cc)
  target_link_libraries(hydroservo_bench_sweep PRIVATE hydroservo_core)
  add_executable(hydroservo_bench_supply bench/supply_cost.cc)
  target_link_libraries(hydroservo_bench_supply PRIVATE hydroservo_core)
endif()

if(HYDROSERVO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB HYDROSERVO_TEST_SOURCES CONFIGURE_DEPENDS src/*/test/*_test.cc)
  add_executable(hydroservo_tests ${HYDROSERVO_TEST_SOURCES})
  target_link_libraries(hydroservo_tests PRIVATE hydroservo_core GTest::gmock GTest::gtest_main)
  # The clone's folder only in the tests that read examples/ or tests/golden: the others compile
  # to the same object in any folder, so that ccache serves them to CI's clone elsewhere.
  foreach(test_source ${HYDROSERVO_TEST_SOURCES})
    file(READ ${test_source} test_text)
    string(REGEX MATCH "HYDROSERVO_(EXAMPLES|GOLDEN)_DIR" reads_files "${test_text}")
    if(reads_files)
      set_property(SOURCE ${test_source} APPEND PROPERTY COMPILE_DEFINITIONS
        HYDROSERVO_EXAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/examples"
        HYDROSERVO_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/golden")
    endif()
  endforeach()
  # The command line's own helpers (ranges, the progress line) are not in the library.
  target_sources(hydroservo_tests PRIVATE src/cli/coefficients.cc src/cli/progress.cc)
  target_link_libraries(hydroservo_tests PRIVATE CLI11::CLI11)
  gtest_discover_tests(hydroservo_tests DISCOVERY_TIMEOUT 60)
  # `reproduce` once per tree, for the tests that read its folder.
  set(HYDROSERVO_REPRODUCTION_DIR ${CMAKE_CURRENT_BINARY_DIR}/test-reproduction)
  add_test(NAME reproduce COMMAND $<TARGET_FILE:hydroservo> reproduce --quiet
                                  --out ${HYDROSERVO_REPRODUCTION_DIR})
  set_tests_properties(reproduce PROPERTIES FIXTURES_SETUP reproduction)
  # The command line as a user runs it (exit codes, messages, output files), in six parts that
  # ctest -j runs side by side. The longest tests: started first when ctest has no times of an
  # earlier run to order by.
  foreach(part cli/simulate cli/identify cli/studies cli/outputs cli/commit cli)
    string(REPLACE "/" "_" name ${part})
    add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/${part}_test.sh
                                  $<TARGET_FILE:hydroservo> ${CMAKE_CURRENT_SOURCE_DIR}/examples)
    set_tests_properties(${name} PROPERTIES COST 1000)
  endforeach()
  set_tests_properties(cli_studies PROPERTIES FIXTURES_REQUIRED reproduction
                       ENVIRONMENT HYDROSERVO_REPRODUCTION_DIR=${HYDROSERVO_REPRODUCTION_DIR})
  # Issue 32's loud failures: stdout on /dev/full, hostile input, figures under faults.
  add_test(NAME cli_loud_failures
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/loud_failures_test.sh
                   $<TARGET_FILE:hydroservo> ${CMAKE_CURRENT_SOURCE_DIR}/examples)
  # README's layout: no folder includes one above it.
  add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/layering_test.sh
                                 ${CMAKE_CURRENT_SOURCE_DIR}/src)
  # Memory flat in the number of runs; ASan's quarantine would measure itself, not the sweep.
  if(NOT HYDROSERVO_SANITIZE)
    add_test(NAME sweep_memory COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/sweep_memory_test.sh
                                       $<TARGET_FILE:hydroservo>)
  endif()
  # Processor in the loop: the firmware on an ATmega328P in simavr, bit-exact with the host.
  add_executable(make_pil_inputs tests/pil/make_pil_inputs.cc)
  target_link_libraries(make_pil_inputs PRIVATE hydroservo_core)
  find_program(AVR_GCC avr-gcc REQUIRED)
  find_program(SIMAVR simavr REQUIRED)
  add_test(NAME firmware_on_atmega328p
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pil_test.sh $<TARGET_FILE:make_pil_inputs>
                   ${CMAKE_CURRENT_SOURCE_DIR})
  # The header `hydroservo firmware` writes, on the host and the ATmega328P, against the simulation.
  add_test(NAME firmware_header
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/firmware_header_test.sh
                   $<TARGET_FILE:hydroservo> $<TARGET_FILE:make_pil_inputs> ${CMAKE_CURRENT_SOURCE_DIR})
  # The firmware on the paper's PIC18F458 in gpsim, bit-exact with the host, with its cycle
  # budgets. SDCC's pic16 port comes from scripts/build-sdcc-pic16.sh (Debian's sdcc has none):
  # scripts/test.sh passes its prefix; without it the test is skipped (and fails under CI=true).
  set(HYDROSERVO_SDCC_PIC16 "" CACHE PATH "prefix of SDCC's pic16 port (scripts/build-sdcc-pic16.sh)")
  add_test(NAME firmware_on_pic18f458
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pic18_test.sh $<TARGET_FILE:make_pil_inputs>
                   $<TARGET_FILE:hydroservo> ${CMAKE_CURRENT_SOURCE_DIR} "${HYDROSERVO_SDCC_PIC16}")
  set_tests_properties(firmware_on_pic18f458 PROPERTIES SKIP_RETURN_CODE 77)
  # The reproduction report as a person sees it: rendered by headless Chromium.
  add_test(NAME report_in_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/report_browser_test.sh
                   $<TARGET_FILE:hydroservo>)
  set_tests_properties(report_in_browser PROPERTIES FIXTURES_REQUIRED reproduction
                       ENVIRONMENT HYDROSERVO_REPRODUCTION_DIR=${HYDROSERVO_REPRODUCTION_DIR})
  # A sweep as a Slurm job array on a one-node cluster the test starts (skips where it cannot).
  add_test(NAME slurm_sweep
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm_sweep_test.sh
                   $<TARGET_FILE:hydroservo> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(slurm_sweep PROPERTIES SKIP_REGULAR_EXPRESSION "slurm_sweep: SKIPPED")
  # The tests that drive external tools (simavr, gpsim, Chromium, Slurm) check what the tools
  # see, not our memory: scripts/test.sh runs them once, in the Release tree.
  set_tests_properties(firmware_on_atmega328p firmware_header firmware_on_pic18f458
                       report_in_browser slurm_sweep PROPERTIES LABELS external)
endif()

# After enable_testing(): python/ adds the pytest run to ctest.
if(HYDROSERVO_PYTHON)
  add_subdirectory(python)
endif()

# The manual (docs/, mkdocs.yml): its generated pages equal what their generators print now, and
# the site builds strict with every link and anchor holding and nothing loaded from outside. Not
# in the sanitizer tree: the pages are the same, and its Python module needs ASan preloaded.
if(HYDROSERVO_BUILD_TESTS AND NOT HYDROSERVO_SANITIZE)
  if(HYDROSERVO_PYTHON)
    add_test(NAME docs_reference
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/docs_reference_test.sh
                     ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  add_test(NAME docs_site
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/docs_site_test.sh
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/site)
  set_tests_properties(docs_site PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Install rules and the Debian package: last, after every target they install.
include(cmake/package.cmake)
