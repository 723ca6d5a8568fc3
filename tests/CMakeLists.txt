# Tests: one GoogleTest executable per folder, so that a module's tests link only what they need.
find_package(GTest REQUIRED)
include(GoogleTest)

set(KENBAN_CORPUS_DEFAULT ${CMAKE_SOURCE_DIR}/../shared/corpus)

function(kenban_test name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(${name} ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    KENBAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    KENBAN_CORPUS_DEFAULT="${KENBAN_CORPUS_DEFAULT}"
    KENBAN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  kenban_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

kenban_test(test_music music kenban_music)
kenban_test(test_keyboard keyboard kenban_keyboard)
kenban_test(test_hand hand kenban_hand)
kenban_test(test_fingering fingering kenban_fingering kenban_midi nlohmann_json::nlohmann_json)
kenban_test(test_motion motion kenban_motion kenban_midi)
kenban_test(test_midi_io midi_io kenban_midi PkgConfig::LIBZIP)
kenban_test(test_follow follow kenban_follow kenban_midi)
kenban_test(test_session session kenban_session kenban_midi)
kenban_test(test_app app kenban_app nlohmann_json::nlohmann_json)
if(TARGET test_app)
  target_sources(test_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/xvfb_server.cpp
                                  ${CMAKE_CURRENT_SOURCE_DIR}/support/jack_server.cpp)  # the window's tests
endif()
# The window (render/): the scene model and the practice screen's logic with no window, and the
# GL scene drawn offscreen (EGL surfaceless, else a hidden window under $DISPLAY) and compared.
if(TARGET kenban_scene)
  kenban_test(test_render_model render_model kenban_scene kenban_midi)
endif()
if(TARGET kenban_ui)
  kenban_test(test_render_ui render_ui kenban_ui)
endif()
if(TARGET kenban_render)
  kenban_test(test_render render kenban_render kenban_midi)
  target_sources(test_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/xvfb_server.cpp)
endif()
if(TARGET kenban AND TARGET test_app)
  add_dependencies(test_app kenban)
endif()
# Live MIDI: ports, USB names, replay, and JACK tests that run the kenban executable (a private
# jackd per test; skipped without jackd). They measure timing, so they share one resource lock:
# ctest never runs two of them at once.
file(GLOB _live_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/live/*.cpp)
add_executable(test_live ${_live_src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp
                         ${CMAKE_CURRENT_SOURCE_DIR}/support/jack_server.cpp)
target_include_directories(test_live PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(test_live PRIVATE kenban_midi GTest::gtest GTest::gtest_main)
target_compile_definitions(test_live PRIVATE
  KENBAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  KENBAN_CORPUS_DEFAULT="${KENBAN_CORPUS_DEFAULT}"
  KENBAN_BINARY_DIR="${CMAKE_BINARY_DIR}")
kenban_warnings(test_live)
gtest_discover_tests(test_live DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RESOURCE_LOCK kenban_live_midi)
if(TARGET kenban)
  add_dependencies(test_live kenban)
endif()

# Benchmarks (Google Benchmark): built here, run by tools/bench.sh, not by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(_bench)
    add_executable(kenban_bench ${_bench} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(kenban_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_link_libraries(kenban_bench PRIVATE kenban_core kenban_midi benchmark::benchmark)
    target_compile_definitions(kenban_bench PRIVATE
      KENBAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}" KENBAN_CORPUS_DEFAULT="${KENBAN_CORPUS_DEFAULT}"
      KENBAN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  endif()
endif()

# One hour of corpus performances through the event ring, the take journal and the session, as
# fast as the computer goes: no event lost, resident memory grown by less than 5 MB.
if(TARGET kenban_live_figures)
  add_test(NAME live_endurance_hour COMMAND kenban_live_figures endurance --minutes 60)
  set_tests_properties(live_endurance_hour PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# Short fuzz runs of the MIDI file and MusicXML readers (clang, libFuzzer, ASan + UBSan), part of
# the suite. They share build-fuzz/, so they run one after the other.
find_program(KENBAN_CLANGXX clang++)
if(KENBAN_CLANGXX)
  add_test(NAME fuzz_smf_short COMMAND ${CMAKE_SOURCE_DIR}/tools/fuzz.sh smf 60)
  add_test(NAME fuzz_musicxml_short COMMAND ${CMAKE_SOURCE_DIR}/tools/fuzz.sh musicxml 45)
  set_tests_properties(fuzz_smf_short fuzz_musicxml_short PROPERTIES TIMEOUT 900 RESOURCE_LOCK build_fuzz)
endif()
