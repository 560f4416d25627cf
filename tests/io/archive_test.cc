// The YAML archive on its own: what it reads, the merge rule of layered documents, and every
// refusal (unknown, duplicate and missing keys, wrong types and sizes, enum names), each naming
// the file, the line and the key path. The structs are the controller's own.

#include <s4c/controller/io/archive.h>
#include <s4c/controller/teleop/arm_side.h>
#include <s4c/controller/teleop/link.h>
#include <s4c/controller/teleop/supervisor.h>
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace s4c::yaml {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

Document Doc(const std::string& text, const std::string& file = "a.yaml") { return Document(YAML::Load(text), file); }

// Two files, `base` below `top` (as `base:` makes them).
struct Layered {
  std::vector<Layer> layers;
  Origins origins;
  template <class T>
  void Read(T* value) {
    Reader r(layers, &origins, "", layers.back().file);
    value->Serialize(&r);
    r.Finish();
  }
};
Layered TwoFiles(const std::string& base, const std::string& top) {
  return {{Layer{YAML::Load(base), "base.yaml", "", {}}, Layer{YAML::Load(top), "top.yaml", "", {}}}, {}};
}

template <class T>
std::string ReadError(const std::string& text, T value = T{}) {
  return testing::ErrorMessage<ConfigError>([&] { Doc(text).Read(&value); });
}

// A struct with one field of each kind the reader knows.
struct Everything {
  double x = 1.5;
  int n = 2;
  unsigned u = 3;
  bool flag = false;
  std::string name = "default";
  FeedForwardAt at = FeedForwardAt::kOtherArm;
  JointVector q;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  std::vector<std::string> names;
  std::vector<JointVector> rows;
  std::map<std::string, double> table;
  std::optional<LinkConfig> link;
  std::vector<LinkConfig> links;
  template <class A>
  void Serialize(A* a) {
    a->Visit("x", &x);
    a->Visit("n", &n);
    a->Visit("u", &u);
    a->Visit("flag", &flag);
    a->Visit("name", &name);
    a->Visit("at", &at);
    a->Visit("q", &q);
    a->Visit("p", &p);
    a->Visit("names", &names);
    a->Visit("rows", &rows);
    a->Visit("table", &table);
    a->Visit("link", &link);
    a->Visit("links", &links);
  }
};

TEST(Archive, ReadsEveryKindOfFieldAndKeepsDefaultsForTheRest) {
  Everything e;
  Doc("x: 2.5\nn: -4\nu: 7\nflag: true\nname: hello\nat: own\nq: [1, 2, 3]\np: [0.1, 0.2, 0.3]\n"
      "names: [a, b]\nrows: [[1], [2, 3]]\ntable: {j5: 0.5}\nlink: {loss: 0.25}\nlinks: [{delay_cycles: 2}, {}]\n")
      .Read(&e);
  EXPECT_EQ(e.x, 2.5);
  EXPECT_EQ(e.n, -4);
  EXPECT_EQ(e.u, 7u);
  EXPECT_TRUE(e.flag);
  EXPECT_EQ(e.name, "hello");
  EXPECT_EQ(e.at, FeedForwardAt::kOwnArm);
  ASSERT_EQ(e.q.size(), 3);
  EXPECT_EQ(e.q(2), 3.0);
  EXPECT_EQ(e.p(1), 0.2);
  EXPECT_EQ(e.names, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(e.rows.size(), 2u);
  EXPECT_EQ(e.rows[1](1), 3.0);
  EXPECT_EQ(e.table.at("j5"), 0.5);
  ASSERT_TRUE(e.link.has_value());
  EXPECT_EQ(e.link->loss, 0.25);
  EXPECT_EQ(e.link->delay_cycles, 0);  // the struct's default
  ASSERT_EQ(e.links.size(), 2u);
  EXPECT_EQ(e.links[0].delay_cycles, 2);
  Everything d;
  Doc("{}").Read(&d);
  EXPECT_EQ(d.x, 1.5);
  EXPECT_EQ(d.name, "default");
  EXPECT_FALSE(d.link.has_value());
}

TEST(Archive, UnknownKeysNameFileLineThePathAndTheAllowedKeys) {
  const std::string m = ReadError<LinkConfig>("loss: 0.1\ndelay_cylces: 3\n");
  EXPECT_THAT(m, HasSubstr("a.yaml:2: delay_cylces: unknown key; allowed: delay_cycles, jitter_cycles, loss, seed"));
  EXPECT_THAT(m, HasSubstr("did you mean delay_cycles?"));
  // Far from every key: no guess.
  EXPECT_THAT(ReadError<LinkConfig>("bandwidth: 3\n"), Not(HasSubstr("did you mean")));
  // Nested: the key path.
  EXPECT_THAT(ReadError<ArmSideConfig>("estimator:\n  acceleration: {low_pas: 40}\n"),
              HasSubstr("a.yaml:2: estimator.acceleration.low_pas: unknown key; allowed: derivative_bandwidth, low_pass"));
}

TEST(Archive, DuplicateKeysAreRefused) {
  EXPECT_THAT(ReadError<LinkConfig>("loss: 0.1\nseed: 2\nloss: 0.2\n"),
              HasSubstr("a.yaml:3: loss: duplicate key (first on line 1)"));
  EXPECT_THAT(ReadError<ArmSideConfig>("gains: {kp: [1, 2], kp: [3, 4]}\n"), HasSubstr("gains.kp: duplicate key"));
}

TEST(Archive, WrongTypesSayWhatWasExpectedAndWhatWasFound) {
  EXPECT_THAT(ReadError<Everything>("x: fast\n"), HasSubstr("a.yaml:1: x: expected a number, found 'fast'"));
  EXPECT_THAT(ReadError<Everything>("x: [1]\n"), HasSubstr("x: expected a number, found a list"));
  EXPECT_THAT(ReadError<Everything>("x: .nan\n"), HasSubstr("x: expected a finite number, found '.nan'"));
  EXPECT_THAT(ReadError<Everything>("n: 2.5\n"), HasSubstr("n: expected a whole number, found '2.5'"));
  EXPECT_THAT(ReadError<Everything>("u: -1\n"), HasSubstr("u: expected a whole number >= 0, found '-1'"));
  EXPECT_THAT(ReadError<Everything>("flag: maybe\n"), HasSubstr("flag: expected true or false, found 'maybe'"));
  EXPECT_THAT(ReadError<Everything>("name: {a: 1}\n"), HasSubstr("name: expected a string, found a mapping"));
  EXPECT_THAT(ReadError<Everything>("at: ohter\n"), HasSubstr("at: expected one of other, own; found 'ohter'"));
  EXPECT_THAT(ReadError<Everything>("q: 3\n"), HasSubstr("q: expected a list of numbers, found '3'"));
  EXPECT_THAT(ReadError<Everything>("q: [1, x]\n"), HasSubstr("q[1]: expected a number, found 'x'"));
  EXPECT_THAT(ReadError<Everything>("q: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13]\n"),
              HasSubstr("q: expected at most 12 values, found 13"));
  EXPECT_THAT(ReadError<Everything>("p: [1, 2]\n"), HasSubstr("p: expected 3 values, found 2"));
  EXPECT_THAT(ReadError<Everything>("rows: [[1], 2]\n"), HasSubstr("rows[1]: expected a list of numbers, found '2'"));
  EXPECT_THAT(ReadError<Everything>("table: [1]\n"), HasSubstr("table: expected a mapping of name: number, found a list"));
  EXPECT_THAT(ReadError<Everything>("link: 3\n"), HasSubstr("link: expected a mapping, found '3'"));
  EXPECT_THAT(ReadError<Everything>("links:\n  - {}\n  - {los: 1}\n"), HasSubstr("a.yaml:3: links[1].los: unknown key"));
}

struct Needs {
  double a = 0, b = 0;
  template <class A>
  void Serialize(A* ar) {
    ar->Visit("a", &a, kRequired);
    ar->Visit("b", &b);
  }
};

TEST(Archive, RequiredKeysAreRefusedAsMissingAfterUnknownOnes) {
  EXPECT_THAT(ReadError<Needs>("b: 1\n"), HasSubstr("a.yaml:1: a: missing"));
  // A misspelling of a required key is reported as the misspelling, with the key it misses.
  EXPECT_THAT(ReadError<Needs>("b: 1\nA: 2\n"), HasSubstr("A: unknown key; allowed: a, b; did you mean a?"));
}

TEST(Archive, LayersMergeMappingsKeyByKeyAndReplaceListsAndScalars) {
  Layered doc = TwoFiles("force_gain: 0.5\ngains: {kp: [1, 2], kd: [3, 4]}\nestimator: {kind: momentum_observer, observer_gain: 20}\n",
                         "gains: {kd: [5, 6, 7]}\nestimator: {observer_gain: 30}\n");
  ArmSideConfig c;
  doc.Read(&c);
  EXPECT_EQ(c.force_gain, 0.5);                                  // from the base
  ASSERT_EQ(c.gains.kp.size(), 2);                               // the base's kp stays ...
  ASSERT_EQ(c.gains.kd.size(), 3);                               // ... the top's kd replaces the base's
  EXPECT_EQ(c.gains.kd(2), 7.0);
  EXPECT_EQ(c.estimator.kind, EstimatorKind::kMomentumObserver);  // one key of a block overridden
  EXPECT_EQ(c.estimator.observer_gain, 30.0);
  // Each field's origin is the file that set it.
  EXPECT_EQ(doc.origins.at(&c.force_gain).file, "base.yaml");
  EXPECT_EQ(doc.origins.at(&c.gains.kd).file, "top.yaml");
  EXPECT_EQ(doc.origins.at(&c.gains.kd).path, "gains.kd");
  EXPECT_EQ(doc.origins.at(&c.gains.kp).file, "base.yaml");
  EXPECT_EQ(doc.origins.at(&c.estimator.observer_gain).line, 2);
  // An unknown key in either file names that file.
  Layered bad = TwoFiles("gains: {kpp: [1]}\n", "force_gain: 0.1\n");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { bad.Read(&c); }), HasSubstr("base.yaml:1: gains.kpp: unknown key"));
}

struct Sides {
  ArmSideConfig leader, follower;
  template <class A>
  void Serialize(A* a) {
    a->VisitShared("controller", {"leader", "follower"}, {&leader, &follower});
  }
};

TEST(Archive, SharedBlocksGoToEverySideWithPerSideOverrides) {
  Layered doc = TwoFiles("controller:\n  force_gain: 0.5\n  leader: {force_gain: 0.4}\n  gains: {kp: [1, 2]}\n",
                         "controller:\n  force_gain: 0.3\n  follower:\n    gains: {kp: [9, 9]}\n");
  Sides s;
  doc.Read(&s);
  // The shared keys of every file first, then each side's overrides of every file.
  EXPECT_EQ(s.leader.force_gain, 0.4);
  EXPECT_EQ(s.follower.force_gain, 0.3);
  EXPECT_EQ(s.leader.gains.kp(0), 1.0);
  EXPECT_EQ(s.follower.gains.kp(0), 9.0);
  EXPECT_EQ(doc.origins.at(&s.leader.force_gain).path, "controller.leader.force_gain");
  EXPECT_EQ(doc.origins.at(&s.leader.force_gain).file, "base.yaml");
  EXPECT_EQ(doc.origins.at(&s.follower.force_gain).path, "controller.force_gain");
  EXPECT_EQ(doc.origins.at(&s.follower.force_gain).file, "top.yaml");
  EXPECT_EQ(doc.origins.at(&s.follower.assist_gain).path, "controller.assist_gain");  // not stated: where it would be
  EXPECT_EQ(doc.origins.at(&s.follower.assist_gain).line, 0);
  Sides t;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { Doc("controller: {leader: {leader: {}}}\n").Read(&t); }),
              HasSubstr("controller.leader.leader: unknown key"));
}

TEST(Archive, ValidateNamesWhereTheBadValueWasWritten) {
  Document doc = Doc("controller:\n  force_gain: 0.5\n  follower:\n    gains: {kd: [1, -2, 3, 4]}\n", "s.yaml");
  Sides s;
  doc.Read(&s);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { doc.Validate([&] { s.follower.Validate(4); }); }),
              HasSubstr("s.yaml:4: controller.follower.gains.kd[1]: expected a value >= 0 at J2, found -2"));
  s.leader.assist_gain = 2;  // set by code, not in the file: the key path, no line
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { doc.Validate([&] { s.leader.Validate(4); }); }),
              HasSubstr("s.yaml: controller.assist_gain: expected K in 0..1, found 2"));
  s.leader.assist_gain = 0.5;
  s.leader.force_gain = 1.5;  // set by code over the file's value: where the file set it
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { doc.Validate([&] { s.leader.Validate(4); }); }),
              HasSubstr("s.yaml:2: controller.force_gain: expected Cf in 0..1, found 1.5"));
  // Without a document the struct's own message names the field.
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { s.leader.Validate(4); }), HasSubstr("controller: force_gain"));
}

TEST(Archive, KeyListerListsEveryDeclaredKey) {
  const std::vector<std::string> keys = DeclaredKeys(Sides{});
  for (const char* k : {"controller", "controller.force_gain", "controller.gains.kp", "controller.estimator.acceleration.low_pass",
                        "controller.leader", "controller.leader.link_policy.timeout", "controller.follower.estimator.kind"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  const std::vector<std::string> e = DeclaredKeys(Everything{});
  EXPECT_NE(std::find(e.begin(), e.end(), "link.seed"), e.end());
  EXPECT_NE(std::find(e.begin(), e.end(), "links[0].loss"), e.end());
  const std::vector<std::string> s = DeclaredKeys(SupervisorConfig{});
  EXPECT_EQ(s, (std::vector<std::string>{"torque_limit", "lower", "upper", "velocity_limit", "position_margin"}));
}

TEST(Archive, NearMissFindsTyposOnly) {
  EXPECT_EQ(NearMiss("force_gian", {"force_gain", "assist_gain"}), "force_gain");
  EXPECT_EQ(NearMiss("evalute", {"evaluate", "identify"}), "evaluate");
  EXPECT_EQ(NearMiss("xyz", {"evaluate", "identify"}), "");
}

}  // namespace
}  // namespace s4c::yaml
