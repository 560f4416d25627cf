// The `realtime:` block of a deployment file, read by the project's YAML reader: every key the
// per-arm program's clock and thread setup take, fault_lateness absent by default, and a
// misspelled key refused by name.

#include <s4c/controller/io/archive.h>
#include <s4c/hw/realtime_clock.h>
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace s4c::hw {
namespace {

using ::testing::HasSubstr;

struct Deployment {
  RealTimeConfig realtime;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("realtime", &realtime);
  }
};

Deployment Read(const std::string& text) {
  Deployment d;
  yaml::Document(YAML::Load(text), "arm.yaml").Read(&d);
  return d;
}

TEST(RealTimeConfigFile, ReadsEveryKeyAndDefaultsTheRest) {
  const Deployment d = Read("realtime: {period: 0.001, priority: 90, cpu: 1, lock_memory: false, fault_lateness: 0.0005}\n");
  EXPECT_EQ(d.realtime.period, 0.001);
  EXPECT_EQ(d.realtime.priority, 90);
  EXPECT_EQ(d.realtime.cpu, 1);
  EXPECT_FALSE(d.realtime.lock_memory);
  ASSERT_TRUE(d.realtime.fault_lateness.has_value());
  EXPECT_EQ(*d.realtime.fault_lateness, 0.0005);
  EXPECT_TRUE(d.realtime.scheduling);

  const Deployment shared = Read("realtime: {scheduling: false}\n");
  EXPECT_FALSE(shared.realtime.scheduling);
  EXPECT_EQ(shared.realtime.period, 0.002);
  EXPECT_EQ(shared.realtime.priority, 80);
  EXPECT_EQ(shared.realtime.cpu, -1);
  EXPECT_TRUE(shared.realtime.lock_memory);
  EXPECT_FALSE(shared.realtime.fault_lateness.has_value());  // lateness never faults
}

TEST(RealTimeConfigFile, RefusesAMisspelledKeyByName) {
  const std::string m = testing::ErrorMessage<ConfigError>([] { Read("realtime:\n  priorty: 90\n"); });
  EXPECT_THAT(m, HasSubstr("arm.yaml:2: realtime.priorty: unknown key"));
  EXPECT_THAT(m, HasSubstr("did you mean priority?"));
}

}  // namespace
}  // namespace s4c::hw
