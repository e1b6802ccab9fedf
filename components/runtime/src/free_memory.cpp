#include "daf/runtime/free_memory.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace daf::runtime {

void release_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);  // every arena, and the free pages inside the heap, not only its top
#endif
}

}  // namespace daf::runtime
