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
#include "modules/transform/bundle_port.h"
#include "models/expression/expression_model.h"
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
// The output has the input's frame count, frame rate and topology.
class ExpressionNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Output<Sequence> kTransformed{"sequence"};
  static constexpr pipeline::Output<bundle::Bundle> kBundleOut{"bundle"};
  static constexpr pipeline::Param<std::filesystem::path> kBundle{"bundle"};
  static constexpr pipeline::Param<std::string> kMode{"mode"};
  static constexpr pipeline::Param<std::string> kReconstruction{"reconstruction"};

  static pipeline::Contract contract() {
    pipeline::Contract c("transforms a neutral face sequence with an expression bundle");
    c.input(kSequence, "the neutral sequence; as many values a frame as the bundle's model")
        .output(kTransformed, "the expressive sequence, in the input's pose and frame rate")
        .output(kBundleOut, "the bundle, for nodes that show it (sink.viewer's model input)");
    c.param(kBundle, "the expression bundle folder (NAME.bundle, from `exvis train`)").required();
    c.param(kMode,
            "how the ICs change: paper (eq. 8 as printed), level, offset, level-dyn, or default "
            "(the bundle's default_mode)")
        .one_of({"default", "paper", "level", "offset", "level-dyn"})
        .default_value("default");
    c.param(kReconstruction,
            "residual: keep what the shape model does not represent; model: paper eq. 1 only")
        .one_of({"residual", "model"})
        .default_value("residual");
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kBundle);
    StatusOr<bundle::Bundle> loaded = bundle::load_bundle(path_);
    if (!loaded.ok()) return loaded.status();
    bundle_ = std::make_shared<const bundle::Bundle>(*std::move(loaded));
    const std::string mode = params.get(kMode);
    if (mode == "default") {
      mode_ = bundle_->default_mode;
    } else {
      StatusOr<expression::TransformMode> parsed = expression::parse_transform_mode(mode);
      if (!parsed.ok()) return parsed.status();
      mode_ = *parsed;
    }
    StatusOr<expression::Reconstruction> reconstruction =
        expression::parse_reconstruction(params.get(kReconstruction));
    if (!reconstruction.ok()) return reconstruction.status();
    reconstruction_ = *reconstruction;
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    ctx.set(kBundleOut, bundle_);
    if (ctx.has(kTransformed)) return ok_status();  // preset by the caller
    const Sequence& input = ctx.get(kSequence);
    bundle::ApplyOptions options;
    options.mode = mode_;
    options.reconstruction = reconstruction_;
    StatusOr<Sequence> output = bundle::apply_bundle(*bundle_, path_, input, options);
    if (!output.ok()) return output.status();
    ctx.set(kTransformed, *std::move(output));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  std::shared_ptr<const bundle::Bundle> bundle_;
  expression::TransformMode mode_ = expression::TransformMode::kPaper;
  expression::Reconstruction reconstruction_ = expression::Reconstruction::kResidual;
};

EXVIS_REGISTER_NODE(ExpressionNode, "transform.expression");

}  // namespace exvis::transform
