// testkit: the schemas of the backend tests' pass types.
#include "framegraph/registry/registry.hpp"
#include "testkit_params.hpp"

namespace fg::test {

void register_testkit(Registry& reg) {
  using namespace testkit_params;
  const std::vector<Format> r32f{Format::r32f};
  PassType fill;
  fill.name = "test.fill";
  fill.family = "testkit";
  fill.doc = "out = base + x / 2 + y / 4";
  fill.outputs = {out_texture("out", Access::storage_write, Format::r32f, r32f, "the pattern")};
  fill.params = {param_float(kBase, 0.0, -1e6, 1e6, "pattern offset")};
  reg.add(std::move(fill));

  PassType mad;
  mad.name = "test.mad";
  mad.family = "testkit";
  mad.doc = "out = in * scale + offset";
  mad.inputs = {in_texture("in", r32f, "input")};
  mad.outputs = {out_texture("out", Access::storage_write, Format::r32f, r32f, "result")};
  mad.params = {param_float(kScale, 1.0, -1e6, 1e6, "multiplier"), param_float(kOffset, 0.0, -1e6, 1e6, "addend")};
  reg.add(std::move(mad));

  PassType acc;
  acc.name = "test.accumulate";
  acc.family = "testkit";
  acc.doc = "out = prev + 1 when last frame's value is valid, else 100";
  acc.inputs = {in_history("prev", r32f, "last frame's output")};
  acc.outputs = {out_texture("out", Access::storage_write, Format::r32f, r32f, "count")};
  reg.add(std::move(acc));

  PassType grad;
  grad.name = "test.gradient";
  grad.family = "testkit";
  grad.doc = "HDR test input: r = x / (w - 1) * range, g = y / (h - 1) * range, b = range / 2";
  grad.outputs = {out_texture("out", Access::storage_write, Format::rgba16f, {Format::rgba16f}, "gradient")};
  grad.params = {param_float(kRange, 1.0, 0.0, 1e4, "largest value")};
  reg.add(std::move(grad));

  PassType scale;
  scale.name = "test.select";
  scale.family = "testkit";
  scale.doc = "out = in * (1, 2 or 3 by `factor`)";
  scale.inputs = {in_texture("in", r32f, "input")};
  scale.outputs = {out_texture("out", Access::storage_write, Format::r32f, r32f, "result")};
  scale.params = {param_enum(kFactor, "one", {"one", "two", "three"}, "what to multiply by")};
  reg.add(std::move(scale));

  PassType cube;
  cube.name = "test.cube_mip";
  cube.family = "testkit";
  cube.doc = "one mip of a cube map into six layers of a 2D array, for readback";
  cube.inputs = {in_texture("cube", {}, "a cube map")};
  cube.outputs = {
      out_texture("out", Access::storage_write, Format::rgba32f, {Format::rgba32f}, "six layers at the mip's extent")};
  cube.params = {param_int(kMip, 0, 0, 15, "the mip")};
  reg.add(std::move(cube));

  PassType loop;
  loop.name = "test.loop";
  loop.family = "testkit";
  loop.doc = "a loop of `trips` trips per invocation (by_lane: the invocation's index in its group + 1)";
  loop.outputs = {out_texture("out", Access::storage_write, Format::r32f, r32f, "what the loop made")};
  loop.params = {param_int(kTrips, 8, 0, 4096, "trips per invocation"),
                 param_bool(kByLane, false, "one more trip than the invocation's index in its workgroup")};
  reg.add(std::move(loop));

  // A schema whose implementation has not been written: graphs using it are refused unless
  // bypass is allowed.
  PassType todo;
  todo.name = "test.unimplemented";
  todo.family = "testkit";
  todo.doc = "declared, not implemented";
  todo.inputs = {in_texture("color", {Format::rgba16f}, "input"), in_texture("extra", {Format::rgba16f}, "input")};
  todo.outputs = {out_texture("color", Access::storage_write, Format::rgba16f, {Format::rgba16f}, "output")};
  reg.add(std::move(todo));
}

}  // namespace fg::test
