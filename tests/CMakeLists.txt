avfed_add_test(NAME clock_test SOURCES unit/clock/rational_test.cpp unit/clock/schedule_test.cpp
  LIBS avfed_clock LABELS core)
avfed_add_test(NAME random_test SOURCES unit/models/random_test.cpp LIBS avfed_models_common LABELS core)
avfed_add_test(NAME idl_codec_test SOURCES unit/idl/codec_test.cpp
  LIBS avfed_types_core avfed_types_core_cyclone avfed_types_core_fastdds LABELS core)
target_include_directories(idl_codec_test PRIVATE support)
avfed_add_test(NAME mcap_recording_test
  SOURCES unit/recording/mcap_roundtrip_test.cpp unit/recording/mcap_damage_test.cpp
          unit/recording/cdr_idl_test.cpp unit/recording/mcap_tools_test.cpp
  LIBS avfed_mcap avfed_types_core LABELS record)
# GCC 12 reports a false -Warray-bounds/-Wstringop-overflow inside avfed/codec.hpp's CdrWriter
# constructor (vector::insert of the 4-byte header, inlined); idl_codec_test shows the same.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mcap_recording_test PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
endif()
