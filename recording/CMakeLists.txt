# avfed_mcap: MCAP writer/reader (public MCAP spec), IDL-driven CDR decoding, info/export tools.
# No DDS code here: the recorder and replayer federates link this library.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(avfed_mcap STATIC
  src/format.cpp
  src/crc32.cpp
  src/dds_channel.cpp
  src/writer.cpp
  src/reader.cpp
  src/cdr_idl.cpp
  src/tools.cpp
  src/report.cpp)
target_include_directories(avfed_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(avfed_mcap PUBLIC avfed_codec PRIVATE PkgConfig::ZSTD)


# libFuzzer harness (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DAVFED_MCAP_FUZZ=ON
option(AVFED_MCAP_FUZZ "Build the libFuzzer harness for the MCAP reader" OFF)
if(AVFED_MCAP_FUZZ)
  target_compile_options(avfed_mcap PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  add_executable(mcap_reader_fuzz fuzz/mcap_reader_fuzz.cpp)
  target_compile_options(mcap_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(mcap_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(mcap_reader_fuzz PRIVATE avfed_mcap)
endif()
