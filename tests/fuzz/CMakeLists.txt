# libFuzzer targets (KENBAN_FUZZ=ON, clang only). Each target compiles the sources it needs itself
# with the fuzzer and sanitizer flags, instead of linking the normal (uninstrumented) libraries.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "KENBAN_FUZZ=ON needs clang (configure with CC=clang CXX=clang++): fuzz targets skipped")
  return()
endif()

set(KENBAN_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)

file(GLOB _fuzz_smf_src CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/midi_io/smf_*.cpp
  ${CMAKE_SOURCE_DIR}/src/music/*.cpp)
add_executable(fuzz_smf ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_smf.cpp ${_fuzz_smf_src})
target_include_directories(fuzz_smf PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_compile_options(fuzz_smf PRIVATE ${KENBAN_FUZZ_FLAGS} -g)
target_link_options(fuzz_smf PRIVATE ${KENBAN_FUZZ_FLAGS})
kenban_warnings(fuzz_smf)

find_package(pugixml REQUIRED)
file(GLOB _fuzz_musicxml_src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/music/*.cpp)
add_executable(fuzz_musicxml ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_musicxml.cpp ${CMAKE_SOURCE_DIR}/midi_io/musicxml.cpp
                             ${CMAKE_SOURCE_DIR}/midi_io/mxl_archive.cpp
                             ${_fuzz_musicxml_src})
target_include_directories(fuzz_musicxml PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_compile_options(fuzz_musicxml PRIVATE ${KENBAN_FUZZ_FLAGS} -g)
target_link_options(fuzz_musicxml PRIVATE ${KENBAN_FUZZ_FLAGS})
target_link_libraries(fuzz_musicxml PRIVATE pugixml::pugixml PkgConfig::LIBZIP)
kenban_warnings(fuzz_musicxml)
