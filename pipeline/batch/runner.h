// The batch runner: one pipeline graph run once per manifest item, items in parallel on oneTBB,
// bundles loaded once and shared, completed items skipped after checking their records.
//
// How manifest columns reach the graph (manifest.h lists the columns):
//   input          -> `path` of the graph's one source node (type source.*) with a path
//   text, phones   -> the parameter of that name of the one node that has it (a synthesizing
//                     source such as source.synthesized)
//   bundle         -> `bundle` of the graph's one transform.expression node
//   intensity      -> `intensity` of that node (batch.expression, shared_bundles.h)
//   output         -> `path` of the graph's one sink node (type sink.*) with a path; required
//   NODE.PARAM     -> parameter PARAM of node NODE
// A column that maps to no node, or to several, is an error before anything runs, and so is a
// sink whose path no column sets (every item would write the same file).
//
// Per item: build the graph with the item's values (errors name the manifest line and column);
// checksum the inputs (source paths, text, phones) and the configuration (graph file, --set
// overrides, the item's values, each expression bundle's bundle.yaml, the files of any other
// node's `bundle` or `topology`); skip the item when its completion
// record (completion.h) matches, unless `force`; else run it, then write the record. A failing
// item is recorded with its error and never stops the others.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "base/status.h"
#include "pipeline/batch/manifest.h"
#include "pipeline/batch/results.h"
#include "pipeline/batch/shard.h"
#include "pipeline/graph_config.h"
#include "pipeline/registry.h"

namespace exvis::batch {

struct BatchCounts {
  int selected = 0;  // items of this shard
  int done = 0;
  int skipped = 0;
  int failed = 0;
  int finished() const { return done + skipped + failed; }
};

struct BatchOptions {
  std::filesystem::path graph;         // the pipeline graph file
  std::vector<std::string> overrides;  // node.param=value for every item (as `exvis run --set`)
  int jobs = 0;                        // worker threads; 0: one per core
  Shard shard;
  bool force = false;                  // redo items that are complete
  ResultsLog* results = nullptr;       // where each item's result line goes; may be null
  // Called as each item finishes (one call at a time, from the worker that ran it).
  std::function<void(const ItemResult&, const BatchCounts&)> on_item;
};

struct BatchSummary {
  BatchCounts counts;
  int bundles_loaded = 0;  // bundle folders read from disk
  double seconds = 0;
};

// Which graph parameter each manifest column sets.
struct ColumnTarget {
  std::string column;
  std::string node;
  std::string param;
};

// The targets of every column of `manifest` in the graph `config` (types looked up in
// `registry`), or every column that maps to nothing or to several nodes, one a line.
StatusOr<std::vector<ColumnTarget>> map_columns(const Manifest& manifest,
                                                const pipeline::GraphConfig& config,
                                                const pipeline::Registry& registry);

// Runs the items of `options.shard`. Fails only when the batch cannot start (unreadable graph,
// columns that map to nothing, two items with one output, an unwritable results file); item
// failures are counted in the summary and reported to `on_item` and the results file.
StatusOr<BatchSummary> run_batch(const Manifest& manifest, pipeline::Registry& registry,
                                 const BatchOptions& options);

}  // namespace exvis::batch
