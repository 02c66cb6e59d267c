// batch.expression: transform.expression over bundles that the whole batch shares.
#include "pipeline/batch/shared_bundles.h"

#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "base/sequence.h"
#include "base/sha256.h"
#include "models/bundle/apply.h"
#include "modules/transform/bundle_port.h"
#include "models/expression/expression_model.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"

namespace exvis::batch {
namespace {

namespace fs = std::filesystem;

// Example config (a batch graph names the node transform.expression; the runner swaps it in):
//   - id: happy
//     type: transform.expression
//     inputs: {sequence: neutral.sequence}
//     params: {bundle: ../bundles/happy.bundle, mode: default}
//
// The steps are transform.expression's (bundle::apply_bundle): fit each frame to the bundle's
// reference pose, transform on the shape model, move back. With `intensity` a the
// output is x_in + a (x_transformed - x_in): 0 keeps the input, 1 is the bundle's transform.
class SharedExpressionNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Output<Sequence> kTransformed{"sequence"};
  static constexpr pipeline::Output<bundle::Bundle> kBundleOut{"bundle"};
  static constexpr pipeline::Param<fs::path> kBundle{"bundle"};
  static constexpr pipeline::Param<std::string> kMode{"mode"};
  static constexpr pipeline::Param<std::string> kReconstruction{"reconstruction"};
  static constexpr pipeline::Param<double> kIntensity{"intensity"};

  explicit SharedExpressionNode(BundleCache* cache) : cache_(cache) {}

  static pipeline::Contract contract() {
    pipeline::Contract c(
        "transform.expression with the bundle shared across a batch, and an intensity");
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
    c.param(kIntensity, "0 keeps the input, 1 is the bundle's transform, between: a blend")
        .at_least(0)
        .at_most(2)
        .default_value(1.0);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kBundle);
    const BundleCache::Entry& entry = cache_->get(path_);
    if (!entry.status.ok()) return entry.status;
    bundle_ = entry.bundle;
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
    intensity_ = params.get(kIntensity);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    ctx.set(kBundleOut, bundle_);
    if (ctx.has(kTransformed)) return ok_status();
    const Sequence& input = ctx.get(kSequence);
    bundle::ApplyOptions options;
    options.mode = mode_;
    options.reconstruction = reconstruction_;
    options.intensity = intensity_;
    StatusOr<Sequence> output = bundle::apply_bundle(*bundle_, path_, input, options);
    if (!output.ok()) return output.status();
    ctx.set(kTransformed, *std::move(output));
    return ok_status();
  }

 private:
  BundleCache* cache_;
  fs::path path_;
  std::shared_ptr<const bundle::Bundle> bundle_;
  expression::TransformMode mode_ = expression::TransformMode::kPaper;
  expression::Reconstruction reconstruction_ = expression::Reconstruction::kResidual;
  double intensity_ = 1.0;
};

}  // namespace

const BundleCache::Entry& BundleCache::get(const fs::path& folder) {
  std::error_code ec;
  fs::path key = fs::weakly_canonical(folder, ec);
  if (ec) key = folder.lexically_normal();
  Slot* slot = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<Slot>& held = slots_[key];
    if (!held) held = std::make_unique<Slot>();
    slot = held.get();
  }
  std::call_once(slot->once, [&] {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++loads_;
    }
    StatusOr<bundle::Bundle> loaded = bundle::load_bundle(folder);
    if (!loaded.ok()) {
      slot->entry.status = loaded.status();
      return;
    }
    StatusOr<std::string> sha = sha256_file(folder / "bundle.yaml");
    if (!sha.ok()) {
      slot->entry.status = sha.status();
      return;
    }
    slot->entry.sha256 = *sha;
    slot->entry.bundle = std::make_shared<const bundle::Bundle>(*std::move(loaded));
  });
  return slot->entry;
}

int BundleCache::loads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return loads_;
}

Status add_shared_expression_node(pipeline::Registry& registry, BundleCache& cache) {
  BundleCache* shared = &cache;
  return registry.add(std::string(kSharedExpressionType), SharedExpressionNode::contract(),
                      [shared] { return std::unique_ptr<pipeline::Node>(new SharedExpressionNode(shared)); });
}

}  // namespace exvis::batch
