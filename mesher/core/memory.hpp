#pragma once
// Process-wide allocator setting for programs that build large meshes (an application's
// choice: the library never calls it itself; the aniquad command line and the benches do).
//
// glibc serves every block above its mmap threshold (at most 32 MiB) with a fresh mapping and
// unmaps it on release, so each large array (a mesh's node and half-edge arrays, the
// remesher's, Mesh::build's temporaries) is page-faulted and zeroed anew every time it is
// allocated, while smaller ones are recycled from the heap. In the background's cylinder
// sweep (background_bench 14) the largest sizes paid for that and the small ones did not:
// kernel time 20 s of the sweep's 155, CPU s per million triangles 4.7–5.7 up to 180k and
// 6.6–9.2 at 2.8M, fitted k 1.08–1.14 over 20k–2.8M. With the heap kept (same machine, same
// session): kernel time 3 s, 4.6–6.2 s per million at 2.8M, k 1.055–1.060. The price: freed
// memory stays in the process, for its next allocations, until it exits, so the resident
// size is the run's high-water mark, and a heap that cannot hand back the smaller blocks of
// growing arrays peaks higher: the SMT alone (smt_bench's graded sweep, 934k quads) peaked at
// 1205 bytes per quad with it and 1013 without, at equal speed (902 without since the front
// queue holds one entry per segment) — so the SMT benches leave it off, the background
// bench and the command line (background plus SMT) turn it on.
namespace aniquad {

/// Large blocks from the heap instead of separate mappings, and the heap never trimmed
/// (glibc's mallopt M_MMAP_MAX = 0, M_TRIM_THRESHOLD = INT_MAX). Returns false where the C
/// library has no such setting, or when the environment has ANIQUAD_KEEP_FREED_MEMORY=0 (then
/// nothing changes). Call it first thing in main().
bool keep_freed_memory();

}  // namespace aniquad
