// Process set-up for the executables: glibc's allocator tuned for solvers that allocate and
// free the same few hundred kilobytes thousands of times per second.
#pragma once

namespace lw::app {

// By default glibc gives freed memory at the top of the heap back to the system above 128 kB
// and serves blocks over 128 kB by mmap; Clp and the network buffers then fault fresh pages
// in on every LP or batch. On the 2-core virtual machine where it was measured, that made
// the LP 4-6x slower (docs/experiments.md, "The timing claim"). The process keeps up to
// 256 MB of freed memory instead and maps only blocks over 32 MB.
void keepFreedMemoryForReuse();

}  // namespace lw::app
