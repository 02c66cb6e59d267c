// Nodes that only EXVIS_REGISTER_NODE knows about: nothing else refers to this file, so the
// registry test finds them only if the node library was linked whole.
#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::pipeline::testing {

// Example config:
//   - {id: answer, type: linked.source}
class LinkedSourceNode final : public Node {
 public:
  static constexpr Output<double> kValue{"value"};
  static Contract contract() {
    Contract c("the number 42");
    c.output(kValue, "42");
    return c;
  }
  Status run(Context& ctx) override {
    ctx.set(kValue, 42.0);
    return ok_status();
  }
};
EXVIS_REGISTER_NODE(LinkedSourceNode, "linked.source");

// Example config:
//   - {id: twice, type: linked.double, inputs: {value: answer.value}}
class LinkedDoubleNode final : public Node {
 public:
  static constexpr Input<double> kValue{"value"};
  static constexpr Output<double> kTwice{"twice"};
  static Contract contract() {
    Contract c("doubles a number");
    c.input(kValue, "x").output(kTwice, "2 x");
    return c;
  }
  Status run(Context& ctx) override {
    ctx.set(kTwice, 2.0 * ctx.get(kValue));
    return ok_status();
  }
};
EXVIS_REGISTER_NODE(LinkedDoubleNode, "linked.double");

}  // namespace exvis::pipeline::testing
