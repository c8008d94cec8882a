// One Hi-Z level from the one below. In reverse-Z the closest depth is the largest: r keeps the
// max of the footprint, g (when present) the min. Sizes follow Vulkan's mip rule (floor of half,
// at least 1), so where the level below has an odd size the last texel of a row or column covers
// three texels, not two: every texel of the level below is covered by exactly one texel here.
//
// The includer defines HIZ_FORMAT (the storage format, which a read image must name) and
// HIZ_FARTHEST (1 when the pyramid keeps the farthest depth in g).
#include "common/cost.glsl"
#include "hiz/hiz_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, HIZ_FORMAT) readonly uniform image2D src;   // level L - 1
layout(set = 0, binding = 1, HIZ_FORMAT) writeonly uniform image2D dst;  // level L
layout(push_constant) uniform PushBlock { HizPush pc; };

FG_LOOP(0, -1)  // the rows of the footprint (2, or 3 on an odd level's last texel)
FG_LOOP(1, 0)   // its columns

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = pc.src.zw;
  if (any(greaterThanEqual(p, size))) return;
  const ivec2 lo = min(2 * p, pc.src.xy - 1);
  // The last texel also takes the odd texel left over at the end of the level below.
  const ivec2 hi = ivec2(p.x == size.x - 1 ? pc.src.x - 1 : 2 * p.x + 1, p.y == size.y - 1 ? pc.src.y - 1 : 2 * p.y + 1);
  float closest = 0.0, farthest = 1.0;
  for (int y = lo.y; FG_LOOP_ON(0) && y <= hi.y; ++y) {
    FG_TRIP(0);
    for (int x = lo.x; FG_LOOP_ON(1) && x <= hi.x; ++x) {
      FG_TRIP(1);
      const vec4 d = imageLoad(src, ivec2(x, y));
      closest = max(closest, d.r);
      farthest = min(farthest, HIZ_FARTHEST != 0 ? d.g : d.r);
    }
  }
  imageStore(dst, p, vec4(closest, farthest, 0.0, 0.0));
}
