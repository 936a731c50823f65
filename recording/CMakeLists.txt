# avfed_mcap: MCAP writer/reader (public MCAP spec), IDL-driven CDR decoding, info/export tools.
# No DDS code here: the recorder and replayer federates link this library.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)  # CRC-32 (crc32_z)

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
target_link_libraries(avfed_mcap PUBLIC avfed_codec PRIVATE PkgConfig::ZSTD ZLIB::ZLIB)


# Its libFuzzer harness (fuzz/mcap_reader_fuzz.cpp) is built by fuzz/ with AVFED_FUZZ.
