# Test-only federates (known answers) that prove the federation core: a plugin that only tests
# load (AVFED_PLUGIN_PATH), never installed; unit tests link the same objects directly.
add_library(avfed_testfeds_objects OBJECT federates/src/testfeds.cpp)
target_include_directories(avfed_testfeds_objects PUBLIC federates/include)
target_link_libraries(avfed_testfeds_objects PUBLIC avfed_fedkit avfed_types_test avfed_types_test_cyclone)
avfed_add_federate(NAME avfed_testfeds SOURCES $<TARGET_OBJECTS:avfed_testfeds_objects>
  LIBS avfed_types_test_cyclone OUTPUT_DIRECTORY ${AVFED_TEST_PLUGIN_DIR})
# A federate program of its own (a scenario's `program` key) with a test-only transport wrapper
# that injects faults (federates/src/main.cpp).
add_executable(avfed-test-federate federates/src/main.cpp)
target_link_libraries(avfed-test-federate PRIVATE avfed_testfeds_objects)
# Everything a federation test runs: the CLI, the tree's plugins and the test plugin.
add_custom_target(avfed_test_programs DEPENDS avfed avfed_avionics avfed_recorder avfed_replayer avfed_testfeds
  avfed-test-federate)

avfed_add_test(NAME clock_test SOURCES unit/clock/rational_test.cpp unit/clock/schedule_test.cpp
  LIBS avfed_clock LABELS core)
avfed_add_test(NAME random_test SOURCES unit/base/random_test.cpp LIBS avfed_base LABELS core)
avfed_add_test(NAME idl_codec_test SOURCES unit/idl/codec_test.cpp
  LIBS avfed_types_core avfed_types_core_cyclone avfed_types_core_fastdds LABELS core)
target_include_directories(idl_codec_test PRIVATE support)

# Federation tests: real processes over real DDS, each run in its own domain and partition.
add_library(avfed_test_support STATIC support/process.cpp)
target_include_directories(avfed_test_support PUBLIC support)
target_compile_definitions(avfed_test_support PRIVATE AVFED_SOURCE_DIR_DEFAULT="${AVFED_SOURCE_DIR}")
avfed_add_test(NAME federation_digest_test SOURCES federation/digest_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_digest_test avfed_test_programs)
avfed_add_test(NAME federation_bad_input_test SOURCES federation/bad_input_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_bad_input_test avfed_test_programs)
avfed_add_test(NAME federation_fault_test SOURCES federation/fault_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_fault_test avfed_test_programs)
avfed_add_test(NAME federation_memory_test SOURCES federation/memory_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_memory_test avfed_test_programs)
# Shared memory on one host: Cyclone through iceoryx (this host's RouDi), Fast DDS's own transport.
avfed_add_test(NAME federation_shared_memory_test SOURCES federation/shared_memory_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_shared_memory_test avfed_test_programs)
# DDS Security: artefacts from `avfed security init`, secured runs, rogue participants, the wire.
add_executable(security_rogue tools/security_rogue.cpp)
target_link_libraries(security_rogue PRIVATE avfed_fedkit avfed_types_test avfed_types_test_cyclone CLI11::CLI11)
avfed_add_test(NAME federation_security_test SOURCES federation/security_test.cpp LIBS avfed_test_support avfed_fedkit
  LABELS "security;federation" TIMEOUT 900)
add_dependencies(federation_security_test avfed_test_programs security_rogue nfq_delay)
pkg_check_modules(NFQ REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(nfq_delay tools/nfq_delay.cpp)
target_link_libraries(nfq_delay PRIVATE PkgConfig::NFQ avfed_base)
avfed_add_test(NAME federation_netns_test SOURCES federation/netns_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 900)
add_dependencies(federation_netns_test avfed_test_programs nfq_delay)
# The fault matrix on Cyclone, Fast DDS and mixed (docs/time-protocol.md, "Failure handling").
avfed_add_test(NAME federation_faults_test SOURCES federation/faults_test.cpp
  LIBS avfed_test_support avfed_fedkit avfed_mcap LABELS faults federation TIMEOUT 600)
add_dependencies(federation_faults_test avfed_test_programs nfq_delay)
# Sensors, navaids and navigation computer.
avfed_add_test(NAME sensors_wire_test SOURCES unit/sensors/wire_sensors_test.cpp
  LIBS avfed_types_sensors avfed_types_sensors_cyclone avfed_types_sensors_fastdds LABELS sensors)
target_include_directories(sensors_wire_test PRIVATE support)
avfed_add_test(NAME sensors_imu_test SOURCES unit/sensors/imu_test.cpp LIBS avfed_models_imu avfed_model_config LABELS sensors)
target_include_directories(sensors_imu_test PRIVATE support)
avfed_add_test(NAME sensors_onboard_test SOURCES unit/sensors/onboard_sensors_test.cpp
  LIBS avfed_models_sensors avfed_model_config LABELS sensors)
target_include_directories(sensors_onboard_test PRIVATE support)
# GeographicLib (Debian ships a find module, not a config file): the independent reference for
# the navaid geometry tests only.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
avfed_add_test(NAME sensors_navaid_test SOURCES unit/sensors/navaid_test.cpp
  LIBS avfed_models_navaid avfed_model_config ${GeographicLib_LIBRARIES} LABELS sensors)
target_include_directories(sensors_navaid_test PRIVATE ${GeographicLib_INCLUDE_DIRS} support)
avfed_add_test(NAME sensors_navigator_test SOURCES unit/sensors/navigator_test.cpp
  LIBS avfed_models_navigator avfed_model_config LABELS sensors)
target_include_directories(sensors_navigator_test PRIVATE support)
avfed_add_test(NAME sensors_memo_example_test SOURCES unit/sensors/memo_example_test.cpp
  LIBS avfed_models_imu avfed_models_navigator LABELS sensors)
avfed_add_test(NAME sensors_msgs_test SOURCES unit/sensors/sensor_msgs_test.cpp
  LIBS avfed_models_sensor_msgs LABELS sensors)
avfed_add_test(NAME fedkit_test SOURCES unit/fedkit/scenario_test.cpp unit/fedkit/executive_test.cpp
  LIBS avfed_testfeds_objects LABELS core)
add_dependencies(fedkit_test avfed_avionics)
target_compile_definitions(fedkit_test PRIVATE AVFED_SOURCE="${AVFED_SOURCE_DIR}")
# The clock protocol over the in-memory transport: master and runners as threads of one process.
avfed_add_test(NAME fedkit_protocol_test SOURCES unit/fedkit/protocol_test.cpp LIBS avfed_testfeds_objects LABELS core)
avfed_add_test(NAME mcap_recording_test
  SOURCES unit/recording/mcap_roundtrip_test.cpp unit/recording/mcap_damage_test.cpp
          unit/recording/cdr_idl_test.cpp unit/recording/mcap_tools_test.cpp unit/recording/mcap_crash_test.cpp
  LIBS avfed_mcap avfed_types_core avfed_base LABELS record)
add_dependencies(mcap_recording_test avfed)

# Node check: the official TypeScript MCAP reader (@mcap/core) and @foxglove/omgidl-serialization
# open a file written by avfed_mcap. Skipped (exit 77) when tests/node/node_modules is missing:
# run `npm ci` in tests/node.
add_executable(mcap_node_fixture node/mcap_node_fixture.cpp)
target_link_libraries(mcap_node_fixture PRIVATE avfed_mcap avfed_types_core)
set(AVFED_MCAP_NODE_FIXTURE_DIR ${CMAKE_BINARY_DIR}/mcap_node_fixture)
add_test(NAME mcap_node_fixture COMMAND mcap_node_fixture ${AVFED_MCAP_NODE_FIXTURE_DIR})
set_tests_properties(mcap_node_fixture PROPERTIES LABELS record FIXTURES_SETUP mcap_node_files TIMEOUT 60)
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME mcap_node_check
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/node/mcap_check.mjs ${AVFED_MCAP_NODE_FIXTURE_DIR})
else()
  add_test(NAME mcap_node_check COMMAND ${CMAKE_COMMAND} -E echo "SKIP: node is not installed")
  set_tests_properties(mcap_node_check PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()
set_tests_properties(mcap_node_check PROPERTIES LABELS record FIXTURES_REQUIRED mcap_node_files
  SKIP_RETURN_CODE 77 TIMEOUT 120)
# Helicopter and winds: pure models, the STABDER tool and the wire types.
avfed_add_test(NAME helicopter_wire_test SOURCES unit/helicopter/wire_test.cpp
  LIBS avfed_types_helicopter avfed_types_helicopter_cyclone avfed_types_helicopter_fastdds avfed_models_helicopter_msg
  avfed_model_config LABELS helicopter)
target_include_directories(helicopter_wire_test PRIVATE support)
avfed_add_test(NAME helicopter_stabder_test SOURCES unit/helicopter/stabder_test.cpp unit/helicopter/rotor_test.cpp
  LIBS avfed_stabder avfed_model_config LABELS helicopter)
target_compile_definitions(helicopter_stabder_test PRIVATE AVFED_TEST_SOURCE_DIR="${AVFED_SOURCE_DIR}")
avfed_add_test(NAME helicopter_model_test SOURCES unit/helicopter/helicopter_test.cpp
  LIBS avfed_models_helicopter avfed_models_winds avfed_model_config LABELS helicopter)
target_compile_definitions(helicopter_model_test PRIVATE AVFED_TEST_SOURCE_DIR="${AVFED_SOURCE_DIR}")
target_include_directories(helicopter_model_test PRIVATE support)
avfed_add_test(NAME helicopter_winds_test SOURCES unit/helicopter/winds_test.cpp LIBS avfed_models_winds avfed_model_config
  LABELS helicopter)
target_include_directories(helicopter_winds_test PRIVATE support)
# The avionics federates under the federation core.
avfed_add_test(NAME federation_avionics_test SOURCES federation/avionics_test.cpp LIBS avfed_test_support
  LABELS "federation;helicopter;sensors" TIMEOUT 900)
add_dependencies(federation_avionics_test avfed_test_programs)
# Estimator, guidance, control computer, pilot and cockpit instruments.
avfed_add_test(NAME loop_wire_test SOURCES unit/loop/wire_loop_test.cpp
  LIBS avfed_types_loop avfed_types_loop_cyclone avfed_types_loop_fastdds LABELS loop)
target_include_directories(loop_wire_test PRIVATE support)
avfed_add_test(NAME loop_guidance_test SOURCES unit/loop/guidance_test.cpp LIBS avfed_models_guidance avfed_model_config
  LABELS loop)
target_include_directories(loop_guidance_test PRIVATE support)
avfed_add_test(NAME loop_cockpit_test SOURCES unit/loop/cockpit_test.cpp LIBS avfed_models_cockpit avfed_model_config
  LABELS loop)
target_include_directories(loop_cockpit_test PRIVATE support)
avfed_add_test(NAME loop_control_test SOURCES unit/loop/control_test.cpp LIBS avfed_models_control avfed_model_config
  LABELS loop)
target_include_directories(loop_control_test PRIVATE support)
avfed_add_test(NAME loop_estimator_test SOURCES unit/loop/estimator_test.cpp
  LIBS avfed_models_estimator avfed_models_imu avfed_model_config LABELS loop)
target_include_directories(loop_estimator_test PRIVATE support)
# The pilot model with the federate layer's joystick and config reader.
avfed_add_test(NAME loop_pilot_test SOURCES unit/loop/pilot_test.cpp LIBS avfed_models_pilot avfed_model_config avfed_joystick
  LABELS loop)
target_include_directories(loop_pilot_test PRIVATE support)
avfed_add_test(NAME loop_msgs_test SOURCES unit/loop/loop_msgs_test.cpp LIBS avfed_models_loop_msgs LABELS loop)
avfed_add_test(NAME loop_closed_loop_test SOURCES unit/loop/closed_loop_test.cpp
  LIBS avfed_models_guidance avfed_models_control avfed_models_cockpit avfed_models_helicopter avfed_model_config
  LABELS loop)
# Record and replay federates: real processes over both vendors.
avfed_add_test(NAME record_federation_test SOURCES federation/record_test.cpp LIBS avfed_test_support avfed_mcap
  LABELS record TIMEOUT 300)
add_dependencies(record_federation_test avfed_test_programs)
# `avfed play` / `avfed echo`: the player logic without DDS, then real processes.
avfed_add_test(NAME playback_test SOURCES unit/replayer/playback_test.cpp
  LIBS avfed_playback avfed_mcap avfed_types_test avfed_types_test_cyclone LABELS record)
avfed_add_test(NAME play_federation_test SOURCES federation/play_test.cpp LIBS avfed_test_support avfed_mcap
  LABELS record TIMEOUT 120)
add_dependencies(play_federation_test avfed_test_programs)
# The same Node check on a file the recorder federate wrote (multirate, in-process, --record).
set(AVFED_RECORDED_NODE_DIR ${CMAKE_BINARY_DIR}/recorded_node_fixture)
add_test(NAME record_node_fixture
  COMMAND sh -c "$<TARGET_FILE:avfed> run ${AVFED_SOURCE_DIR}/tests/data/multirate.toml --executive inprocess --record ${AVFED_RECORDED_NODE_DIR}/src/multirate.mcap && $<TARGET_FILE:mcap_node_fixture> ${AVFED_RECORDED_NODE_DIR} --from ${AVFED_RECORDED_NODE_DIR}/src/multirate.mcap")
set_tests_properties(record_node_fixture PROPERTIES LABELS record FIXTURES_SETUP recorded_node_files TIMEOUT 60
  ENVIRONMENT AVFED_PLUGIN_PATH=${AVFED_TEST_PLUGIN_DIR})
if(NODE_EXECUTABLE)
  add_test(NAME record_node_check
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/node/mcap_check.mjs ${AVFED_RECORDED_NODE_DIR})
else()
  add_test(NAME record_node_check COMMAND ${CMAKE_COMMAND} -E echo "SKIP: node is not installed")
  set_tests_properties(record_node_check PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()
set_tests_properties(record_node_check PROPERTIES LABELS record FIXTURES_REQUIRED recorded_node_files
  SKIP_RETURN_CODE 77 TIMEOUT 120)
# The memo's example federation end to end.
avfed_add_test(NAME federation_loop_test SOURCES federation/loop_test.cpp
  LIBS avfed_test_support avfed_mcap avfed_types_loop avfed_types_sensors avfed_types_helicopter ${GeographicLib_LIBRARIES}
  LABELS "federation;loop" TIMEOUT 900)
target_include_directories(federation_loop_test PRIVATE ${GeographicLib_INCLUDE_DIRS})
add_dependencies(federation_loop_test avfed_test_programs)
# The memo's way of flying: the example's figures, the approach to the hover, the memo printout.
avfed_add_test(NAME federation_memo_flight_test SOURCES federation/memo_flight_test.cpp
  LIBS avfed_test_support avfed_mcap avfed_types_loop avfed_types_helicopter LABELS "federation;loop" TIMEOUT 600)
add_dependencies(federation_memo_flight_test avfed_test_programs)
# The SDK: install to a temporary prefix, build examples/energy_monitor against it with
# find_package(avfed), run it with the installed federates (in-process and federated, recorded).
add_test(NAME sdk_install_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR} ${AVFED_SOURCE_DIR}
          $<TARGET_FILE:mcap_node_fixture> ${NODE_EXECUTABLE})
set_tests_properties(sdk_install_test PROPERTIES LABELS "sdk;federation" TIMEOUT 600)
# Fixed-wing airplane : tables, data reader and physics against independent truths; the autopilot.
avfed_add_test(NAME fixedwing_test SOURCES unit/fixedwing/table_test.cpp unit/fixedwing/physics_test.cpp
  unit/fixedwing/autopilot_test.cpp LIBS avfed_model_config avfed_models_fixedwing avfed_models_fixedwing_autopilot
  LABELS fixedwing)
target_compile_definitions(fixedwing_test PRIVATE AVFED_TEST_SOURCE_DIR="${AVFED_SOURCE_DIR}")
avfed_add_test(NAME fixedwing_wire_test SOURCES unit/fixedwing/wire_fixedwing_test.cpp
  LIBS avfed_types_fixedwing avfed_types_fixedwing_cyclone avfed_types_fixedwing_fastdds LABELS fixedwing)
target_include_directories(fixedwing_wire_test PRIVATE support)
# The data files are the output of their generator (where each number's source is written).
add_test(NAME fixedwing_data_generated COMMAND ${Python3_EXECUTABLE} ${AVFED_SOURCE_DIR}/models/fixedwing/data/generate.py --check)
set_tests_properties(fixedwing_data_generated PROPERTIES LABELS fixedwing TIMEOUT 60)
# The Whirlwind airplane in the federation (scenarios/whirlwind-*.toml): digests against the
# in-process run on every vendor, physical sanity of each scenario, configuration errors.
avfed_add_test(NAME fixedwing_federation_test SOURCES federation/fixedwing_test.cpp LIBS avfed_test_support
  LABELS fixedwing federation TIMEOUT 600)
add_dependencies(fixedwing_federation_test avfed_test_programs)
# The deploy recipes: systemd unit verified, compose/Kubernetes manifests parsed against the hosts
# file, and that hosts file run on loopback with --hosts/--host only.
add_test(NAME deploy_check COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/deploy_check.sh
  ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy_check PROPERTIES LABELS "deploy;federation" TIMEOUT 300)
# The libFuzzer harnesses of build-fuzz (deploy/test.sh builds them), a few seconds each, with
# every regression input; skipped when that build is absent.
add_test(NAME fuzz_smoke COMMAND /bin/bash ${PROJECT_SOURCE_DIR}/fuzz/run.sh ${PROJECT_SOURCE_DIR}/build-fuzz 4)
set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77 TIMEOUT 300)
# Real time and hardware in the loop (docs/realtime.md, docs/hardware-proxy.md).
avfed_add_test(NAME realtime_histogram_test SOURCES unit/fedkit/realtime_test.cpp LIBS avfed_fedkit LABELS core)
avfed_add_test(NAME hardware_wire_test SOURCES unit/hardware/wire_test.cpp unit/hardware/wire_audit_test.cpp
  LIBS avfed_hardware_link avfed_types_hardware avfed_types_hardware_cyclone avfed_types_hardware_fastdds LABELS core hardware)
target_include_directories(hardware_wire_test PRIVATE support)
avfed_add_test(NAME hardware_test SOURCES hardware/hardware_test.cpp LIBS avfed_test_support avfed_mcap avfed_types_hardware
  LABELS hardware TIMEOUT 900)
add_dependencies(hardware_test avfed_test_programs avfed_hardware avfed-hwemu avfed-control-gains)
avfed_add_test(NAME realtime_test SOURCES realtime/realtime_test.cpp LIBS avfed_test_support LABELS realtime TIMEOUT 600)
add_dependencies(realtime_test avfed_test_programs avfed_hardware avfed-hwemu)
