#include "allocator_tuning.h"

#include <malloc.h>

namespace lw::app {

void keepFreedMemoryForReuse() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
}

}  // namespace lw::app
