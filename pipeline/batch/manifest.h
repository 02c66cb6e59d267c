// Batch manifests: one line per utterance (id, input, bundle, output, ...), as CSV or JSON Lines.
//
//   id,input,bundle,intensity,output                       # CSV: a header, then one row an item
//   line_0001,takes/0001.npy,bundles/happy.bundle,0.8,out/0001.glb
//
//   {"id": "line_0001", "input": "takes/0001.npy", "bundle": "bundles/happy.bundle", "output": "out/0001.glb"}
//
// Columns (pipeline/batch/runner.h says how they reach the graph):
//   id         required, unique, non-empty: names the item in logs and results
//   input      a captured neutral take (OpenFace CSV, .npy, OBJ folder): the source node's path
//   text, phones  what a synthesizing source node (a node with a `text` / `phones` parameter) says
//   bundle     an expression bundle: the transform.expression node's bundle
//   intensity  how far to go towards the expression: 0 = the input, 1 = the bundle's transform
//   output     the file the sink writes; completion is recorded beside it
//   NODE.PARAM any parameter of any node of the graph, as `--set` would set it
// Relative paths are relative to the manifest's folder. An empty CSV cell or a JSON null
// leaves the column unset for that item.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace exvis::batch {

struct ManifestValue {
  std::string column;
  std::vector<std::string> items;  // the value: one item for a scalar, several for a JSON list
  bool list = false;               // written as a JSON list
  std::string where;               // "dub.csv:12: column 'input'"
};

struct ManifestItem {
  std::string id;
  int line = 0;                       // 1-based line of the manifest where the item starts
  std::vector<ManifestValue> values;  // every set column but id, in column order

  // The value of a column, or nullptr when the item leaves it unset.
  const ManifestValue* find(std::string_view column) const;
};

struct Manifest {
  std::filesystem::path file;       // as given, for messages
  std::filesystem::path base_dir;   // relative paths in the manifest are relative to this
  std::vector<std::string> columns;  // every column seen, in order of first appearance (no id)
  std::vector<ManifestItem> items;   // in file order
};

// Reads a manifest: `.jsonl` / `.ndjson` files as JSON Lines, anything else as CSV. Errors name
// the file and the line, all of them at once: "dub.csv:7: 4 cells, the header has 5",
// "dub.jsonl:3: invalid JSON: ...", "dub.csv:9: duplicate id 'line_02' (first on line 4)".
StatusOr<Manifest> load_manifest(const std::filesystem::path& file);

// The same from text; `file` names it in messages and anchors relative paths.
StatusOr<Manifest> parse_csv_manifest(std::string_view text, const std::filesystem::path& file);
StatusOr<Manifest> parse_jsonl_manifest(std::string_view text, const std::filesystem::path& file);

}  // namespace exvis::batch
