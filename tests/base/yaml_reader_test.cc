// Located YAML reading: every refusal names file:line:column and the key path.
#include "base/yaml_reader.h"

#include <gtest/gtest.h>

namespace exvis::yaml {
namespace {

TEST(YamlReader, ReadsTypedValues) {
  StatusOr<MapReader> doc = MapReader::parse(
      "name: happy\nsize: 12\nrate: 29.97\nok: true\nshape: [5, 4]\nw: [0.5, 1.5e-3]\n"
      "sub: {a: x}\nitems:\n  - {n: 1}\n  - {n: 2}\n",
      "b.yaml");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  EXPECT_EQ(*doc->string("name"), "happy");
  EXPECT_EQ(*doc->integer("size"), 12);
  EXPECT_DOUBLE_EQ(*doc->number("rate"), 29.97);
  EXPECT_TRUE(*doc->boolean("ok"));
  EXPECT_EQ(*doc->integers("shape"), (std::vector<int64_t>{5, 4}));
  EXPECT_EQ(*doc->numbers("w"), (std::vector<double>{0.5, 1.5e-3}));
  EXPECT_EQ(*doc->map("sub")->string("a"), "x");
  StatusOr<std::vector<MapReader>> items = doc->maps("items");
  ASSERT_TRUE(items.ok());
  ASSERT_EQ(items->size(), 2u);
  EXPECT_EQ(*(*items)[1].integer("n"), 2);
}

TEST(YamlReader, ErrorsSayWhereAndWhat) {
  StatusOr<MapReader> doc =
      MapReader::parse("name: happy\nshape: [5, x]\nsize: big\nsub:\n  a: 1\n", "b.yaml");
  ASSERT_TRUE(doc.ok());
  EXPECT_EQ(doc->integers("shape").status().message(),
            "b.yaml:2:12: shape[1]: expected an integer, got 'x'");
  EXPECT_EQ(doc->integer("size").status().message(), "b.yaml:3:7: size: expected an integer, got 'big'");
  EXPECT_EQ(doc->string("missing").status().message(), "b.yaml:1:1: missing key 'missing'");
  EXPECT_EQ(doc->map("sub")->string("b").status().message(), "b.yaml:5:3: sub: missing key 'b'");
  EXPECT_EQ(doc->check_keys({"name", "shape", "size"}).message(),
            "b.yaml:4:1: sub: unknown key 'sub', expected one of name, shape, size");
}

TEST(YamlReader, RefusesBrokenDocuments) {
  EXPECT_EQ(MapReader::parse("", "e.yaml").status().message(), "e.yaml: empty file, expected a YAML map");
  EXPECT_EQ(MapReader::parse("- a\n- b\n", "l.yaml").status().message(),
            "l.yaml:1:1: expected a YAML map at the top, got a list");
  StatusOr<MapReader> truncated = MapReader::parse("a: [1, 2\n", "t.yaml");
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.status().message().rfind("t.yaml:", 0), 0u) << truncated.status().message();
  EXPECT_NE(truncated.status().message().find("invalid yaml"), std::string::npos);
}

}  // namespace
}  // namespace exvis::yaml
