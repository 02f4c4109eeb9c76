cmake_minimum_required(VERSION 3.20)
project(OFS LANGUAGES C CXX)

# One build. Targets: ofs_geometry (no GL), ofs_render (no CGAL), ofs_core (the technique),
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

# ---- geometry/: what things are (CGAL lives only in its .cpp files) ----
file(GLOB OFS_GEOMETRY_SRC CONFIGURE_DEPENDS geometry/*.cpp)
add_library(ofs_geometry STATIC ${OFS_GEOMETRY_SRC})
# The exact core's inner loops (the certified filters, time of impact, classify, certificates)
# at -O3: 2-3% off every drag step, the same answers (IEEE semantics kept: no fast-math, no
# FMA contraction, on any target; -frounding-math stays).
set_source_files_properties(geometry/exact_filter.cpp geometry/exact_filter_line.cpp geometry/exact_pair_line.cpp
                            geometry/exact_toi.cpp geometry/exact_classify.cpp geometry/exact_certificates.cpp
                            geometry/exact_pairs.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
target_include_directories(ofs_geometry PUBLIC ${CMAKE_SOURCE_DIR})
# The exact structures are built on the machine's cores (geometry/parallel.h: std::thread).
find_package(Threads REQUIRED)
target_link_libraries(ofs_geometry PUBLIC glm::glm Threads::Threads PRIVATE CGAL::CGAL TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
# OpenCASCADE (STEP, IGES, BREP import) is used only by geometry/cad_load.cpp. Its headers are
# SYSTEM (they trip -Wdeprecated in C++17); the TK* libraries come with their dependencies.
find_package(OpenCASCADE REQUIRED CONFIG)
target_include_directories(ofs_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
set(OFS_OCCT_LIBS TKXDESTEP TKXDEIGES TKSTEP TKSTEPBase TKIGES TKXCAF TKLCAF TKCAF TKCDF TKXSBase TKShHealing
    TKMesh TKTopAlgo TKGeomBase TKBRep TKG3d TKG2d TKMath TKernel)
target_link_libraries(ofs_geometry PRIVATE ${OFS_OCCT_LIBS})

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
  target_link_libraries(${name} PRIVATE ofs_core nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    OFS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    OFS_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    OFS_CLI="$<TARGET_FILE:ofs>")
  add_dependencies(${name} ofs)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The viewer's view cameras, tested without a window.
if(TARGET test_viewer_views)
  target_sources(test_viewer_views PRIVATE src/viewer/views.cpp src/cli/cli_common.cpp)
endif()

# ---- benchmarks: one program per benchmarks/bench_*.cpp ----
file(GLOB OFS_BENCHES CONFIGURE_DEPENDS benchmarks/bench_*.cpp)
foreach(b ${OFS_BENCHES})
  get_filename_component(name ${b} NAME_WE)
  add_executable(${name} ${b})
  target_link_libraries(${name} PRIVATE ofs_core benchmark::benchmark)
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
