// Shards: --shard K/N, Slurm array and Kubernetes indexed-job variables, exact cover.
#include "pipeline/batch/shard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

namespace exvis::batch {
namespace {

using ::testing::HasSubstr;

GetEnv env(std::map<std::string, std::string> vars) {
  auto held = std::make_shared<std::map<std::string, std::string>>(std::move(vars));
  return [held](const char* name) -> const char* {
    auto it = held->find(name);
    return it == held->end() ? nullptr : it->second.c_str();
  };
}

TEST(Shard, ParsesKOverN) {
  StatusOr<Shard> s = parse_shard("2/4");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 4);
  for (const char* bad : {"4/4", "-1/4", "1/0", "1", "a/b", "1/4x", "/4", ""}) {
    StatusOr<Shard> r = parse_shard(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_THAT(r.status().message(), HasSubstr("expected K/N with 0 <= K < N")) << bad;
  }
}

TEST(Shard, EveryItemBelongsToExactlyOneShard) {
  for (int n = 1; n <= 6; ++n) {
    for (std::size_t item = 0; item < 50; ++item) {
      int owners = 0;
      for (int k = 0; k < n; ++k) owners += Shard{k, n, "--shard"}.contains(item) ? 1 : 0;
      EXPECT_EQ(owners, 1) << "item " << item << " of " << n << " shards";
    }
  }
  // Round robin: shard 1 of 3 takes items 1, 4, 7, ...
  EXPECT_TRUE((Shard{1, 3, ""}.contains(7)));
  EXPECT_FALSE((Shard{1, 3, ""}.contains(8)));
}

TEST(Shard, FlagWinsOverTheEnvironment) {
  StatusOr<Shard> s = select_shard(std::string("1/2"), env({{"SLURM_ARRAY_TASK_ID", "3"},
                                                            {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->text(), "1/2");
  EXPECT_EQ(s->source, "--shard");
}

TEST(Shard, SlurmArrays) {
  StatusOr<Shard> s = select_shard(std::nullopt, env({{"SLURM_ARRAY_TASK_ID", "3"},
                                                      {"SLURM_ARRAY_TASK_COUNT", "4"},
                                                      {"SLURM_ARRAY_TASK_MIN", "0"}}));
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->text(), "3/4");
  EXPECT_EQ(s->source, "SLURM_ARRAY_TASK_ID");
  // --array=1-8: task 1 is shard 0.
  s = select_shard(std::nullopt, env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "8"},
                                      {"SLURM_ARRAY_TASK_MIN", "1"}}));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->text(), "0/8");
  // --array=0-14:2 (8 tasks): task 14 is shard 7.
  s = select_shard(std::nullopt, env({{"SLURM_ARRAY_TASK_ID", "14"}, {"SLURM_ARRAY_TASK_COUNT", "8"},
                                      {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_STEP", "2"}}));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->text(), "7/8");
  // --array=1,5,9: no arithmetic mapping.
  s = select_shard(std::nullopt, env({{"SLURM_ARRAY_TASK_ID", "9"}, {"SLURM_ARRAY_TASK_COUNT", "3"},
                                      {"SLURM_ARRAY_TASK_MIN", "1"}}));
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("SLURM_ARRAY_TASK_ID=9 is not one of 3 tasks"));
  s = select_shard(std::nullopt, env({{"SLURM_ARRAY_TASK_ID", "1"}}));
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("SLURM_ARRAY_TASK_COUNT is not"));
  s = select_shard(std::nullopt, env({{"SLURM_ARRAY_TASK_ID", "x"}}));
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("SLURM_ARRAY_TASK_ID='x': expected an integer >= 0"));
}

TEST(Shard, KubernetesIndexedJobs) {
  StatusOr<Shard> s = select_shard(std::nullopt, env({{"JOB_COMPLETION_INDEX", "2"}, {"JOB_COMPLETIONS", "5"}}));
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->text(), "2/5");
  EXPECT_EQ(s->source, "JOB_COMPLETION_INDEX");
  s = select_shard(std::nullopt, env({{"JOB_COMPLETION_INDEX", "2"}}));
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("JOB_COMPLETIONS is not"));
  s = select_shard(std::nullopt, env({{"JOB_COMPLETION_INDEX", "5"}, {"JOB_COMPLETIONS", "5"}}));
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("is not below JOB_COMPLETIONS=5"));
}

TEST(Shard, WholeManifestWithoutFlagOrScheduler) {
  StatusOr<Shard> s = select_shard(std::nullopt, env({}));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->text(), "0/1");
  EXPECT_TRUE(s->contains(12345));
}

}  // namespace
}  // namespace exvis::batch
