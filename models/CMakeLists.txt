# ringguard::models — physics kernels. Depends on Eigen only: no files, sockets, threads,
# clocks, logging or exceptions on RT-facing paths. tests/unit/test_include_boundary.cpp
# enforces the include rule; `cmake -S models -B build/models-alone` builds this room on its
# own to prove it needs nothing else.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(ringguard_models VERSION 0.1.0 LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  option(RINGGUARD_WERROR "Treat compiler warnings as errors" OFF)
  list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../tools/cmake)
  include(RingguardWarnings)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

add_library(ringguard_models STATIC
  src/kinematics.cpp
  src/greenwood_tripp.cpp
  src/lubricant.cpp
  src/wear.cpp
  src/ring_face.cpp
  src/ring_section.cpp
  src/evaporation.cpp
  src/bore_film.cpp
  src/engine_config.cpp
  src/sapphire_risk.cpp
  src/cylinder_estimator.cpp
  src/cylinder_pressure.cpp
  src/ring_tables.cpp
  src/ring_estimator.cpp
  src/artefact_schema.cpp
  src/artefact_checksum.cpp
  src/artefact_views.cpp
)
add_library(ringguard::models ALIAS ringguard_models)
target_include_directories(ringguard_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ringguard_models PUBLIC Eigen3::Eigen)
target_compile_features(ringguard_models PUBLIC cxx_std_20)
set_target_properties(ringguard_models PROPERTIES POSITION_INDEPENDENT_CODE ON)
ringguard_warnings(ringguard_models)
