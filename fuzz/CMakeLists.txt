# libFuzzer targets (configure with CXX=clang++ -DFDSLAM_BUILD_FUZZERS=ON). Only this folder needs clang; the
# normal build never enters it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FDSLAM_BUILD_FUZZERS needs clang (configure with CXX=clang++); found ${CMAKE_CXX_COMPILER_ID}")
endif()

# Instrument the libraries under test too, so libFuzzer sees coverage inside the parsers and ASan checks them;
# -UNDEBUG keeps the asserts on (programmer errors) whatever the build type.
foreach(lib fdslam_core fdslam_io fdslam_map)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g -UNDEBUG)
endforeach()

function(fdslam_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer -g -UNDEBUG)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
  fdslam_warnings(${name})
endfunction()

fdslam_fuzzer(fuzz_text_parsers fdslam::io)
fdslam_fuzzer(fuzz_volume_codec fdslam::map PkgConfig::XXHASH)
