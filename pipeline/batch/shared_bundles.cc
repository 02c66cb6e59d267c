// batch.expression: transform.expression over bundles that the whole batch shares.
#include "pipeline/batch/shared_bundles.h"

#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "base/sequence.h"
#include "base/sha256.h"
#include "models/bundle/apply.h"
#include "modules/transform/expression_params.h"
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
  explicit SharedExpressionNode(BundleCache* cache) : cache_(cache) {}

  static pipeline::Contract contract() {
    pipeline::Contract c("transform.expression with the bundle shared across a batch");
    transform::add_expression_contract(c);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(transform::kBundleFolder);
    const BundleCache::Entry& entry = cache_->get(path_);
    if (!entry.status.ok()) return entry.status;
    bundle_ = entry.bundle;
    StatusOr<bundle::ApplyOptions> options = transform::read_expression_params(params, *bundle_);
    if (!options.ok()) return options.status();
    options_ = *options;
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    ctx.set(transform::kBundleOutput, bundle_);
    if (ctx.has(transform::kExpressiveSequence)) return ok_status();
    StatusOr<Sequence> output =
        bundle::apply_bundle(*bundle_, path_, ctx.get(transform::kNeutralSequence), options_);
    if (!output.ok()) return output.status();
    ctx.set(transform::kExpressiveSequence, *std::move(output));
    return ok_status();
  }

 private:
  BundleCache* cache_;
  fs::path path_;
  std::shared_ptr<const bundle::Bundle> bundle_;
  bundle::ApplyOptions options_;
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
