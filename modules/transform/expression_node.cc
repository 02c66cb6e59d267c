// transform.expression: a neutral sequence made expressive by a trained expression bundle.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/bundle/apply.h"
#include "models/bundle/bundle.h"
#include "models/expression/expression_model.h"
#include "modules/transform/expression_params.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::transform {
// Example config:
//   - id: happy
//     type: transform.expression
//     inputs: {sequence: neutral.sequence}
//     params: {bundle: ../bundles/happy.bundle, mode: default, reconstruction: residual}
//
// The bundle (made by `exvis train`) is loaded once, when the graph is validated. Per run:
//   1. When the bundle carries a rigid-alignment reference (it does for landmark corpora), every
//      input frame is fitted to it on the bundle's fit points, as the training frames were:
//      the head pose is removed.
//   2. Project on the shape model, change the ICs as `mode` says (paper eq. 8 or a variant,
//      models/expression/expression_model.h), reconstruct (`reconstruction`).
//   3. Each frame is moved back by the inverse of its fit, so the output keeps the input's head
//      motion and coordinate frame; only the face's shape changes.
//   4. With `intensity` a < 1 (or > 1) the result is x_in + a (x_out - x_in).
// The output has the input's frame count, frame rate and topology.
class ExpressionNode final : public pipeline::Node {
 public:
  static pipeline::Contract contract() {
    pipeline::Contract c("transforms a neutral face sequence with an expression bundle");
    add_expression_contract(c);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kBundleFolder);
    StatusOr<bundle::Bundle> loaded = bundle::load_bundle(path_);
    if (!loaded.ok()) return loaded.status();
    bundle_ = std::make_shared<const bundle::Bundle>(*std::move(loaded));
    StatusOr<bundle::ApplyOptions> options = read_expression_params(params, *bundle_);
    if (!options.ok()) return options.status();
    options_ = *options;
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    ctx.set(kBundleOutput, bundle_);
    if (ctx.has(kExpressiveSequence)) return ok_status();  // preset by the caller
    StatusOr<Sequence> output = bundle::apply_bundle(*bundle_, path_, ctx.get(kNeutralSequence), options_);
    if (!output.ok()) return output.status();
    ctx.set(kExpressiveSequence, *std::move(output));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  std::shared_ptr<const bundle::Bundle> bundle_;
  bundle::ApplyOptions options_;
};

EXVIS_REGISTER_NODE(ExpressionNode, "transform.expression");

}  // namespace exvis::transform
