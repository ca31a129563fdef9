// Process set-up for the executables and the Python module: what a process decides once for
// itself and the library never does behind its back (glibc's allocator, MuJoCo's warning
// handler, both process-wide).
#pragma once

namespace lw::app {

// By default glibc gives freed memory at the top of the heap back to the system above 128 kB
// and serves blocks over 128 kB by mmap; Clp and the network buffers then fault fresh pages
// in on every LP or batch. On the 2-core virtual machine where it was measured, that made
// the LP 4-6x slower (docs/experiments.md, "The timing claim"). The process keeps up to
// 256 MB of freed memory instead and maps only blocks over 32 MB.
void keepFreedMemoryForReuse();

// MuJoCo writes its warnings to MUJOCO_LOG.TXT in the working directory unless the process
// installs a handler (a global, mju_user_warning): the first five of the process go to stderr
// instead. A diverging step is an error of its own (the engine checks mjWARN_BADQACC).
void sendMujocoWarningsToStderr();

}  // namespace lw::app
