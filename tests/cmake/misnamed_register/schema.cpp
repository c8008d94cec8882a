// The schema half of the `broken` family, named as fg_add_pass_family expects.
#include "framegraph/registry/registry.hpp"

namespace broken {
void register_broken(fg::Registry& reg) { (void)reg; }
}  // namespace broken
