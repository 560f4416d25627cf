// s4c-loop-bench end to end, briefly and without SCHED_FIFO: it runs the cycles it was asked
// for, the pair does not fault, and its JSON summary and per-cycle log agree with each other.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

TEST(LoopBench, RunsTheCyclesAskedForAndWritesItsSummaryAndLog) {
  const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/s4c_loop_bench_" +
                          std::to_string(getpid());
  const std::string json = dir + ".json", log = dir + ".csv";
  const std::string command = std::string(S4C_LOOP_BENCH_BINARY) + " --duration 0.5 --no-realtime --json " + json +
                              " --log " + log + " > " + dir + ".txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scheduling"], "SCHED_OTHER");
  EXPECT_EQ(j["controller"], "4c-GC");
  EXPECT_EQ(j["controller_faulted_cycles"], 0);
  EXPECT_EQ(j["log_dropped"], 0);
  const nlohmann::json& c = j["clock"];
  EXPECT_EQ(c["cycles"], 250);
  EXPECT_EQ(c["period"], 0.002);
  EXPECT_GT(c["work"]["median"].get<double>(), 0.0);
  EXPECT_LE(c["lateness"]["median"].get<double>(), c["lateness"]["max"].get<double>());

  std::ifstream csv(log);
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 251u);
  EXPECT_EQ(lines[0], "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4,lateness,work");
  // The log's times are the clock's grid: the last row is cycle 250 (skipped cycles would
  // move it further; a loaded machine may skip a few).
  const double t_last = std::strtod(lines.back().c_str(), nullptr);
  EXPECT_NEAR(t_last, 0.5 + 0.002 * c["skipped"].get<double>(), 1e-9);
  for (const std::string& f : {json, log, dir + ".txt"}) std::remove(f.c_str());
}

}  // namespace
