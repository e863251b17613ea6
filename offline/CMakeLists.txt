# ringguard::offline — full solves, table generation and writers (models, HDF5, TBB).
add_library(ringguard_offline INTERFACE)
add_library(ringguard::offline ALIAS ringguard_offline)
target_include_directories(ringguard_offline INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ringguard_offline INTERFACE ringguard::models)
