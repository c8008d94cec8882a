#include "framegraph/vk/callback_pass.hpp"

#include <algorithm>

namespace fg::vk {

namespace {

class CallbackPass : public PassImpl {
 public:
  explicit CallbackPass(RecordFn fn) : fn_(std::move(fn)) {}
  void record(RecordContext& rc) override {
    if (fn_) fn_(rc);
  }

 private:
  RecordFn fn_;
};

SlotSchema slot_schema(const CallbackSlot& c) {
  SlotSchema s;
  s.name = c.slot;
  s.kind = c.kind;
  s.access = c.access;
  s.expects_prev = c.prev != 0;
  return s;
}

}  // namespace

PassBuilder add_callback_pass(GraphBuilder& b, PassLibrary& lib, const std::string& name,
                              std::vector<CallbackSlot> inputs, std::vector<CallbackSlot> outputs,
                              CallbackCreate create) {
  PassType t;
  t.name = "callback." + name;
  t.family = "callback";
  t.doc = "a one-off pass declared from C++";
  for (const auto& c : inputs) t.inputs.push_back(slot_schema(c));
  for (const auto& c : outputs) t.outputs.push_back(slot_schema(c));
  const bool graphics = std::any_of(outputs.begin(), outputs.end(), [](const CallbackSlot& c) {
    return c.access == Access::color || c.access == Access::depth_write;
  });
  t.queue = graphics ? Queue::graphics : Queue::compute;
  const std::string type = t.name;
  if (!lib.add_schema(std::move(t))) throw RegistrationError("a callback pass named '" + name + "' exists already");
  lib.add(type, [create = std::move(create)](CreateContext& cc) -> std::unique_ptr<PassImpl> {
    return std::make_unique<CallbackPass>(create(cc));
  });
  auto p = b.pass(name, type).queue(graphics ? Queue::graphics : Queue::compute);
  for (const auto& c : inputs)
    c.prev ? p.read_prev(c.resource, c.prev, c.access, c.slot) : p.read(c.resource, c.access, c.slot);
  for (const auto& c : outputs) p.write(c.resource, c.access, c.slot);
  return p;
}

}  // namespace fg::vk
