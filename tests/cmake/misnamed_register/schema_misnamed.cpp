// The schema half of the `broken` family with its register function misspelt: the generated
// registration calls register_broken(), which nothing here defines.
#include "framegraph/registry/registry.hpp"

namespace broken {
void register_brokn(fg::Registry& reg) { (void)reg; }
}  // namespace broken
