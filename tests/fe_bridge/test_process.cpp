// keep_freed_memory: the allocator setting of the command line and the benches.
#include <gtest/gtest.h>
#include <malloc.h>
#include <stdlib.h>  // setenv, unsetenv

#include <vector>

#include "fe_bridge/process/process.hpp"
#include "mesher/core/ops.hpp"

namespace aniquad {
namespace {

TEST(Memory, KeepFreedMemoryAppliesOnGlibcAndHonoursTheEnvironment) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: glibc's settings do not apply";
#endif
  ASSERT_EQ(setenv("ANIQUAD_KEEP_FREED_MEMORY", "0", 1), 0);
  EXPECT_FALSE(keep_freed_memory());  // switched off: nothing changed
  ASSERT_EQ(unsetenv("ANIQUAD_KEEP_FREED_MEMORY"), 0);
  ASSERT_TRUE(keep_freed_memory());
  // A 64 MiB block (above glibc's largest mmap threshold) now comes from the heap, and after
  // its release the heap keeps it: allocated-and-free bytes in the arena grow by its size.
  const struct mallinfo2 before = mallinfo2();
  {
    std::vector<char> big(std::size_t{64} << 20, 1);
    EXPECT_EQ(mallinfo2().hblkhd, before.hblkhd);  // no separate mapping
    EXPECT_EQ(big[12345], 1);
  }
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.arena, before.arena + (std::size_t{64} << 20));
  EXPECT_GE(after.fordblks, before.fordblks + (std::size_t{64} << 20));
}

}  // namespace
}  // namespace aniquad

namespace aniquad {
namespace {

// ANIQUAD_PARANOID=1 (the suite's paranoid runs, cli_paranoid_runs) turns the mesh
// operations' paranoid mode on; anything else leaves it as it was.
TEST(Process, ParanoidFromTheEnvironment) {
  set_paranoid(false);
  ASSERT_EQ(setenv("ANIQUAD_PARANOID", "0", 1), 0);
  EXPECT_FALSE(paranoid_from_environment());
  ASSERT_EQ(setenv("ANIQUAD_PARANOID", "1", 1), 0);
  EXPECT_TRUE(paranoid_from_environment());
  EXPECT_TRUE(paranoid());
  set_paranoid(false);
  ASSERT_EQ(unsetenv("ANIQUAD_PARANOID"), 0);
}

}  // namespace
}  // namespace aniquad
