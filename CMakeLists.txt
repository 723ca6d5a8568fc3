# kenban: one project. Sections: options, dependencies, libraries, executables, tests.
cmake_minimum_required(VERSION 3.25)
project(kenban VERSION 0.1.0 LANGUAGES CXX)

# --- options -------------------------------------------------------------
option(KENBAN_WITH_RENDER "Build the window and renderer (render/)" ON)
# KENBAN_WITH_USB (libusb device naming and hot-plug) is declared with kenban_midi below: it
# defaults to ON when libusb-1.0 is found.
option(KENBAN_WERROR "Treat warnings as errors" OFF)
option(KENBAN_SANITIZE "Build with ASan and UBSan" OFF)
option(KENBAN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(KENBAN_TESTS "Build the tests and benchmarks" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

function(kenban_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(KENBAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
    # GCC 12 reports std::string copies as overlapping memcpy at -O3 (a known false positive of
    # -Wrestrict in libstdc++ headers); it stays a warning there.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-error=restrict)
    endif()
  endif()
endfunction()

if(KENBAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies (Debian 12 packages; tools/setup.sh installs them) -----
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# --- libraries --------------------------------------------------------------
# kenban_core: the pure library (standard library, GLM, toml++ parsing of given text).
# One static library per module so that a module's tests link only what it needs.
set(KENBAN_CORE_MODULES config music keyboard hand fingering motion follow session)
foreach(mod IN LISTS KENBAN_CORE_MODULES)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${mod}/*.cpp)
  add_library(kenban_${mod} STATIC ${_src})
  target_include_directories(kenban_${mod} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  kenban_warnings(kenban_${mod})
endforeach()
target_link_libraries(kenban_config PUBLIC tomlplusplus::tomlplusplus)
target_link_libraries(kenban_music PUBLIC kenban_config)
target_link_libraries(kenban_keyboard PUBLIC kenban_config)
target_link_libraries(kenban_hand PUBLIC kenban_config glm::glm)
target_link_libraries(kenban_fingering PUBLIC kenban_music kenban_keyboard kenban_hand)
target_link_libraries(kenban_motion PUBLIC kenban_fingering kenban_music kenban_keyboard kenban_hand glm::glm)
target_link_libraries(kenban_follow PUBLIC kenban_music)
target_link_libraries(kenban_session PUBLIC kenban_follow kenban_fingering kenban_motion)

# Default configs embedded from config/, so that the built-in defaults are the shipped files.
function(kenban_embed target file symbol namespace)
  get_filename_component(_base ${file} NAME_WE)
  set(_out ${CMAKE_BINARY_DIR}/generated/${symbol}.cpp)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${_out} -DSYMBOL=${symbol} -DNAMESPACE=${namespace}
            -P ${CMAKE_SOURCE_DIR}/tools/embed.cmake
    DEPENDS ${file} ${CMAKE_SOURCE_DIR}/tools/embed.cmake)
  target_sources(${target} PRIVATE ${_out})
endfunction()
kenban_embed(kenban_fingering ${CMAKE_SOURCE_DIR}/config/costs/speed.toml embeddedSpeedCostToml kenban)

add_library(kenban_core INTERFACE)
target_link_libraries(kenban_core INTERFACE kenban_session kenban_follow kenban_motion kenban_fingering kenban_music kenban_keyboard kenban_hand kenban_config)

# kenban_midi: Standard MIDI Files, MusicXML (pugixml; .mxl archives with libzip), live input (RtMidi: ALSA and JACK), USB
# device names and hot-plug (libusb), replay of a file as a live source, the event ring, take recording.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(pugixml REQUIRED)
pkg_check_modules(RTMIDI REQUIRED IMPORTED_TARGET rtmidi)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
pkg_check_modules(LIBUSB QUIET IMPORTED_TARGET libusb-1.0)
option(KENBAN_WITH_USB "Build libusb device naming and hot-plug" ${LIBUSB_FOUND})
if(KENBAN_WITH_USB AND NOT LIBUSB_FOUND)
  message(FATAL_ERROR "KENBAN_WITH_USB is ON but libusb-1.0 was not found (apt-get install libusb-1.0-0-dev)")
endif()
file(GLOB KENBAN_MIDI_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/midi_io/*.cpp)
add_library(kenban_midi STATIC ${KENBAN_MIDI_SRC})
target_include_directories(kenban_midi PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(kenban_midi PUBLIC kenban_music PRIVATE PkgConfig::RTMIDI Threads::Threads pugixml::pugixml PkgConfig::LIBZIP)
if(KENBAN_WITH_USB)
  target_link_libraries(kenban_midi PRIVATE PkgConfig::LIBUSB)
  target_compile_definitions(kenban_midi PRIVATE KENBAN_HAVE_LIBUSB=1)
endif()
kenban_warnings(kenban_midi)

# kenban_render (render/): the window. Three parts, so that what needs no GL is tested with none:
#   render/model  the scene model: the session's snapshot turned into what a frame shows (pure)
#   render/ui     the practice screen's Dear ImGui panels and their logic (ImGui, no GL)
#   render/gl     the GL 3.3 scene, the window and offscreen contexts (GLFW, EGL), images and video
if(KENBAN_WITH_RENDER)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  pkg_check_modules(OPENGL REQUIRED IMPORTED_TARGET opengl)
  function(kenban_render_part target dir)
    file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/${dir}/*.cpp)
    if(NOT _src)
      return()
    endif()
    add_library(${target} STATIC ${_src})
    target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARGN})
    kenban_warnings(${target})
  endfunction()
  kenban_render_part(kenban_scene model kenban_core)
  kenban_render_part(kenban_ui ui kenban_core PkgConfig::IMGUI)
  kenban_render_part(kenban_render gl kenban_core PkgConfig::IMGUI PkgConfig::GLFW PkgConfig::EGL
                     PkgConfig::OPENGL ${CMAKE_DL_LIBS})
  if(TARGET kenban_render)
    target_compile_definitions(kenban_render PUBLIC GL_GLEXT_PROTOTYPES=1 GLFW_INCLUDE_NONE=1)
    foreach(_part kenban_scene kenban_ui)
      if(TARGET ${_part})
        target_link_libraries(kenban_render PUBLIC ${_part})
      endif()
    endforeach()
  endif()
endif()

# --- the default piece, generated from its text source and embedded -------------
add_executable(kenban_score2mid tools/score2mid.cpp)
target_link_libraries(kenban_score2mid PRIVATE kenban_midi)
kenban_warnings(kenban_score2mid)
set(KENBAN_DEFAULT_SCORE ${CMAKE_SOURCE_DIR}/config/pieces/bwv846.score)
set(KENBAN_DEFAULT_MID ${CMAKE_BINARY_DIR}/generated/bwv846.mid)
set(KENBAN_DEFAULT_CPP ${CMAKE_BINARY_DIR}/generated/default_piece.cpp)
add_custom_command(
  OUTPUT ${KENBAN_DEFAULT_MID}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND kenban_score2mid ${KENBAN_DEFAULT_SCORE} ${KENBAN_DEFAULT_MID}
  DEPENDS kenban_score2mid ${KENBAN_DEFAULT_SCORE}
  COMMENT "Generating the default piece from its text score")
add_custom_command(
  OUTPUT ${KENBAN_DEFAULT_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${KENBAN_DEFAULT_MID} -DOUT=${KENBAN_DEFAULT_CPP} -DSYMBOL=kDefaultPieceMid
          -DNAMESPACE=kenban::app
          -P ${CMAKE_SOURCE_DIR}/tools/embed.cmake
  DEPENDS ${KENBAN_DEFAULT_MID} ${CMAKE_SOURCE_DIR}/tools/embed.cmake)

# --- executables ----------------------------------------------------------------
file(GLOB KENBAN_APP_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
if(NOT TARGET kenban_render)
  # Without the renderer: no window and no `kenban render`.
  list(FILTER KENBAN_APP_SRC EXCLUDE REGEX "/(window|render)_cmd\\.cpp$")
endif()
add_library(kenban_app STATIC ${KENBAN_APP_SRC} ${KENBAN_DEFAULT_CPP})
if(TARGET kenban_render)
  target_link_libraries(kenban_app PUBLIC kenban_render)
  target_compile_definitions(kenban_app PUBLIC KENBAN_HAVE_RENDER=1)
endif()
target_include_directories(kenban_app PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_link_libraries(kenban_app PUBLIC kenban_core kenban_midi CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(kenban_app PRIVATE KENBAN_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config"
                                              KENBAN_VERSION="${PROJECT_VERSION}")
kenban_warnings(kenban_app)
add_executable(kenban tools/kenban_main.cpp)
target_link_libraries(kenban PRIVATE kenban_app)
kenban_warnings(kenban)
# The live engine's latency and endurance on the corpus performances (tools/live_figures.cpp).
add_executable(kenban_live_figures tools/live_figures.cpp)
target_link_libraries(kenban_live_figures PRIVATE kenban_core kenban_midi)
target_compile_definitions(kenban_live_figures PRIVATE KENBAN_CORPUS_DEFAULT="${CMAKE_SOURCE_DIR}/../shared/corpus")
kenban_warnings(kenban_live_figures)

# The window's figures: frame time in the busiest scene and input to pixels (tools/window_figures.cpp).
if(TARGET kenban_render)
  add_executable(kenban_window_figures tools/window_figures.cpp tests/support/xvfb_server.cpp)
  target_include_directories(kenban_window_figures PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_link_libraries(kenban_window_figures PRIVATE kenban_app)
  target_compile_definitions(kenban_window_figures PRIVATE KENBAN_CORPUS_DEFAULT="${CMAKE_SOURCE_DIR}/../shared/corpus")
  kenban_warnings(kenban_window_figures)
endif()

# --- tests ------------------------------------------------------------------
if(KENBAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KENBAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
