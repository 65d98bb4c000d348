#include "tools/batch/results_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/batch/test_util.h"

namespace shoal::batch {
namespace {

using testing::TempDir;
using testing::WriteText;
using Flat = std::vector<std::pair<std::string, std::string>>;

TEST(FlattenSummary, DevicesObjectGivesNameDotKeyColumns) {
  const auto summary = nlohmann::ordered_json::parse(R"({
    "status": "complete",
    "devices": {"D1": {"period": 2, "ratio": -0.5}, "D2": {"period": 4, "mirror": true}},
    "run": {"steps": 100}
  })");
  EXPECT_EQ(FlattenSummary(summary), (Flat{{"D1.period", "2"},
                                           {"D1.ratio", "-0.5"},
                                           {"D2.period", "4"},
                                           {"D2.mirror", "true"},
                                           {"run.steps", "100"}}));
}

TEST(FlattenSummary, DevicesArrayUsesTheirNames) {
  const auto summary = nlohmann::ordered_json::parse(R"({
    "devices": [{"name": "D1", "amplitudes": [0.1, 0.2]}, {"name": "D2", "sync_time": null}]
  })");
  EXPECT_EQ(FlattenSummary(summary),
            (Flat{{"D1.amplitudes.0", "0.1"}, {"D1.amplitudes.1", "0.2"}, {"D2.sync_time", ""}}));
}

TEST(FlattenSummary, WallClockKeysAreLeftOut) {
  const auto summary = nlohmann::ordered_json::parse(R"({
    "timings": {"solve": 1.5}, "wall_time": 3.0, "host": "n01",
    "field": {"solves": 7, "wall_time_per_solve": 0.1, "seconds": 0.4, "solve_seconds": 0.3},
    "wall_seconds": {"total": 2.0}
  })");
  EXPECT_EQ(FlattenSummary(summary), (Flat{{"field.solves", "7"}}));
}

TEST(FlattenSummary, RealsUseShortestRoundTripText) {
  const auto summary = nlohmann::ordered_json::parse(R"({"x": 0.1, "y": 1e-300, "z": 3.0})");
  EXPECT_EQ(FlattenSummary(summary), (Flat{{"x", "0.1"}, {"y", "1e-300"}, {"z", "3"}}));
}

TEST(ResultsTable, CsvQuotesCommasQuotesAndNewlines) {
  ResultsTable t;
  t.columns = {"a", "b"};
  t.rows = {{"x,y", "say \"hi\""}, {"plain", "two\nlines"}};
  EXPECT_EQ(t.ToCsv(), "a,b\n\"x,y\",\"say \"\"hi\"\"\"\nplain,\"two\nlines\"\n");
}

TEST(ResultsTable, RowsFollowTheManifestAndMetricsUnionInIndexOrder) {
  TempDir tmp;
  Manifest m;
  m.parameters = {"tank.water_conductivity"};
  m.has_seed = true;
  for (size_t i = 0; i < 3; ++i) {
    RunRecord r;
    r.index = i;
    r.dir = "r" + std::to_string(i);
    r.values = {std::to_string(i)};
    r.seed = 100 + static_cast<int64_t>(i);
    r.status = i == 1 ? RunStatus::kFailed : RunStatus::kComplete;
    r.exit_code = i == 1 ? 3 : 0;
    r.error = i == 1 ? "bad thing\nmore" : "";
    m.runs.push_back(r);
  }
  WriteText(tmp.path() / "runs/r0/summary.json",
            R"({"status":"complete","seed":100,"devices":{"D1":{"period":2}}})");
  WriteText(tmp.path() / "runs/r2/summary.json",
            R"({"status":"complete","seed":102,"devices":{"D1":{"period":4,"ratio":0.5}}})");
  const ResultsTable t = BuildResultsTable(m, tmp.path());
  EXPECT_EQ(t.ToCsv(),
            "index,tank.water_conductivity,replicate,seed,status,exit_code,summary.seed,D1.period,"
            "D1.ratio,error\n"
            "0,0,0,100,complete,0,100,2,,\n"
            "1,1,0,101,failed,3,,,,bad thing\n"
            "2,2,0,102,complete,0,102,4,0.5,\n");
}

TEST(Manifest, TextRoundTripSortsRunsByIndex) {
  Manifest m;
  m.sweep_file = "s.toml";
  m.sweep_id = "abc";
  m.num_points = 4;
  m.shard = Shard{1, 2};
  for (size_t i : {3u, 1u}) {
    RunRecord r;
    r.index = i;
    r.dir = "d" + std::to_string(i);
    r.status = RunStatus::kInterrupted;
    m.runs.push_back(r);
  }
  const Manifest back = ManifestFromText(ManifestToText(m), "manifest.json");
  ASSERT_EQ(back.runs.size(), 2u);
  EXPECT_EQ(back.runs[0].index, 1u);
  EXPECT_EQ(back.runs[1].index, 3u);
  EXPECT_EQ(back.runs[1].status, RunStatus::kInterrupted);
  EXPECT_EQ(back.shard.ToString(), "1/2");
  EXPECT_FALSE(back.runs[0].seed.has_value());
}

TEST(RunDirName, PadsIndexToTheSweepSize) {
  EXPECT_EQ(RunDirName(7, 12, "3fa2c1d9aabbccdd"), "0007-3fa2c1d9");
  EXPECT_EQ(RunDirName(7, 123456, "3fa2c1d9aabbccdd"), "000007-3fa2c1d9");
}

}  // namespace
}  // namespace shoal::batch
