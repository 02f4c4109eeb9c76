cmake_minimum_required(VERSION 3.20)
project(OFS LANGUAGES C CXX)

# One build. Targets: ofs_geometry (no GL: the model, builtin, io and exact rooms), ofs_render
# (no CGAL), ofs_core (the technique), ofs_reference (tests and benchmarks only),
# the CLI ofs, and ofs-viewer. Sources are picked up per room by glob, so adding a file to
# a room needs no edit here (re-run cmake; CONFIGURE_DEPENDS does it for you).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
endif()
add_compile_options(-Wall -Wextra)
option(OFS_SANITIZE "Build with ASan+UBSan" OFF)
if(OFS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CGAL REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(glfw3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(FCL IMPORTED_TARGET fcl)

# ---- geometry/: what things are, in four rooms, one library each (CGAL and OpenCASCADE only in
# their .cpp files). A room's headers are its public face, except those in an internal/ folder:
# each starts with an #error unless its room's private definition is set, so that including one
# from another room fails to compile (ctest Rooms.*).
find_package(Threads REQUIRED)
# geometry/: the model (scene, camera, raycast, mesh topology and builders). glm only in its
# headers; mesh_topology.cpp asks CGAL's exact collinearity predicate.
file(GLOB OFS_MODEL_SRC CONFIGURE_DEPENDS geometry/*.cpp)
add_library(ofs_model STATIC ${OFS_MODEL_SRC})
target_include_directories(ofs_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ofs_model PUBLIC glm::glm Threads::Threads PRIVATE CGAL::CGAL)
# geometry/builtin/: the built-in scenes.
file(GLOB OFS_BUILTIN_SRC CONFIGURE_DEPENDS geometry/builtin/*.cpp)
add_library(ofs_builtin STATIC ${OFS_BUILTIN_SRC})
target_link_libraries(ofs_builtin PUBLIC ofs_model)
# geometry/io/: files in and out (scene_io.h the one entry point; glTF, STL/OBJ/OFF/PLY through
# CGAL's readers, STEP/IGES/BREP through OpenCASCADE, whose headers are SYSTEM: they trip
# -Wdeprecated in C++17; the TK* libraries come with their dependencies).
file(GLOB OFS_IO_SRC CONFIGURE_DEPENDS geometry/io/*.cpp)
add_library(ofs_io STATIC ${OFS_IO_SRC})
find_package(OpenCASCADE REQUIRED CONFIG)
target_include_directories(ofs_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
set(OFS_OCCT_LIBS TKXDESTEP TKXDEIGES TKSTEP TKSTEPBase TKIGES TKXCAF TKLCAF TKCAF TKCDF TKXSBase TKShHealing
    TKMesh TKTopAlgo TKGeomBase TKBRep TKG3d TKG2d TKMath TKernel)
target_link_libraries(ofs_io PUBLIC ofs_model PRIVATE ofs_builtin CGAL::CGAL TinyGLTF::TinyGLTF
                      nlohmann_json::nlohmann_json ${OFS_OCCT_LIBS})
# geometry/exact/: the exact core (exact.h, stats.h, interference.h public; internal/ private).
# Its inner loops (the certified filters, time of impact, classify, certificates) at -O3: 2-3%
# off every drag step, the same answers (IEEE semantics kept: no fast-math, no FMA contraction,
# on any target; -frounding-math stays). Its structures are built on the machine's cores
# (geometry/parallel.h: std::thread).
file(GLOB OFS_EXACT_SRC CONFIGURE_DEPENDS geometry/exact/*.cpp)
add_library(ofs_exact STATIC ${OFS_EXACT_SRC})
target_compile_definitions(ofs_exact PRIVATE OFS_EXACT_INTERNAL)
set_source_files_properties(geometry/exact/filter.cpp geometry/exact/filter_line.cpp geometry/exact/pair_line.cpp
                            geometry/exact/toi.cpp geometry/exact/classify.cpp geometry/exact/certificates.cpp
                            geometry/exact/pairs.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
target_link_libraries(ofs_exact PUBLIC ofs_model PRIVATE CGAL::CGAL)
# All four, for the rooms above them.
add_library(ofs_geometry INTERFACE)
target_link_libraries(ofs_geometry INTERFACE ofs_model ofs_builtin ofs_io ofs_exact)
# tests/reference/: the brute-force and convex references (CGAL Epeck, no code shared with the
# exact core), linked by tests and benchmarks only.
file(GLOB OFS_REFERENCE_SRC CONFIGURE_DEPENDS tests/reference/*.cpp)
add_library(ofs_reference STATIC ${OFS_REFERENCE_SRC})
target_link_libraries(ofs_reference PUBLIC ofs_model PRIVATE CGAL::CGAL)

# ---- render/: how things look in pixels (no CGAL) ----
file(GLOB OFS_RENDER_SRC CONFIGURE_DEPENDS render/*.cpp)
add_library(ofs_render STATIC ${OFS_RENDER_SRC})
target_link_libraries(ofs_render PUBLIC ofs_geometry PkgConfig::EPOXY PkgConfig::EGL PRIVATE PkgConfig::STB)

# ---- src/core: how things move (the drag techniques) ----
file(GLOB OFS_CORE_SRC CONFIGURE_DEPENDS src/core/*.cpp)
if(OFS_CORE_SRC)
  add_library(ofs_core STATIC ${OFS_CORE_SRC})
  target_link_libraries(ofs_core PUBLIC ofs_render ofs_geometry)
else()
  add_library(ofs_core INTERFACE)
  target_link_libraries(ofs_core INTERFACE ofs_render ofs_geometry)
endif()

# ---- the CLI ----
file(GLOB OFS_CLI_SRC CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(ofs ${OFS_CLI_SRC})
target_link_libraries(ofs PRIVATE ofs_core nlohmann_json::nlohmann_json)

# ---- tests: one executable per tests/test_*.cpp, each registered with ctest ----
enable_testing()
include(GoogleTest)
file(GLOB OFS_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
foreach(t ${OFS_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_executable(${name} ${t})
  target_link_libraries(${name} PRIVATE ofs_core ofs_reference nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    OFS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    OFS_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    OFS_CLI="$<TARGET_FILE:ofs>")
  add_dependencies(${name} ofs)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# White-box tests of the exact core read its internal headers (the built arrays, the filter,
# point_in_solid): they are the room's own.
foreach(t test_exact_build test_exact_filter test_exact_shells)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE OFS_EXACT_INTERNAL)
    target_link_libraries(${t} PRIVATE CGAL::CGAL)
  endif()
endforeach()
# An internal header included from another room does not compile, and says why.
add_test(NAME Rooms.AnInternalHeaderOutsideItsRoomFailsToCompile
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${CMAKE_SOURCE_DIR}
                 ${CMAKE_SOURCE_DIR}/tests/rooms/includes_exact_internal.cpp)
set_tests_properties(Rooms.AnInternalHeaderOutsideItsRoomFailsToCompile PROPERTIES
                     PASS_REGULAR_EXPRESSION "geometry/exact/internal/ is private to the exact core")
# The code follows the project's .clang-format (clang-format 14; `make format` applies it).
find_program(OFS_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(OFS_CLANG_FORMAT)
  add_test(NAME Style.TheCodeFollowsClangFormat
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/format.sh --check ${OFS_CLANG_FORMAT})
else()
  message(WARNING "clang-format not found: the style test is not run (make deps installs it)")
endif()

# The viewer's view cameras, tested without a window.
if(TARGET test_viewer_views)
  target_sources(test_viewer_views PRIVATE src/viewer/views.cpp src/cli/cli_common.cpp)
endif()

# ---- benchmarks: one program per benchmarks/bench_*.cpp ----
file(GLOB OFS_BENCHES CONFIGURE_DEPENDS benchmarks/bench_*.cpp)
foreach(b ${OFS_BENCHES})
  get_filename_component(name ${b} NAME_WE)
  add_executable(${name} ${b})
  target_link_libraries(${name} PRIVATE ofs_core ofs_reference benchmark::benchmark)
  if(FCL_FOUND)
    target_link_libraries(${name} PRIVATE PkgConfig::FCL)
  endif()
  target_compile_definitions(${name} PRIVATE OFS_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
endforeach()
# The quick-mode benchmark test runs these programs: ctest's build must make them.
if(TARGET test_bench_quick)
  foreach(b ${OFS_BENCHES})
    get_filename_component(name ${b} NAME_WE)
    add_dependencies(test_bench_quick ${name})
  endforeach()
endif()

# ---- the viewer ----
file(GLOB OFS_VIEWER_SRC CONFIGURE_DEPENDS src/viewer/*.cpp)
if(OFS_VIEWER_SRC)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  # cli_common.cpp: the same camera rules (camera_for, fit_depth_range) as `ofs replay`.
  add_executable(ofs-viewer ${OFS_VIEWER_SRC} src/cli/cli_common.cpp)
  target_link_libraries(ofs-viewer PRIVATE ofs_core glfw PkgConfig::IMGUI PkgConfig::STB)
  # The viewer tests start ofs-viewer and compare with ofs replay: both must be current.
  foreach(t test_viewer test_viewer_input test_viewer_aids test_viewer_budget)
    if(TARGET ${t})
      add_dependencies(${t} ofs-viewer)
    endif()
  endforeach()
endif()
