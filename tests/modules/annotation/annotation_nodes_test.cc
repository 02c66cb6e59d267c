// Tests of annotation.textgrid and annotation.htk_lab: the segments of hand-written files, and
// messages naming the file line for bad ones.
#include <gtest/gtest.h>

#include <string>

#include "base/file_util.h"
#include "base/sequence.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::annotation {
namespace {

using testing::linked_registry;
using testing::run_error;
using testing::run_yaml;

// A long-form TextGrid with a "words" and a "phones" tier ("kids", 0-0.5 s, after silence).
std::string textgrid(const std::string& third_phone_start) {
  return "File type = \"ooTextFile\"\n"
         "Object class = \"TextGrid\"\n"
         "\n"
         "xmin = 0\n"
         "xmax = 0.5\n"
         "tiers? <exists>\n"
         "size = 2\n"
         "item []:\n"
         "    item [1]:\n"
         "        class = \"IntervalTier\"\n"
         "        name = \"words\"\n"
         "        xmin = 0\n"
         "        xmax = 0.5\n"
         "        intervals: size = 2\n"
         "        intervals [1]:\n"
         "            xmin = 0\n"
         "            xmax = 0.1\n"
         "            text = \"\"\n"
         "        intervals [2]:\n"
         "            xmin = 0.1\n"
         "            xmax = 0.5\n"
         "            text = \"kids\"\n"
         "    item [2]:\n"
         "        class = \"IntervalTier\"\n"
         "        name = \"phones\"\n"
         "        xmin = 0\n"
         "        xmax = 0.5\n"
         "        intervals: size = 4\n"
         "        intervals [1]:\n"
         "            xmin = 0\n"
         "            xmax = 0.1\n"
         "            text = \"\"\n"
         "        intervals [2]:\n"
         "            xmin = 0.1\n"
         "            xmax = 0.2\n"
         "            text = \"K\"\n"
         "        intervals [3]:\n"
         "            xmin = " + third_phone_start + "\n"
         "            xmax = 0.35\n"
         "            text = \"IH1\"\n"
         "        intervals [4]:\n"
         "            xmin = 0.35\n"
         "            xmax = 0.5\n"
         "            text = \"D Z\"\n";
}

std::string textgrid_node(const std::string& params) {
  return "nodes:\n  - id: phones\n    type: annotation.textgrid\n    params: {" + params + "}\n";
}

TEST(AnnotationNodes, Contracts) {
  pipeline::Registry registry = linked_registry();
  for (const char* type : {"annotation.textgrid", "annotation.htk_lab"}) {
    const pipeline::NodeInfo* info = registry.find(type);
    ASSERT_NE(info, nullptr) << type;
    EXPECT_TRUE(info->contract.inputs().empty());
    ASSERT_EQ(info->contract.outputs().size(), 1u);
    EXPECT_EQ(info->contract.outputs()[0].name, "phones");
    EXPECT_EQ(info->contract.outputs()[0].type.name, "annotation");
    EXPECT_TRUE(info->contract.params()[static_cast<size_t>(info->contract.find_param("path"))].required);
  }
  const pipeline::Contract& c = registry.find("annotation.textgrid")->contract;
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("tier"))].summary(),
            "string, default phones");
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("keep_silence"))].summary(),
            "bool, default true");
}

TEST(TextGridNode, ReadsTheChosenTier) {
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "take.TextGrid", textgrid("0.2")).ok());
  pipeline::Registry registry = linked_registry();

  StatusOr<pipeline::Outputs> outputs =
      run_yaml(dir / "graph.yaml", textgrid_node("path: take.TextGrid"), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto phones = outputs->get<Annotation>("phones.phones");
  ASSERT_NE(phones, nullptr);
  ASSERT_EQ(phones->segments.size(), 4u);
  EXPECT_EQ(phones->segments[0].label, "");  // silence kept
  EXPECT_EQ(phones->segments[1].label, "K");
  EXPECT_DOUBLE_EQ(phones->segments[1].start, 0.1);
  EXPECT_DOUBLE_EQ(phones->segments[1].end, 0.2);
  EXPECT_EQ(phones->segments[3].label, "D Z");
  EXPECT_DOUBLE_EQ(phones->segments[3].end, 0.5);

  outputs = run_yaml(dir / "graph.yaml",
                     textgrid_node("path: take.TextGrid, tier: words, keep_silence: false"), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto words = outputs->get<Annotation>("phones.phones");
  ASSERT_EQ(words->segments.size(), 1u);
  EXPECT_EQ(words->segments[0].label, "kids");
  EXPECT_DOUBLE_EQ(words->segments[0].start, 0.1);
}

TEST(TextGridNode, BadFilesAreErrorsNamingTheLine) {
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  const std::string at =
      (dir / "graph.yaml").string() + ":2:5: node 'phones' (annotation.textgrid): ";
  const std::string grid = (dir / "take.TextGrid").string();

  // Interval 3 starts at 0.15 s, inside interval 2 (0.1-0.2 s); its start is on line 38.
  ASSERT_TRUE(write_file_atomically(dir / "take.TextGrid", textgrid("0.15")).ok());
  const std::string overlap =
      run_error(dir / "graph.yaml", textgrid_node("path: take.TextGrid"), registry);
  EXPECT_EQ(overlap.rfind(at + grid + ":38: ", 0), 0u) << overlap;
  EXPECT_NE(overlap.find("before interval"), std::string::npos) << overlap;

  ASSERT_TRUE(write_file_atomically(dir / "take.TextGrid", textgrid("0.2")).ok());
  const std::string no_tier =
      run_error(dir / "graph.yaml", textgrid_node("path: take.TextGrid, tier: visemes"), registry);
  EXPECT_EQ(no_tier.rfind(at + grid, 0), 0u) << no_tier;
  EXPECT_NE(no_tier.find("'visemes'"), std::string::npos) << no_tier;

  EXPECT_EQ(run_error(dir / "graph.yaml", textgrid_node("path: none.TextGrid"), registry),
            at + "no such file '" + (dir / "none.TextGrid").string() + "'");

  ASSERT_TRUE(write_file_atomically(dir / "empty.TextGrid", "").ok());
  const std::string empty =
      run_error(dir / "graph.yaml", textgrid_node("path: empty.TextGrid"), registry);
  EXPECT_EQ(empty.rfind(at + (dir / "empty.TextGrid").string(), 0), 0u) << empty;

  StatusOr<pipeline::Graph> graph =
      testing::load_yaml(dir / "graph.yaml", textgrid_node("path: take.TextGrid, tier: \"\""), registry);
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().message(), (dir / "graph.yaml").string() +
                                          ":2:5: node 'phones' (annotation.textgrid): "
                                          "params.tier: expected a tier name, got ''");
}

std::string lab_node(const std::string& path) {
  return "nodes:\n  - {id: phones, type: annotation.htk_lab, params: {path: " + path + "}}\n";
}

TEST(HtkLabNode, ReadsSegmentsIn100NanosecondUnits) {
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "take.lab",
                                    "0 3500000 sil\n3500000 4200000 k -12.5\n4200000 6100000 ih\n")
                  .ok());
  pipeline::Registry registry = linked_registry();
  StatusOr<pipeline::Outputs> outputs = run_yaml(dir / "graph.yaml", lab_node("take.lab"), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto phones = outputs->get<Annotation>("phones.phones");
  ASSERT_EQ(phones->segments.size(), 3u);
  EXPECT_EQ(phones->segments[0].label, "sil");
  EXPECT_DOUBLE_EQ(phones->segments[0].end, 0.35);
  EXPECT_EQ(phones->segments[1].label, "k");  // the score column is ignored
  EXPECT_DOUBLE_EQ(phones->segments[1].start, 0.35);
  EXPECT_DOUBLE_EQ(phones->segments[2].end, 0.61);
}

TEST(HtkLabNode, BadFilesAreErrorsNamingTheLine) {
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  const std::string at = (dir / "graph.yaml").string() + ":2:5: node 'phones' (annotation.htk_lab): ";
  const std::string lab = (dir / "take.lab").string();
  ASSERT_TRUE(write_file_atomically(dir / "take.lab", "0 3500000 sil\n3000000 4200000 k\n").ok());
  const std::string overlap = run_error(dir / "graph.yaml", lab_node("take.lab"), registry);
  EXPECT_EQ(overlap.rfind(at + lab + ":2: ", 0), 0u) << overlap;
  EXPECT_NE(overlap.find("segment 'k' starts at"), std::string::npos) << overlap;

  ASSERT_TRUE(write_file_atomically(dir / "take.lab", "").ok());
  EXPECT_EQ(run_error(dir / "graph.yaml", lab_node("take.lab"), registry),
            at + lab + ": empty file, expected segments");
  EXPECT_EQ(run_error(dir / "graph.yaml", lab_node("gone.lab"), registry),
            at + "no such file '" + (dir / "gone.lab").string() + "'");
}

}  // namespace
}  // namespace exvis::annotation
