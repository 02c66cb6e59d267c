// An example exvis plugin: "example.smooth", a moving-average filter over the frames of a face
// sequence, built against the installed exvis package and loaded at run time.
#include <algorithm>

#include "base/sequence.h"
#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/plugin.h"
#include "pipeline/registry.h"

namespace exvis::example {

// Example config:
//   - id: smooth
//     type: example.smooth
//     inputs: {sequence: neutral.sequence}
//     params: {radius: 2}        # frames on each side; 0 passes the sequence through
class SmoothNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kInput{"sequence"};
  static constexpr pipeline::Output<Sequence> kOutput{"sequence"};
  static constexpr pipeline::Param<int> kRadius{"radius"};

  static pipeline::Contract contract() {
    pipeline::Contract c("moving average of the frames over 2 radius + 1 frames (shorter at the ends)");
    c.input(kInput, "face sequence").output(kOutput, "the smoothed sequence");
    c.param(kRadius, "frames on each side").at_least(0).at_most(100).default_value(2);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    radius_ = params.get(kRadius);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    const Sequence& in = ctx.get(kInput);
    Sequence out = in;
    const int frames = in.num_frames();
    for (int t = 0; t < frames; ++t) {
      const int first = std::max(0, t - radius_);
      const int last = std::min(frames - 1, t + radius_);
      out.frames.row(t) = in.frames.middleRows(first, last - first + 1).colwise().mean();
    }
    ctx.set(kOutput, std::move(out));
    return ok_status();
  }

 private:
  int radius_ = 2;
};

}  // namespace exvis::example

extern "C" int exvis_plugin_abi_version() { return exvis::pipeline::kAbiVersion; }

extern "C" void exvis_plugin_register(exvis::pipeline::Registry* registry, exvis::Status* status) {
  *status = registry->add<exvis::example::SmoothNode>("example.smooth");
}
