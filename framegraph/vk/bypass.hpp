#pragma once
// The stand-in for a pass type with no implementation yet: each output receives the input of the
// same slot name (or the only input), resampled; outputs with nothing to forward are cleared to
// zero. It honours the pass's declared accesses, so the planned barriers stay valid.

#include <memory>

#include "framegraph/vk/pass.hpp"

namespace fg::vk {

std::unique_ptr<PassImpl> make_bypass(CreateContext& cc);

}  // namespace fg::vk
