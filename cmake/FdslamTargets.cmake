# Helpers shared by every fdslam module.

# Warnings as errors on our own targets only (never global flags: third-party headers stay quiet).
function(fdslam_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror
                                           -Wno-error=deprecated-declarations)
endfunction()

# fdslam_module(NAME DEPS...) builds library fdslam_NAME from src/fdslam/NAME/*.cpp.
# Public include root is src/, so headers are included as "fdslam/NAME/header.hpp".
function(fdslam_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(fdslam_${name} STATIC ${sources})
  add_library(fdslam::${name} ALIAS fdslam_${name})
  target_include_directories(fdslam_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fdslam_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_features(fdslam_${name} PUBLIC cxx_std_20)
  fdslam_warnings(fdslam_${name})
endfunction()

# fdslam_module_tests(NAME LIBS...) builds test_NAME from tests/NAME/*.cpp and registers each test with CTest.
function(fdslam_module_tests name)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ${ARGN} fdslam_testing GTest::gtest_main GTest::gmock)
  fdslam_warnings(test_${name})
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "FDSLAM_DATA_DIR=${FDSLAM_DATA_DIR}"
                                  TIMEOUT 600)  # a hang fails (the slowest test takes ~2 min here)
endfunction()
