// Batch manifests: CSV and JSON Lines, values, and errors that name the file and line.
#include "pipeline/batch/manifest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::batch {
namespace {

using ::testing::HasSubstr;

TEST(CsvManifest, ReadsItemsWithQuotedCellsAndLineNumbers) {
  const std::string text =
      "id,input,bundle,output\n"
      "# a comment line\n"
      "a,takes/a.npy,happy.bundle,out/a.glb\n"
      "\n"
      "\"b\",\"takes/with, comma.npy\",,\"out/say \"\"hi\"\".glb\"\r\n"
      "c,\"two\nlines.npy\",sad.bundle,out/c.glb\n"
      "d,takes/d.npy,happy.bundle,out/d.glb";
  StatusOr<Manifest> m = parse_csv_manifest(text, "jobs/lines.csv");
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->base_dir, "jobs");
  EXPECT_EQ(m->columns, (std::vector<std::string>{"input", "bundle", "output"}));
  ASSERT_EQ(m->items.size(), 4u);
  EXPECT_EQ(m->items[0].id, "a");
  EXPECT_EQ(m->items[0].line, 3);
  EXPECT_EQ(m->items[1].id, "b");
  EXPECT_EQ(m->items[1].line, 5);
  EXPECT_EQ(m->items[1].find("input")->items.front(), "takes/with, comma.npy");
  EXPECT_EQ(m->items[1].find("bundle"), nullptr);  // empty cell: unset
  EXPECT_EQ(m->items[1].find("output")->items.front(), "out/say \"hi\".glb");
  EXPECT_EQ(m->items[1].find("output")->where, "jobs/lines.csv:5: column 'output'");
  EXPECT_EQ(m->items[2].find("input")->items.front(), "two\nlines.npy");
  EXPECT_EQ(m->items[2].line, 6);
  EXPECT_EQ(m->items[3].line, 8);  // after the quoted line break
}

TEST(CsvManifest, ReportsEveryBadLineWithFileAndLine) {
  const std::string text =
      "id,input,output\n"
      "a,x.npy,a.glb\n"
      "b,y.npy\n"
      ",z.npy,c.glb\n"
      "a,w.npy,d.glb\n";
  StatusOr<Manifest> m = parse_csv_manifest(text, "lines.csv");
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.status().message(), HasSubstr("lines.csv:3: 2 cells, the header has 3"));
  EXPECT_THAT(m.status().message(), HasSubstr("lines.csv:4: empty id"));
  EXPECT_THAT(m.status().message(), HasSubstr("lines.csv:5: duplicate id 'a' (first on line 2)"));
}

TEST(CsvManifest, RefusesBadHeadersAndEmptyFiles) {
  EXPECT_THAT(parse_csv_manifest("input,output\nx,y\n", "m.csv").status().message(),
              HasSubstr("m.csv:1: the header has no 'id' column"));
  EXPECT_THAT(parse_csv_manifest("id,output,output\nx,y,z\n", "m.csv").status().message(),
              HasSubstr("m.csv:1: column 'output' appears twice"));
  EXPECT_THAT(parse_csv_manifest("id,in put\nx,y\n", "m.csv").status().message(),
              HasSubstr("m.csv:1: header cell 2 'in put': expected a column name"));
  EXPECT_THAT(parse_csv_manifest("", "m.csv").status().message(), HasSubstr("m.csv: empty manifest"));
  EXPECT_THAT(parse_csv_manifest("id,output\n", "m.csv").status().message(),
              HasSubstr("m.csv: the manifest has a header but no items"));
  EXPECT_THAT(parse_csv_manifest("id,output\na,\"open\n", "m.csv").status().message(),
              HasSubstr("m.csv:2: a quoted cell is not closed"));
}

TEST(JsonlManifest, ReadsScalarsListsAndNulls) {
  const std::string text =
      "{\"id\": \"a\", \"input\": \"a.npy\", \"intensity\": 0.5, \"output\": \"a.glb\"}\n"
      "\n"
      "{\"id\": 7, \"text\": \"kids are talking\", \"intensity\": null, \"glb.mode\": \"baked\", "
      "\"output\": \"b.glb\", \"shape.points\": [1, 2, \"x\"]}\n";
  StatusOr<Manifest> m = parse_jsonl_manifest(text, "lines.jsonl");
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->items.size(), 2u);
  EXPECT_EQ(m->items[0].find("intensity")->items.front(), "0.5");
  EXPECT_EQ(m->items[1].id, "7");
  EXPECT_EQ(m->items[1].line, 3);
  EXPECT_EQ(m->items[1].find("intensity"), nullptr);
  EXPECT_EQ(m->items[1].find("text")->items.front(), "kids are talking");
  const ManifestValue* list = m->items[1].find("shape.points");
  ASSERT_NE(list, nullptr);
  EXPECT_TRUE(list->list);
  EXPECT_EQ(list->items, (std::vector<std::string>{"1", "2", "x"}));
  EXPECT_EQ(m->columns, (std::vector<std::string>{"input", "intensity", "output", "glb.mode",
                                                  "shape.points", "text"}));
}

TEST(JsonlManifest, ReportsEveryBadLine) {
  const std::string text =
      "{\"id\": \"a\", \"output\": \"a.glb\"}\n"
      "{\"id\": \"b\", \"output\": }\n"
      "[1, 2]\n"
      "{\"output\": \"c.glb\"}\n"
      "{\"id\": \"a\", \"output\": {\"nested\": 1}}\n"
      "{\"id\": \"a\", \"output\": \"d.glb\"}\n";
  StatusOr<Manifest> m = parse_jsonl_manifest(text, "l.jsonl");
  ASSERT_FALSE(m.ok());
  const std::string& msg = m.status().message();
  EXPECT_THAT(msg, HasSubstr("l.jsonl:2: invalid JSON"));
  EXPECT_THAT(msg, HasSubstr("l.jsonl:3: expected a JSON object"));
  EXPECT_THAT(msg, HasSubstr("l.jsonl:4: no \"id\""));
  EXPECT_THAT(msg, HasSubstr("l.jsonl:5: column 'output': expected a string, a number"));
  EXPECT_THAT(msg, HasSubstr("l.jsonl:6: duplicate id 'a' (first on line 1)"));
}

TEST(LoadManifest, ChoosesTheFormatByExtension) {
  exvis::testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "m.jsonl", "{\"id\": \"x\", \"output\": \"x.glb\"}\n").ok());
  ASSERT_TRUE(write_file_atomically(dir / "m.csv", "id,output\ny,y.glb\n").ok());
  StatusOr<Manifest> jsonl = load_manifest(dir / "m.jsonl");
  StatusOr<Manifest> csv = load_manifest(dir / "m.csv");
  ASSERT_TRUE(jsonl.ok() && csv.ok());
  EXPECT_EQ(jsonl->items.front().id, "x");
  EXPECT_EQ(csv->items.front().id, "y");
  EXPECT_EQ(csv->base_dir, dir.path());
  EXPECT_FALSE(load_manifest(dir / "absent.csv").ok());
}

}  // namespace
}  // namespace exvis::batch
