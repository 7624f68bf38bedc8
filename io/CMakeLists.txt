# io/: the only code that includes hdf5.h. HDF5/XDMF writer and readers, quality reports
# (JSON + table) and pictures (cairo).
find_package(pugixml REQUIRED)  # libpugixml-dev, XDMF is XML
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# HDF5, MPI and cairo are private: a user of the readers or of the API compiles without their
# flags (only write_h5.hpp, the collective writer, includes mpi.h: its users link MPI).
aniquad_library(NAME io SOURCES ${io_sources}
                DEPS aniquad::core nlohmann_json::nlohmann_json
                PRIVATE_DEPS HDF5::HDF5 MPI::MPI_C MPI::MPI_CXX PkgConfig::CAIRO fmt::fmt pugixml::pugixml)
