// The World's contact filter (FilterUnreachableContacts): it may only drop geom pairs that no
// motion can bring together, it must keep every pair that can, and dropping them must not change
// a run.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/sim/world.h>

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <string>

namespace s4c::sim {
namespace {

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  ~Model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// Compiles MJCF text and runs mj_forward.
std::unique_ptr<Model> Load(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "model.xml", static_cast<int>(xml.size()));
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "model.xml")], xml.data(), xml.size());
  char error[1000] = "";
  auto r = std::make_unique<Model>();
  r->m = mj_loadXML("model.xml", &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  EXPECT_NE(r->m, nullptr) << error;
  if (!r->m) return r;
  r->d = mj_makeData(r->m);
  mj_forward(r->m, r->d);
  return r;
}

// A pendulum of a hinge at height `pivot` [m] about axis `axis`, its capsule reaching `length`
// below, over a floor; optionally a box post at x = `post_x`.
std::string Pendulum(double pivot, double length, const char* axis, double post_x = 0) {
  std::string xml = "<mujoco><worldbody><geom name='floor' type='plane' size='5 5 0.1'/>";
  if (post_x > 0)
    xml += "<geom name='post' type='box' size='0.05 0.05 1' pos='" + std::to_string(post_x) + " 0 1'/>";
  xml += "<body name='arm' pos='0 0 " + std::to_string(pivot) + "'><joint name='j' type='hinge' axis='" + axis +
         "'/><geom name='rod' type='capsule' size='0.02' fromto='0 0 0 " + std::to_string(length) +
         " 0 0'/></body></worldbody></mujoco>";
  return xml;
}

TEST(ContactFilter, DropsAPendulumThatCannotReachTheFloorAndTurnsContactsOff) {
  auto p = Load(Pendulum(1.0, 0.5, "0 1 0"));  // swings in x-z: lowest point 1.0 - 0.5 - 0.02
  const ContactFilter f = FilterUnreachableContacts(p->m, p->d);
  EXPECT_EQ(f.pairs_before, 1);
  EXPECT_EQ(f.pairs_after, 0);
  EXPECT_TRUE(f.contacts_off);
  EXPECT_TRUE(p->m->opt.disableflags & mjDSBL_CONTACT);
}

TEST(ContactFilter, KeepsAPendulumLongEnoughToTouch) {
  auto p = Load(Pendulum(0.5, 0.49, "0 1 0"));  // 0.5 - 0.49 - 0.02 < 0: it can touch
  const ContactFilter f = FilterUnreachableContacts(p->m, p->d);
  EXPECT_EQ(f.pairs_after, 1);
  EXPECT_FALSE(f.contacts_off);
}

TEST(ContactFilter, AHingeAboutThePlaneNormalNeverLowersAGeom) {
  // Turning about the vertical keeps the rod at 0.1 m: it cannot reach the floor, however long.
  auto p = Load(Pendulum(0.1, 3.0, "0 0 1"));
  EXPECT_TRUE(FilterUnreachableContacts(p->m, p->d).contacts_off);
}

TEST(ContactFilter, ABoxIsReachedByDistanceToItsFacesNotItsBoundingSphere) {
  // The post's bounding sphere (radius 1.0) covers the pendulum's pivot; its faces are 0.95 m
  // away, beyond the 0.5 + 0.02 m the rod reaches. A post at 0.5 m is within reach.
  {
    auto p = Load(Pendulum(1.5, 0.5, "0 1 0", 1.0));
    const ContactFilter f = FilterUnreachableContacts(p->m, p->d);
    EXPECT_EQ(f.pairs_before, 2);
    EXPECT_EQ(f.pairs_after, 0);
  }
  {
    auto p = Load(Pendulum(1.5, 0.5, "0 1 0", 0.5));
    const ContactFilter f = FilterUnreachableContacts(p->m, p->d);
    EXPECT_EQ(f.pairs_after, 1);
    EXPECT_EQ(mj_name2id(p->m, mjOBJ_GEOM, "floor"), f.unreachable.at(0));
  }
}

TEST(ContactFilter, ASlideOrMocapBodyReachesEverywhere) {
  auto slide = Load(
      "<mujoco><worldbody><geom name='floor' type='plane' size='5 5 0.1'/><body pos='0 0 9'><joint type='slide' "
      "axis='1 0 0'/><geom type='sphere' size='0.1'/></body></worldbody></mujoco>");
  EXPECT_EQ(FilterUnreachableContacts(slide->m, slide->d).pairs_after, 1);
  auto mocap = Load(
      "<mujoco><worldbody><geom name='floor' type='plane' size='5 5 0.1'/><body mocap='true' pos='0 0 9'><geom "
      "type='sphere' size='0.1'/></body><body pos='3 0 0.5'><joint type='hinge' axis='0 0 1'/><geom type='sphere' "
      "size='0.1'/></body></worldbody></mujoco>");
  // MuJoCo never tests a mocap body against the world's own geoms; the mocap sphere can reach the
  // other sphere, which turns about the vertical 0.4 m above the floor (that pair goes).
  const ContactFilter f = FilterUnreachableContacts(mocap->m, mocap->d);
  EXPECT_EQ(f.pairs_before, 2);
  EXPECT_EQ(f.pairs_after, 1);
}

// Every pair the rewritten masks let collide, as MuJoCo's filter reads them.
std::set<std::pair<int, int>> CollidingPairs(const mjModel* m) {
  std::set<std::pair<int, int>> s;
  for (int a = 0; a < m->ngeom; ++a)
    for (int b = a + 1; b < m->ngeom; ++b)
      if ((m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a]))
        if (m->body_weldid[m->geom_bodyid[a]] != m->body_weldid[m->geom_bodyid[b]]) s.insert({a, b});
  return s;
}

// Random poses over the full joint ranges of each shipped scene: every contact the scene's own
// masks produce is between a pair the filter kept, and the masks let no pair collide that the
// scene's masks did not.
class SceneFilter : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneFilter, KeepsEveryPairThatTouchesAtRandomPosesAndAddsNone) {
  World world(scenarios::LoadScene(ModelFile(GetParam())));
  const ContactFilter& f = world.contact_filter();
  ASSERT_TRUE(f.exact);
  const mjModel* filtered = world.model();
  const std::set<std::pair<int, int>> kept = CollidingPairs(filtered);
  EXPECT_EQ(static_cast<int>(kept.size()), f.pairs_after);
  EXPECT_LT(f.pairs_after, f.pairs_before);

  mjModel* scene = mj_copyModel(nullptr, filtered);
  for (int g = 0; g < scene->ngeom; ++g) {
    scene->geom_contype[g] = f.contype_before[g];
    scene->geom_conaffinity[g] = f.conaffinity_before[g];
  }
  scene->opt.disableflags &= ~mjDSBL_CONTACT;
  for (const auto& pair : kept) {
    const bool before = (scene->geom_contype[pair.first] & scene->geom_conaffinity[pair.second]) ||
                        (scene->geom_contype[pair.second] & scene->geom_conaffinity[pair.first]);
    EXPECT_TRUE(before) << mj_id2name(scene, mjOBJ_GEOM, pair.first) << " - " << mj_id2name(scene, mjOBJ_GEOM, pair.second);
  }
  mjData* d = mj_makeData(scene);
  std::mt19937 rng(7);
  int contacts = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    for (int j = 0; j < scene->njnt; ++j) {
      const double lo = scene->jnt_limited[j] ? scene->jnt_range[2 * j] : -3.14159;
      const double hi = scene->jnt_limited[j] ? scene->jnt_range[2 * j + 1] : 3.14159;
      d->qpos[scene->jnt_qposadr[j]] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    mj_kinematics(scene, d);
    mj_collision(scene, d);
    for (int c = 0; c < d->ncon; ++c) {
      ++contacts;
      const int a = std::min(d->contact[c].geom1, d->contact[c].geom2), b = std::max(d->contact[c].geom1, d->contact[c].geom2);
      EXPECT_TRUE(kept.count({a, b})) << "dropped a pair that touches: " << mj_id2name(scene, mjOBJ_GEOM, a) << " - "
                                      << mj_id2name(scene, mjOBJ_GEOM, b);
    }
  }
  EXPECT_GT(contacts, 100) << "random poses this many should touch the floor or the scene's objects";
  mj_deleteData(d);
  mj_deleteModel(scene);
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneFilter,
                         ::testing::Values("scenes/teleop.yaml", "scenes/hard_contact.yaml", "scenes/door.yaml"));

TEST(ContactFilter, AHardContactTrialIsBitForBitTheSameWithoutTheFilter) {
  // The dropped pairs produce no contact, so MuJoCo's contact list, and every number after it,
  // is unchanged. The filter is turned off through a copy of the scene file (absolute paths).
  scenarios::ExperimentConfig e = scenarios::LoadExperiment(ModelFile("../scenarios/hard_contact.yaml"));
  e.duration = 3.0;
  const scenarios::TrialLog with = scenarios::RunTrial(e, "4c-DC", 1, 0, "");
  const std::string scenes = ModelFile("scenes/");
  const std::string copy = ::testing::TempDir() + "/hard_contact_unfiltered.yaml";
  {
    std::ofstream out(copy);
    out << "mjcf: " << scenes << "hard_contact.xml\nplant: " << scenes << "teleop_plant.yaml\nfilter_contacts: false\n"
        << "arms:\n  - {name: leader, arm: " << scenes << "../wam/leader.yaml, include: leader_arm.xml}\n"
        << "  - {name: follower, arm: " << scenes << "../wam/follower.yaml, include: follower_arm.xml}\n";
  }
  EXPECT_FALSE(World(scenarios::LoadScene(copy)).contact_filter().exact);
  e.scene = copy;
  const scenarios::TrialLog without = scenarios::RunTrial(e, "4c-DC", 1, 0, "");
  ASSERT_EQ(with.log.rows(), without.log.rows());
  ASSERT_EQ(with.log.channel_count(), without.log.channel_count());
  for (std::size_t r = 0; r < with.log.rows(); ++r)
    for (int c = 0; c < with.log.channel_count(); ++c)
      for (int k = 0; k < with.log.width(c); ++k)
        ASSERT_EQ(with.log.Value(c, r, k), without.log.Value(c, r, k)) << with.log.channel(c).name << " row " << r;
}

}  // namespace
}  // namespace s4c::sim
