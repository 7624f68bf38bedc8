// io_mpi_tests: run under mpiexec -n 2. Collective writes give the same file contents as a
// serial write; a failure on one rank makes every rank throw the same message, no file.
#include <gtest/gtest.h>
#include <mpi.h>

#include <filesystem>

#include "io/io_error.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/io/io_fixtures.hpp"

namespace aniquad::io {
namespace {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// One directory for all ranks: rank 0's name, broadcast.
std::string shared_dir(const std::string& tag) {
  std::string d;
  if (rank() == 0) {
    d = (std::filesystem::temp_directory_path() / ("aniquad_io_mpi_" + tag + "_" + std::to_string(getpid())))
            .string();
    std::filesystem::create_directories(d);
  }
  int len = static_cast<int>(d.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, MPI_COMM_WORLD);
  d.resize(static_cast<std::size_t>(len));
  MPI_Bcast(d.data(), len, MPI_CHAR, 0, MPI_COMM_WORLD);
  return d;
}

void remove_dir(const std::string& d) {
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) std::filesystem::remove_all(d);
}

TEST(IoMpi, CollectiveWriteEqualsSerialWrite) {
  ASSERT_EQ(size(), 2);
  const std::string d = shared_dir("eq");
  const OutputMesh whole = test::sample_mesh(5, 4);
  write_h5(test::slice(whole, rank(), size()), d + "/par.h5", MPI_COMM_WORLD);
  if (rank() == 0) {
    write_h5(whole, d + "/ser.h5");
    const OutputMesh a = read_h5_mesh(d + "/par.h5"), b = read_h5_mesh(d + "/ser.h5");
    ASSERT_EQ(a.nodes.size(), whole.nodes.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_EQ(a.nodes[i], b.nodes[i]);
    EXPECT_EQ(a.quads, b.quads);
    EXPECT_EQ(a.quads, whole.quads);
    EXPECT_EQ(a.quad_patch, b.quad_patch);
    EXPECT_EQ(a.quad_quality, b.quad_quality);
    EXPECT_EQ(a.node_metric, b.node_metric);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.triangle_patch, b.triangle_patch);
    EXPECT_EQ(a.boundary_edges, b.boundary_edges);
    EXPECT_EQ(a.edge_curve, b.edge_curve);
    ASSERT_EQ(a.node_fields.size(), 2u);
    EXPECT_EQ(a.node_fields[1].values, b.node_fields[1].values);
    EXPECT_EQ(a.attributes, whole.attributes);
    EXPECT_EQ(test::read_bytes(d + "/par.xdmf"),
              [&] {  // the sidecars differ only in the file name they point at
                std::string s = test::read_bytes(d + "/ser.xdmf");
                for (std::size_t p = s.find("ser.h5"); p != std::string::npos; p = s.find("ser.h5", p))
                  s.replace(p, 6, "par.h5");
                return s;
              }());
    EXPECT_FALSE(std::filesystem::exists(d + "/par.h5.tmp"));
  }
  remove_dir(d);
}

TEST(IoMpi, BadRowsOnOneRankFailEveryRank) {
  const std::string d = shared_dir("bad");
  OutputMesh local = test::slice(test::sample_mesh(5, 4), rank(), size());
  if (rank() == 1) local.quads[0][0] = -3;
  try {
    write_h5(local, d + "/bad.h5", MPI_COMM_WORLD);
    ADD_FAILURE() << "no error on rank " << rank();
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              d + "/bad.h5: /Mesh/topology: quad 10 references node -3, mesh has 30 nodes (rank 1)");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) {
    EXPECT_TRUE(std::filesystem::is_empty(d));
  }
  remove_dir(d);
}

TEST(IoMpi, FailureHalfWayOnOneRankKeepsOldFile) {
  const std::string d = shared_dir("half");
  const OutputMesh whole = test::sample_mesh(3, 2);
  write_h5(test::slice(whole, rank(), size()), d + "/h.h5", MPI_COMM_WORLD);
  const std::string old = rank() == 0 ? test::read_bytes(d + "/h.h5") : "";
  WriteOptions o;
  o.after_dataset = [](const std::string& ds) {
    if (rank() == 1 && ds == "/Mesh/quality") throw std::runtime_error("disk on fire");
  };
  try {
    write_h5(test::slice(test::sample_mesh(6, 6), rank(), size()), d + "/h.h5", MPI_COMM_WORLD, o);
    ADD_FAILURE() << "no error on rank " << rank();
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), d + "/h.h5: /Mesh/quality: disk on fire (rank 1)");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) {
    EXPECT_EQ(test::read_bytes(d + "/h.h5"), old);
    EXPECT_FALSE(std::filesystem::exists(d + "/h.h5.tmp"));
    EXPECT_FALSE(std::filesystem::exists(d + "/h.xdmf.tmp"));
  }
  remove_dir(d);
}

TEST(IoMpi, OverlappingBlocksAreRejected) {
  const std::string d = shared_dir("tile");
  OutputMesh local = test::slice(test::sample_mesh(5, 4), rank(), size());
  if (rank() == 1) local.node_offset -= 1;
  try {
    write_h5(local, d + "/t.h5", MPI_COMM_WORLD);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), d + "/t.h5: /Mesh/geometry: rank blocks do not tile the global rows "
                                         "(block at 14 where 15 was expected)");
  }
  remove_dir(d);
}

}  // namespace
}  // namespace aniquad::io

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (aniquad::io::rank() != 0) {  // one rank prints
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int rc = RUN_ALL_TESTS();
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
