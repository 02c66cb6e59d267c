// An example exvis plugin: one node, "example.scale", in a shared library loaded at run time.
//
// Build it as a CMake MODULE library linked against exvis_pipeline, then list it in a graph
// file (relative to the file):
//   plugins: [../build/release/pipeline/libexvis_example_plugin.so]
//   nodes:
//     - {id: two, type: some.constant, params: {value: 2}}
//     - id: louder
//       type: example.scale
//       inputs: {value: two.value}
//       params: {factor: 1.5}
#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/plugin.h"
#include "pipeline/registry.h"

namespace exvis::example {

// Example config:
//   - id: louder
//     type: example.scale
//     inputs: {value: two.value}
//     params: {factor: 1.5}      # any positive factor
class ScaleNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<double> kValue{"value"};
  static constexpr pipeline::Output<double> kScaled{"scaled"};
  static constexpr pipeline::Param<double> kFactor{"factor"};

  static pipeline::Contract contract() {
    pipeline::Contract c("multiplies a number by a positive factor");
    c.input(kValue, "the number").output(kScaled, "factor x value");
    c.param(kFactor, "the factor").greater_than(0).default_value(1.0);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    factor_ = params.get(kFactor);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    ctx.set(kScaled, factor_ * ctx.get(kValue));
    return ok_status();
  }

 private:
  double factor_ = 1.0;
};

}  // namespace exvis::example

// The two entry points exvis looks up with dlsym (pipeline/plugin.h).
extern "C" int exvis_plugin_abi_version() { return exvis::pipeline::kAbiVersion; }

extern "C" void exvis_plugin_register(exvis::pipeline::Registry* registry,
                                      exvis::Status* status) {
  *status = registry->add<exvis::example::ScaleNode>("example.scale");
}
