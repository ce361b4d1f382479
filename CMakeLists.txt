cmake_minimum_required(VERSION 3.25)
project(railquake VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAILQUAKE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RAILQUAKE_WERROR "Treat warnings as errors" OFF)

find_program(RAILQUAKE_CCACHE ccache)
if(RAILQUAKE_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RAILQUAKE_CCACHE})
endif()

add_compile_options(-Wall -Wextra)
if(RAILQUAKE_WERROR)
  add_compile_options(-Werror)
endif()
if(RAILQUAKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer builds of the reader fuzz targets (tests/fuzz, docs/fuzz.md): clang only; every
# source gets libFuzzer's coverage instrumentation, the targets link -fsanitize=fuzzer. without
# it the same targets are built with a standalone driver of ours (any compiler, ctest).
option(RAILQUAKE_FUZZ "Build the fuzz targets with libFuzzer (clang only)" OFF)
if(RAILQUAKE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAILQUAKE_FUZZ=ON needs clang (CXX=clang++); see docs/fuzz.md")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
find_package(GTest REQUIRED)
# MPI (optional): `mpirun -n N railquake batch ...` hands the cases out from rank 0
# (docs/batch.md); without it the build works the same, batches run locally.
enable_language(C)
find_package(MPI COMPONENTS C)
# NLopt (guard design, `railquake optimize`): its C interface, nlopt.h (Debian: libnlopt-dev,
# pulled in by libnlopt-cxx-dev); pkg-config first, else a plain library search.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(NLOPT QUIET IMPORTED_TARGET nlopt)
endif()
if(TARGET PkgConfig::NLOPT)
  set(RAILQUAKE_NLOPT PkgConfig::NLOPT)
else()
  find_library(NLOPT_LIBRARY NAMES nlopt nlopt_cxx)
  find_path(NLOPT_INCLUDE_DIR nlopt.h)
  if(NOT NLOPT_LIBRARY OR NOT NLOPT_INCLUDE_DIR)
    message(FATAL_ERROR "NLopt not found (needed by railquake optimize): install it "
                        "(Debian/Ubuntu: apt-get install libnlopt-cxx-dev; see scripts/setup.sh) "
                        "or point CMAKE_PREFIX_PATH at it")
  endif()
  add_library(railquake_nlopt INTERFACE)
  target_include_directories(railquake_nlopt INTERFACE ${NLOPT_INCLUDE_DIR})
  target_link_libraries(railquake_nlopt INTERFACE ${NLOPT_LIBRARY})
  set(RAILQUAKE_NLOPT railquake_nlopt)
endif()

# the layers, one static library each, each linking only those below it (docs/architecture.md):
#   core -> solvers -> io (studies/io: the file readers) -> output (studies/output: staging,
#   recorder, VTK, plots, processes) -> studies (the study kinds, batch, optimize, boundary)
#   -> verification (checks, reports, benches) -> cli (studies/cli: the commands, main.cpp).
# the top-level folders are fixed by the design card, so io, output and cli live under
# studies/ as folders of their own. two checks keep the rooms apart: every layer is linked
# whole into an executable of its own with only the layers below (layer_link_*: a call into
# a higher layer fails to link), and a ctest test reads every #include (tests/check_layers.cmake:
# an include of a higher layer's header fails, also for inline code).
set(RAILQUAKE_LAYERS core solvers io output studies verification cli)
set(RAILQUAKE_LAYER_DIR_core core)
set(RAILQUAKE_LAYER_DIR_solvers solvers)
set(RAILQUAKE_LAYER_DIR_io studies/io)
set(RAILQUAKE_LAYER_DIR_output studies/output)
set(RAILQUAKE_LAYER_DIR_studies studies)
set(RAILQUAKE_LAYER_DIR_verification verification)
set(RAILQUAKE_LAYER_DIR_cli studies/cli)

# the source and binary paths live in a generated header (railquake_config.h), not in the
# compile flags, so that a compiler cache (ccache, used when found) serves every clone
configure_file(${PROJECT_SOURCE_DIR}/core/build_config.h.in
               ${PROJECT_BINARY_DIR}/generated/railquake_config.h @ONLY)

function(railquake_layer_sources layer out)
  set(dir ${PROJECT_SOURCE_DIR}/${RAILQUAKE_LAYER_DIR_${layer}})
  if(layer STREQUAL "studies")
    # studies/ without its sub-layers io/, output/, cli/
    file(GLOB top CONFIGURE_DEPENDS ${dir}/*.cpp)
    file(GLOB_RECURSE sub CONFIGURE_DEPENDS ${dir}/batch/*.cpp ${dir}/optimize/*.cpp)
    set(srcs ${top} ${sub})
  else()
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  endif()
  list(FILTER srcs EXCLUDE REGEX ".*/studies/cli/main\\.cpp$")
  # the one source that includes mpi.h is compiled apart (with MPI's flags), so that the
  # other sources' flags, and their compiler-cache entries, are the same with or without MPI
  list(FILTER srcs EXCLUDE REGEX ".*/studies/batch/mpi_executor\\.cpp$")
  # the counting malloc is linked into the programs that count (railquake, the tests), not
  # into the libraries
  list(FILTER srcs EXCLUDE REGEX ".*/studies/cli/allocation_counter\\.cpp$")
  set(${out} ${srcs} PARENT_SCOPE)
endfunction()

# unity build (RAILQUAKE_UNITY, on by default): the sources of a layer are compiled a few at a
# time in one translation unit, which parses Eigen, nlohmann_json and the standard headers
# once a batch instead of once a file (docs/build.md: the full build's CPU time with and
# without). file-local names (anonymous namespaces, using-declarations) must not clash with
# a neighbour's: a clash is a compile error ("redefinition of ... {anonymous}::..."): rename
# it (docs/build.md). RAILQUAKE_UNITY_SKIP: the sources compiled on their own.
option(RAILQUAKE_UNITY "Unity build of the libraries and the tests" ON)
set(RAILQUAKE_UNITY_BATCH 8 CACHE STRING "Sources per unity translation unit (0: a whole library in one)")
# the yardstick of `railquake bench sdof` (a hand-written loop) is compiled on its own: in a
# unity unit its code, and its time, changed with the neighbours a batch gave it (12 to 20
# ns a step in three builds of the same source)
set(RAILQUAKE_UNITY_SKIP verification/bench_sdof.cpp)
if(RAILQUAKE_UNITY AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # a class of one source that holds a type of its anonymous namespace: fine in the source,
  # but g++ warns once the source is #included into a unity file
  add_compile_options(-Wno-subobject-linkage)
endif()
function(railquake_unity target)
  if(RAILQUAKE_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${RAILQUAKE_UNITY_BATCH})
  endif()
endfunction()
foreach(f ${RAILQUAKE_UNITY_SKIP})
  set_source_files_properties(${PROJECT_SOURCE_DIR}/${f} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endforeach()

add_library(railquake_mpi OBJECT ${PROJECT_SOURCE_DIR}/studies/batch/mpi_executor.cpp)
target_include_directories(railquake_mpi PRIVATE ${PROJECT_SOURCE_DIR}
                           ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(railquake_mpi PRIVATE nlohmann_json::nlohmann_json)
if(MPI_C_FOUND)
  target_compile_definitions(railquake_mpi PRIVATE RAILQUAKE_HAVE_MPI)
  target_link_libraries(railquake_mpi PRIVATE MPI::MPI_C)
  find_program(RAILQUAKE_MPIRUN NAMES mpirun mpiexec)
endif()

set(below "")
foreach(layer ${RAILQUAKE_LAYERS})
  railquake_layer_sources(${layer} srcs)
  if(layer STREQUAL "studies")
    list(APPEND srcs $<TARGET_OBJECTS:railquake_mpi>)
  endif()
  add_library(railquake_${layer} STATIC ${srcs})
  railquake_unity(railquake_${layer})
  target_include_directories(railquake_${layer} PUBLIC ${PROJECT_SOURCE_DIR}
                             ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(railquake_${layer} PUBLIC ${below})
  set(below railquake_${layer})
endforeach()
target_link_libraries(railquake_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(railquake_solvers PUBLIC
  SUNDIALS::cvode_shared SUNDIALS::ida_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
  SUNDIALS::sunnonlinsolnewton_shared)
target_link_libraries(railquake_studies PUBLIC ${RAILQUAKE_NLOPT})
if(MPI_C_FOUND)
  target_link_libraries(railquake_studies PUBLIC $<LINK_ONLY:MPI::MPI_C>)
endif()
target_link_libraries(railquake_cli PUBLIC CLI11::CLI11)
# everything, for the tests
add_library(railquake_lib INTERFACE)
target_link_libraries(railquake_lib INTERFACE railquake_cli)

# the link check: each layer whole, with only the layers below it
foreach(layer ${RAILQUAKE_LAYERS})
  add_executable(layer_link_${layer} ${PROJECT_SOURCE_DIR}/tests/layer_link_main.cpp)
  target_link_libraries(layer_link_${layer} PRIVATE
                        "$<LINK_LIBRARY:WHOLE_ARCHIVE,railquake_${layer}>")
endforeach()

# the counting malloc of `railquake bench jacobian` and the tests' allocation counts
add_library(railquake_allocation_counter OBJECT ${PROJECT_SOURCE_DIR}/studies/cli/allocation_counter.cpp)
target_include_directories(railquake_allocation_counter PRIVATE ${PROJECT_SOURCE_DIR})
add_executable(railquake studies/cli/main.cpp $<TARGET_OBJECTS:railquake_allocation_counter>)
target_link_libraries(railquake PRIVATE railquake_cli)

enable_testing()
add_subdirectory(tests)
