// Tests for plugins: the example plugin loaded and run, and every way loading can fail.
#include "pipeline/plugin.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <exception>

#include <filesystem>
#include <string>

#include "base/file_util.h"
#include "pipeline/describe.h"
#include "pipeline/executor.h"
#include "pipeline/graph.h"
#include "tests/pipeline/test_nodes.h"
#include "tests/support/test_data.h"

namespace exvis::pipeline {
namespace {

using testing::make_registry;

const std::filesystem::path kExample = EXVIS_EXAMPLE_PLUGIN;
const std::filesystem::path kWrongAbi = EXVIS_WRONG_ABI_PLUGIN;
const std::filesystem::path kNoRegister = EXVIS_NO_REGISTER_PLUGIN;
const std::filesystem::path kFailing = EXVIS_FAILING_PLUGIN;

TEST(PluginTest, LoadsTheExamplePluginAndRunsItsNode) {
  Registry registry = make_registry();
  ASSERT_TRUE(load_plugin(kExample, registry).ok());
  const NodeInfo* info = registry.find("example.scale");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->origin, kExample.string());
  EXPECT_EQ(describe_node(*info),
            "example.scale: multiplies a number by a positive factor\n"
            "  from plugin '" + kExample.string() + "'\n"
            "  inputs:\n"
            "    value  double  the number\n"
            "  outputs:\n"
            "    scaled  double  factor x value\n"
            "  params:\n"
            "    factor  double > 0, default 1  the factor\n");

  // A plugin node wired to nodes of the program: port types match across the library boundary.
  StatusOr<GraphConfig> config = parse_graph_config(R"(nodes:
  - {id: two, type: test.constant, params: {number: 2}}
  - {id: louder, type: example.scale, inputs: {value: two.value}, params: {factor: 1.5}}
  - {id: sum, type: test.add, inputs: {a: louder.scaled, b: two.value}}
)",
                                                    "g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  StatusOr<Graph> graph = build_graph(*config, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<double>("louder.scaled"), 3.0);
  EXPECT_EQ(*outputs->get<double>("sum.sum"), 5.0);

  // The plugin's contract is validated like any other.
  ASSERT_TRUE(apply_overrides(*config, {"louder.factor=0"}).ok());
  EXPECT_EQ(build_graph(*config, registry).status().message(),
            "--set 'louder.factor=0': expected a number > 0, got 0");
}

TEST(PluginTest, GraphFileListsPluginsRelativeToItself) {
  exvis::testing::TempDir dir;
  const std::filesystem::path relative = std::filesystem::relative(kExample, dir.path());
  ASSERT_TRUE(relative.is_relative());
  ASSERT_TRUE(write_file_atomically(dir / "g.yaml", "plugins: [" + relative.string() +
                                                        "]\nnodes:\n"
                                                        "  - {id: two, type: test.constant, "
                                                        "params: {number: 2}}\n"
                                                        "  - {id: x, type: example.scale, "
                                                        "inputs: {value: two.value}}\n")
                  .ok());
  Registry registry = make_registry();
  StatusOr<Graph> graph = load_graph(dir / "g.yaml", registry, {"x.factor=4"});
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<double>("x.scaled"), 8.0);
}

TEST(PluginTest, MissingPluginInAGraphFileGivesItsPosition) {
  exvis::testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "g.yaml",
                                    "plugins:\n  - libnope.so\nnodes:\n  - {id: a, type: t.x}\n")
                  .ok());
  Registry registry;
  StatusOr<Graph> graph = load_graph(dir / "g.yaml", registry);
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().message(), (dir / "g.yaml").string() + ":2:5: plugins[0]: plugin '" +
                                          (dir / "libnope.so").string() + "': no such file");
}

TEST(PluginTest, RefusesAnotherAbiVersion) {
  Registry registry = make_registry();
  Status status = load_plugin(kWrongAbi, registry);
  EXPECT_EQ(status.code(), ErrorCode::kUnsupported);
  EXPECT_EQ(status.message(), "plugin '" + kWrongAbi.string() +
                                  "' was built for exvis plugin ABI 2, this exvis has ABI 1; "
                                  "rebuild the plugin against this exvis");
  EXPECT_EQ(registry.size(), 6u);
}

TEST(PluginTest, MissingEntryPointFileOrLibrary) {
  Registry registry;
  EXPECT_EQ(load_plugin(kNoRegister, registry).message(),
            "plugin '" + kNoRegister.string() + "': no entry point 'exvis_plugin_register'");
  EXPECT_EQ(load_plugin("/nonexistent/libx.so", registry).message(),
            "plugin '/nonexistent/libx.so': no such file");

  exvis::testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "libtext.so", "not a shared library\n").ok());
  const std::string message = load_plugin(dir / "libtext.so", registry).message();
  const std::string prefix = "plugin '" + (dir / "libtext.so").string() + "': cannot load: ";
  EXPECT_EQ(message.substr(0, prefix.size()), prefix);
  EXPECT_EQ(load_plugin(dir.path(), registry).message(),
            "plugin '" + dir.path().string() + "': is a folder, expected a shared library");
  // A shared library that is not an exvis plugin: the C++ runtime this test runs on.
  Dl_info runtime{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&std::terminate), &runtime), 0);
  ASSERT_NE(runtime.dli_fname, nullptr);
  EXPECT_EQ(load_plugin(runtime.dli_fname, registry).message(),
            "plugin '" + std::string(runtime.dli_fname) +
                "': no entry point 'exvis_plugin_abi_version'; is it an exvis plugin?");
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginTest, FailedRegistrationAddsNothing) {
  Registry registry = make_registry();
  EXPECT_EQ(load_plugin(kFailing, registry).message(),
            "plugin '" + kFailing.string() +
                "': invalid node type name 'Half Second' (dot-separated lower-case letters, "
                "digits and '_', e.g. align.dtw)");
  EXPECT_EQ(registry.find("half.first"), nullptr);
  EXPECT_EQ(registry.size(), 6u);
}

TEST(PluginTest, LoadingTwiceIsADuplicate) {
  Registry registry;
  ASSERT_TRUE(load_plugin(kExample, registry).ok());
  EXPECT_EQ(load_plugin(kExample, registry).message(),
            "plugin '" + kExample.string() + "': node type 'example.scale' is already registered "
            "(from plugin '" + kExample.string() + "')");
  EXPECT_EQ(registry.size(), 1u);
  // A separate registry takes the same plugin again.
  Registry other;
  EXPECT_TRUE(load_plugin(kExample, other).ok());
}

}  // namespace
}  // namespace exvis::pipeline
