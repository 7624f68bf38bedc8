# io/: the only code that includes hdf5.h. HDF5/XDMF writer and readers, quality reports
# (JSON + table) and pictures (cairo).
find_package(pugixml REQUIRED)  # libpugixml-dev, XDMF is XML
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME io SOURCES ${io_sources}
                DEPS aniquad::core HDF5::HDF5 MPI::MPI_C MPI::MPI_CXX nlohmann_json::nlohmann_json
                     PkgConfig::CAIRO fmt::fmt
                PRIVATE_DEPS pugixml::pugixml)
