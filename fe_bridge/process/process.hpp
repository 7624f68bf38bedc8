#pragma once
// Process-wide settings of the programs that build large meshes (the `aniquad` command line,
// the benches): an application's choice, so they live here, at the driver, and no library
// code calls them.
//
// keep_freed_memory(): glibc serves every block above its mmap threshold with a fresh
// mapping, page-faulted and zeroed anew at each allocation; the background stage's large
// arrays paid for that at every size (kernel time, and a fitted time exponent above 1.09 in
// `background_bench 14`'s cylinder sweep). Kept on the heap, they are recycled. The price:
// the resident size is the run's high-water mark, and the SMT alone peaks higher with it
// (`smt_bench`'s graded sweep), so the SMT benches leave it off; the command line (background
// plus SMT) and the background bench turn it on.
namespace aniquad {

/// Large blocks from the heap instead of separate mappings, and the heap never trimmed
/// (glibc's mallopt M_MMAP_MAX = 0, M_TRIM_THRESHOLD = INT_MAX). Returns false where the C
/// library has no such setting, or when the environment has ANIQUAD_KEEP_FREED_MEMORY=0 (then
/// nothing changes). Call it first thing in main().
bool keep_freed_memory();

/// ANIQUAD_PARANOID=1 in the environment turns on the mesh operations' paranoid mode
/// (mesher/core/ops.hpp: the whole mesh validated after every operation; slow, for diagnosis
/// and the suite's paranoid runs). Returns whether it is on.
bool paranoid_from_environment();

}  // namespace aniquad
