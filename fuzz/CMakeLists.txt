# Standalone build of the libFuzzer target fuzz_load (scripts/fuzz.sh configures it with clang;
# not part of the main build). The loader's sources (geometry/, geometry/io/ and
# geometry/builtin/: the model and the loaders; not the exact core, which load_scene does not
# use) are compiled with -fsanitize=fuzzer-no-link,address,undefined, the target itself with
# -fsanitize=fuzzer.
cmake_minimum_required(VERSION 3.20)
project(OFS_FUZZ LANGUAGES C CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: configure with clang (CXX=clang++); libFuzzer is clang's")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
endif()
get_filename_component(OFS_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
find_package(CGAL REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCASCADE REQUIRED CONFIG)  # geometry/io/cad_load.cpp (STEP, IGES, BREP)

set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
file(GLOB GEOMETRY_SRC CONFIGURE_DEPENDS ${OFS_ROOT}/geometry/*.cpp ${OFS_ROOT}/geometry/io/*.cpp
     ${OFS_ROOT}/geometry/builtin/*.cpp)
add_library(ofs_geometry_fuzz STATIC ${GEOMETRY_SRC})
target_include_directories(ofs_geometry_fuzz PUBLIC ${OFS_ROOT})
target_compile_options(ofs_geometry_fuzz PRIVATE ${SAN} -fsanitize=fuzzer-no-link)
target_include_directories(ofs_geometry_fuzz SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(ofs_geometry_fuzz PUBLIC glm::glm CGAL::CGAL TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
  TKXDESTEP TKXDEIGES TKSTEP TKSTEPBase TKIGES TKXCAF TKLCAF TKCAF TKCDF TKXSBase TKShHealing TKMesh TKTopAlgo
  TKGeomBase TKBRep TKG3d TKG2d TKMath TKernel)

add_executable(fuzz_load fuzz_load.cpp)
target_compile_options(fuzz_load PRIVATE ${SAN} -fsanitize=fuzzer)
target_link_options(fuzz_load PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_load PRIVATE ofs_geometry_fuzz)
