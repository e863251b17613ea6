# ringguard::offline — full solves, table generation and writers (models, HDF5, Eigen).
# Never linked by the daemon (tools/CMakeLists.txt checks it at configure time).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(TBB REQUIRED)

add_library(ringguard_offline STATIC
  src/ring_fe.cpp
  src/cycle.cpp
  src/h5_writer.cpp
  src/cycle_output.cpp
  src/thermal_fe.cpp
  src/thermal_rom.cpp
  src/thermal_loads.cpp
  src/thermal_stress.cpp
  src/ring_tables.cpp
  src/estimator_validation.cpp
  src/artefact_writer.cpp
  src/sapphire_model.cpp
)
add_library(ringguard::offline ALIAS ringguard_offline)
target_include_directories(ringguard_offline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ringguard_offline PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(ringguard_offline PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(ringguard_offline PUBLIC ringguard::models Eigen3::Eigen
                                        PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES} TBB::tbb)
ringguard_warnings(ringguard_offline)
