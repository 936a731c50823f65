avfed_add_test(NAME clock_test SOURCES unit/clock/rational_test.cpp unit/clock/schedule_test.cpp
  LIBS avfed_clock LABELS core)
avfed_add_test(NAME random_test SOURCES unit/models/random_test.cpp LIBS avfed_models_common LABELS core)
avfed_add_test(NAME idl_codec_test SOURCES unit/idl/codec_test.cpp
  LIBS avfed_types_core avfed_types_core_cyclone avfed_types_core_fastdds LABELS core)
target_include_directories(idl_codec_test PRIVATE support)

# Helicopter and winds (issue 3): pure models, the STABDER tool and the wire types.
avfed_add_test(NAME helicopter_wire_test SOURCES unit/helicopter/wire_test.cpp
  LIBS avfed_types_helicopter avfed_types_helicopter_cyclone avfed_types_helicopter_fastdds avfed_models_helicopter_msg
  LABELS helicopter)
target_include_directories(helicopter_wire_test PRIVATE support)
avfed_add_test(NAME helicopter_stabder_test SOURCES unit/helicopter/stabder_test.cpp unit/helicopter/rotor_test.cpp
  LIBS avfed_stabder LABELS helicopter)
target_compile_definitions(helicopter_stabder_test PRIVATE AVFED_TEST_SOURCE_DIR="${AVFED_SOURCE_DIR}")
avfed_add_test(NAME helicopter_model_test SOURCES unit/helicopter/helicopter_test.cpp
  LIBS avfed_models_helicopter avfed_models_winds LABELS helicopter)
target_compile_definitions(helicopter_model_test PRIVATE AVFED_TEST_SOURCE_DIR="${AVFED_SOURCE_DIR}")
avfed_add_test(NAME helicopter_winds_test SOURCES unit/helicopter/winds_test.cpp LIBS avfed_models_winds LABELS helicopter)
