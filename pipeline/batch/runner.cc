// The batch runner: per-item graphs over shared bundles, in parallel on oneTBB.
#include "pipeline/batch/runner.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <system_error>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "base/file_util.h"
#include "base/sha256.h"
#include "pipeline/batch/completion.h"
#include "pipeline/batch/shared_bundles.h"
#include "pipeline/error_list.h"
#include "pipeline/executor.h"
#include "pipeline/graph.h"

namespace exvis::batch {
namespace {

namespace fs = std::filesystem;
using pipeline::ConfigParam;
using pipeline::ConfigValue;
using pipeline::GraphConfig;
using pipeline::NodeConfig;

constexpr std::string_view kExpressionType = "transform.expression";
constexpr pipeline::Param<fs::path> kPathParam{"path"};
constexpr pipeline::Param<fs::path> kBundleParam{"bundle"};
constexpr pipeline::Param<fs::path> kTopologyParam{"topology"};

const pipeline::Contract* contract_of(const pipeline::Registry& registry, std::string_view type) {
  const pipeline::NodeInfo* info = registry.find(type);
  return info != nullptr ? &info->contract : nullptr;
}

bool has_param(const pipeline::Registry& registry, const NodeConfig& node, std::string_view param) {
  const pipeline::Contract* c = contract_of(registry, node.type);
  return c != nullptr && c->find_param(param) >= 0;
}

std::string list_ids(const std::vector<const NodeConfig*>& nodes) {
  std::string text;
  for (const NodeConfig* n : nodes) text += (text.empty() ? "" : ", ") + n->id;
  return text;
}

// What the runner knows about one item before it runs.
struct ItemPlan {
  const ManifestItem* item = nullptr;
  fs::path output;
  std::vector<fs::path> stale;  // temporaries a killed run left of the output and its record
};

// transform.expression nodes run as batch.expression, over the shared bundles.
void use_shared_bundles(GraphConfig& config) {
  for (NodeConfig& node : config.nodes) {
    if (node.type == kExpressionType) node.type = std::string(kSharedExpressionType);
  }
}

// Sets (or replaces) a parameter of node `id` to a manifest value.
void set_param(GraphConfig& config, const ColumnTarget& target, const ManifestValue& value,
               const fs::path& base_dir) {
  ConfigValue v;
  v.where = value.where;
  v.base_dir = base_dir;
  if (value.list) {
    v.kind = ConfigValue::Kind::kList;
    for (const std::string& item : value.items) {
      ConfigValue element;
      element.kind = ConfigValue::Kind::kScalar;
      element.text = item;
      element.where = value.where;
      element.base_dir = base_dir;
      v.items.push_back(std::move(element));
    }
  } else {
    v.kind = ConfigValue::Kind::kScalar;
    v.text = value.items.empty() ? std::string() : value.items.front();
  }
  for (NodeConfig& node : config.nodes) {
    if (node.id != target.node) continue;
    pipeline::set_param(node, ConfigParam{target.param, value.where, std::move(v)});
    return;
  }
}

// A run killed while writing leaves its atomic writes' temporaries ("<name>.tmp.<pid>.<n>",
// base/file_util.h) beside the output and its record; an item that is redone removes them.
// Each output folder is listed once, before the run: for every plan, the temporaries of its
// output and record.
void find_stale_temporaries(std::vector<ItemPlan>& plans) {
  std::map<fs::path, std::map<std::string, ItemPlan*>> by_folder;  // folder -> name -> plan
  for (ItemPlan& plan : plans) {
    const fs::path folder = plan.output.has_parent_path() ? plan.output.parent_path() : ".";
    auto& names = by_folder[folder];
    names[plan.output.filename().string()] = &plan;
    names[completion_path(plan.output).filename().string()] = &plan;
  }
  for (const auto& [folder, names] : by_folder) {
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
      const std::string name = entry.path().filename().string();
      const std::size_t tmp = name.rfind(".tmp.");
      if (tmp == std::string::npos) continue;
      if (auto it = names.find(name.substr(0, tmp)); it != names.end()) {
        it->second->stale.push_back(entry.path());
      }
    }
  }
}

fs::path resolve(const fs::path& base_dir, const std::string& value) {
  fs::path p(value);
  if (p.is_relative()) p = base_dir / p;
  return p.lexically_normal();
}


class Runner {
 public:
  Runner(const Manifest& manifest, pipeline::Registry& registry, const BatchOptions& options)
      : manifest_(manifest), registry_(registry), options_(options) {}

  StatusOr<BatchSummary> run();

 private:
  Status prepare();
  ItemResult run_item(const ItemPlan& plan);
  Status run_item_graph(const ItemPlan& plan, ItemResult& result);
  void finish(const ItemResult& result);
  StatusOr<std::string> model_checksum(const fs::path& path);

  const Manifest& manifest_;
  pipeline::Registry& registry_;
  const BatchOptions& options_;
  BundleCache bundles_;
  pipeline::Registry nodes_;  // declared after bundles_: its nodes' factories point into it
  GraphConfig base_;
  std::string graph_sha_;  // graph file and --set overrides
  std::vector<ColumnTarget> targets_;
  std::vector<ItemPlan> plans_;
  std::mutex mutex_;
  BatchCounts counts_;
  std::mutex models_mutex_;
  std::map<fs::path, std::string> models_;  // checksums of model files and folders
};

StatusOr<std::string> Runner::model_checksum(const fs::path& path) {
  const fs::path key = path.lexically_normal();
  {
    std::lock_guard<std::mutex> lock(models_mutex_);
    if (auto it = models_.find(key); it != models_.end()) return it->second;
  }
  StatusOr<std::string> sha = input_checksum(key);
  if (!sha.ok()) return sha.status();
  std::lock_guard<std::mutex> lock(models_mutex_);
  models_.emplace(key, *sha);
  return *sha;
}

Status Runner::prepare() {
  // One read of the graph file: what is parsed is what is hashed.
  StatusOr<std::string> graph_text = read_file(options_.graph);
  if (!graph_text.ok()) return graph_text.status();
  StatusOr<GraphConfig> config = pipeline::parse_graph_config(*graph_text, options_.graph);
  if (!config.ok()) return config.status();
  base_ = *std::move(config);
  if (Status s = pipeline::apply_overrides(base_, options_.overrides); !s.ok()) return s;
  if (Status s = pipeline::load_plugins(base_, registry_); !s.ok()) return s;
  // This run's node types: the caller's (with the graph's plugins) and batch.expression over
  // this run's bundles.
  for (const pipeline::NodeInfo* info : registry_.nodes()) {
    if (info->type == kSharedExpressionType) continue;
    if (Status s = nodes_.add(info->type, info->contract, info->factory, info->origin); !s.ok()) {
      return s;
    }
  }
  if (Status s = add_shared_expression_node(nodes_, bundles_); !s.ok()) return s;
  use_shared_bundles(base_);
  // The graph file must be valid on its own as far as node types go; parameters may be left
  // for the manifest to fill, so the whole graph is built per item.
  pipeline::ErrorList errors;
  for (const NodeConfig& node : base_.nodes) {
    if (StatusOr<const pipeline::NodeInfo*> info = nodes_.get(node.type); !info.ok()) {
      errors.add(node.type_where + ": " + info.status().message());
    }
  }
  if (!errors.empty()) return errors.status();
  StatusOr<std::vector<ColumnTarget>> targets = map_columns(manifest_, base_, nodes_);
  if (!targets.ok()) return targets.status();
  targets_ = *std::move(targets);

  Sha256 hash;
  hash.update(*graph_text);
  for (const std::string& o : options_.overrides) {
    hash.update("\n--set ");
    hash.update(o);
  }
  graph_sha_ = hash.hex_digest();

  // Every selected item's output, and no two items writing one file.
  std::map<fs::path, int> outputs;
  for (std::size_t i = 0; i < manifest_.items.size(); ++i) {
    const ManifestItem& item = manifest_.items[i];
    const ManifestValue* output = item.find("output");
    if (output == nullptr || output->list) {
      errors.add(manifest_.file.string() + ":" + std::to_string(item.line) +
                 ": no output: every item needs its own output file");
      continue;
    }
    const fs::path path = resolve(manifest_.base_dir, output->items.front());
    auto [it, inserted] = outputs.emplace(path, item.line);
    if (!inserted) {
      errors.add(output->where + ": '" + path.string() + "' is also the output of line " +
                 std::to_string(it->second));
    }
    if (options_.shard.contains(i)) plans_.push_back(ItemPlan{&item, path, {}});
  }
  if (!errors.empty()) return errors.status();
  find_stale_temporaries(plans_);
  return ok_status();
}

Status Runner::run_item_graph(const ItemPlan& plan, ItemResult& result) {
  const ManifestItem& item = *plan.item;
  GraphConfig config = base_;
  Sha256 config_hash;
  config_hash.update(graph_sha_);
  for (const ColumnTarget& target : targets_) {
    const ManifestValue* value = item.find(target.column);
    if (value == nullptr) continue;
    set_param(config, target, *value, manifest_.base_dir);
    config_hash.update("\n" + target.node + "." + target.param + "=");
    for (const std::string& v : value->items) {
      config_hash.update(v);
      config_hash.update(std::string_view("\0", 1));
    }
  }
  StatusOr<pipeline::Graph> graph = pipeline::build_graph(config, nodes_);
  if (!graph.ok()) return graph.status();

  // Checksums of what the item reads: source files, text and phones, bundles.
  Sha256 input_hash;
  for (const pipeline::GraphNode& node : graph->nodes()) {
    if (node.type == kSharedExpressionType) {
      const BundleCache::Entry& entry = bundles_.get(node.params.get(kBundleParam));
      config_hash.update("\nbundle " + entry.sha256);
      continue;
    }
    // Models other nodes read (a synthesizer's viseme bundle, a topology mesh) are part of the
    // configuration too; each is hashed once per run.
    for (const pipeline::Param<fs::path>& model : {kBundleParam, kTopologyParam}) {
      if (node.type.starts_with("sink.") || node.contract.find_param(model.name) < 0) continue;
      if (std::optional<fs::path> path = node.params.find(model)) {
        StatusOr<std::string> sha = model_checksum(*path);
        if (!sha.ok()) return sha.status().with_context("node '" + node.id + "' (" + node.type + ")");
        config_hash.update("\n" + node.id + "." + std::string(model.name) + " " + *sha);
      }
    }
    if (!node.type.starts_with("source.")) continue;
    if (node.contract.find_param("path") >= 0) {
      if (std::optional<fs::path> path = node.params.find(kPathParam)) {
        StatusOr<std::string> sha = input_checksum(*path);
        if (!sha.ok()) return sha.status().with_context("node '" + node.id + "' (" + node.type + ")");
        input_hash.update(node.id + " " + *sha + "\n");
      }
    }
  }
  for (std::string_view column : {"text", "phones"}) {
    if (const ManifestValue* value = item.find(column)) {
      input_hash.update(std::string(column) + ":");
      for (const std::string& v : value->items) input_hash.update(v + "\n");
    }
  }
  Completion expected{item.id, input_hash.hex_digest(), config_hash.hex_digest(), {}};
  const fs::path record = completion_path(plan.output);
  if (!options_.force && check_completion(record, expected).empty()) {
    result.status = ItemStatus::kSkipped;
    return ok_status();
  }

  // A record describes the last complete run only: remove it before redoing the item.
  std::error_code ec;
  fs::remove(record, ec);
  for (const fs::path& p : plan.stale) fs::remove(p, ec);
  StatusOr<pipeline::Outputs> outputs = pipeline::run_graph(*graph);
  if (!outputs.ok()) return outputs.status();
  bool wrote_output = false;
  for (const auto& output : outputs->packets()) {
    // Sinks report the files they wrote as path outputs ("glb.file"); so may other nodes (a
    // synthesizer's voice). Every one is recorded, so that a rerun checks them all.
    const fs::path* file = output.second.get_if<fs::path>();
    if (file == nullptr) continue;
    StatusOr<CompletedFile> described = describe_file(*file);
    if (!described.ok()) return described.status();
    if (file->lexically_normal() == plan.output) wrote_output = true;
    expected.files.push_back(*std::move(described));
  }
  if (!wrote_output) {
    return internal_error("the graph ran but no sink reported writing '" + plan.output.string() + "'");
  }
  if (Status s = write_completion(record, expected); !s.ok()) return s;
  result.status = ItemStatus::kDone;
  return ok_status();
}

ItemResult Runner::run_item(const ItemPlan& plan) {
  const auto start = std::chrono::steady_clock::now();
  ItemResult result;
  result.id = plan.item->id;
  result.line = plan.item->line;
  result.output = plan.output.string();
  Status status;
  try {
    status = run_item_graph(plan, result);
  } catch (const std::exception& e) {
    status = internal_error(std::string("unexpected error: ") + e.what());
  }
  if (!status.ok()) {
    // Name the manifest line, unless the message already starts there.
    const std::string at = manifest_.file.string() + ":" + std::to_string(result.line);
    result.status = ItemStatus::kFailed;
    result.error = status.message().starts_with(at) ? status.message() : at + ": " + status.message();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void Runner::finish(const ItemResult& result) {
  std::lock_guard<std::mutex> lock(mutex_);
  switch (result.status) {
    case ItemStatus::kDone: ++counts_.done; break;
    case ItemStatus::kSkipped: ++counts_.skipped; break;
    case ItemStatus::kFailed: ++counts_.failed; break;
  }
  if (options_.results != nullptr) {
    // A results line that cannot be written is reported with the item, not lost silently.
    if (Status s = options_.results->append(result, options_.shard); !s.ok()) {
      ItemResult copy = result;
      copy.error += (copy.error.empty() ? "" : "; ") + s.message();
      if (options_.on_item) options_.on_item(copy, counts_);
      return;
    }
  }
  if (options_.on_item) options_.on_item(result, counts_);
}

StatusOr<BatchSummary> Runner::run() {
  const auto start = std::chrono::steady_clock::now();
  if (Status s = prepare(); !s.ok()) return s;
  counts_.selected = static_cast<int>(plans_.size());
  const int jobs = options_.jobs > 0 ? options_.jobs : tbb::info::default_concurrency();
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, plans_.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) finish(run_item(plans_[i]));
        },
        tbb::simple_partitioner());
  });
  BatchSummary summary;
  summary.counts = counts_;
  summary.bundles_loaded = bundles_.loads();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace

StatusOr<std::vector<ColumnTarget>> map_columns(const Manifest& manifest, const GraphConfig& config,
                                                const pipeline::Registry& registry) {
  pipeline::ErrorList errors;
  std::vector<ColumnTarget> targets;
  const std::string file = manifest.file.string();
  // The one node that matches, or an error naming the candidates.
  auto one = [&](const std::string& column, const std::string& param, const std::string& what,
                 auto&& matches) -> void {
    std::vector<const NodeConfig*> found;
    for (const NodeConfig& node : config.nodes) {
      if (matches(node)) found.push_back(&node);
    }
    if (found.size() == 1) {
      targets.push_back(ColumnTarget{column, found.front()->id, param});
      return;
    }
    errors.add(file + ": column '" + column + "': " +
               (found.empty() ? "the graph " + config.file.string() + " has no " + what
                              : "the graph " + config.file.string() + " has several " + what +
                                    " (" + list_ids(found) + "); name one with a column '" +
                                    found.front()->id + "." + param + "'"));
  };
  for (const std::string& column : manifest.columns) {
    if (column == "input") {
      one(column, "path", "source node (source.*) with a 'path' parameter", [&](const NodeConfig& n) {
        return n.type.starts_with("source.") && has_param(registry, n, "path");
      });
    } else if (column == "text" || column == "phones") {
      one(column, column, "node with a '" + column + "' parameter",
          [&](const NodeConfig& n) { return has_param(registry, n, column); });
    } else if (column == "output") {
      one(column, "path", "sink node (sink.*) with a 'path' parameter", [&](const NodeConfig& n) {
        return n.type.starts_with("sink.") && has_param(registry, n, "path");
      });
    } else if (column == "bundle" || column == "intensity") {
      one(column, column, "transform.expression node", [&](const NodeConfig& n) {
        return n.type == kExpressionType || n.type == kSharedExpressionType;
      });
    } else if (const std::size_t dot = column.find('.'); dot != std::string::npos) {
      const std::string id = column.substr(0, dot);
      const std::string param = column.substr(dot + 1);
      auto node = std::find_if(config.nodes.begin(), config.nodes.end(),
                               [&](const NodeConfig& n) { return n.id == id; });
      if (node == config.nodes.end()) {
        std::vector<const NodeConfig*> all;
        for (const NodeConfig& n : config.nodes) all.push_back(&n);
        errors.add(file + ": column '" + column + "': the graph " + config.file.string() +
                   " has no node '" + id + "' (nodes: " + list_ids(all) + ")");
      } else if (!has_param(registry, *node, param)) {
        errors.add(file + ": column '" + column + "': node '" + id + "' (" + node->type +
                   ") has no parameter '" + param + "'");
      } else {
        targets.push_back(ColumnTarget{column, id, param});
      }
    } else {
      errors.add(file + ": unknown column '" + column +
                 "': expected id, input, text, phones, bundle, intensity, output or NODE.PARAM");
    }
  }
  if (std::find(manifest.columns.begin(), manifest.columns.end(), "output") == manifest.columns.end()) {
    errors.add(file + ": no 'output' column: every item needs its own output file");
  }
  // A sink whose path no column sets would be written by every item.
  for (const NodeConfig& node : config.nodes) {
    if (!node.type.starts_with("sink.") || !has_param(registry, node, "path")) continue;
    const bool set = std::any_of(targets.begin(), targets.end(), [&](const ColumnTarget& t) {
      return t.node == node.id && t.param == "path";
    });
    if (!set) {
      errors.add(node.where + ": node '" + node.id + "' (" + node.type +
                 ") would write the same file for every item: give it the manifest's 'output' "
                 "column or a column '" + node.id + ".path'");
    }
  }
  if (!errors.empty()) return errors.status();
  return targets;
}

StatusOr<BatchSummary> run_batch(const Manifest& manifest, pipeline::Registry& registry,
                                 const BatchOptions& options) {
  Runner runner(manifest, registry, options);
  return runner.run();
}

}  // namespace exvis::batch
