// Inverse dynamics, three implementations on the same arms in one run: ours (RNEA on
// RobotModel), KDL's ChainIdSolver_RNE (chain from the same URDF) and MuJoCo's mj_inverse (on
// the MJCF generated from the same URDF). Arms: the 4-DOF leader and the 7-DOF follower with
// all seven joints free (KDL cannot lock joints, so this is the like-for-like comparison), plus
// ours on the follower as the controller uses it (wrist locked, 4 DOF).

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/sim/mjcf_from_urdf.h>
#include "tests/support/kdl_chain.h"
#include "tests/support/mujoco_strings.h"

#include <benchmark/benchmark.h>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <mujoco/mujoco.h>
#include <urdf_model/model.h>

#include <cstring>
#include <random>

namespace {

using s4c::ChainSpec;
using s4c::JointVector;
using s4c::RobotModel;

struct Arm {
  std::shared_ptr<urdf::ModelInterface> urdf;
  ChainSpec spec;
  std::string kdl_tip;
};

Arm Leader() {
  const auto file = s4c::LoadArmFile(s4c::scenarios::ModelPath("wam/leader.yaml"));
  // KDL's chain must end at the outer link of link 4 to carry its mass (the tool plate, beside
  // it, is massless).
  return {s4c::ParseUrdfFile(file.urdf_path), file.chain, "wam_link4_outer"};
}

Arm Follower7() {
  const auto file = s4c::LoadArmFile(s4c::scenarios::ModelPath("wam/follower.yaml"));
  return {s4c::ParseUrdfFile(file.urdf_path), {"wam_base", "wam_tool", {}, {}, {0, 0, -9.81}}, "wam_tool"};
}

Arm Follower4() {
  const auto file = s4c::LoadArmFile(s4c::scenarios::ModelPath("wam/follower.yaml"));
  return {s4c::ParseUrdfFile(file.urdf_path), file.chain, "wam_tool"};
}

// A set of random states, cycled through so no call sees the same input twice in a row.
struct States {
  explicit States(int n) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (auto& v : {&q, &dq, &ddq})
      for (int s = 0; s < kCount; ++s) {
        (*v)[s].resize(n);
        for (int i = 0; i < n; ++i) (*v)[s](i) = u(rng);
      }
  }
  static constexpr int kCount = 64;
  JointVector q[kCount], dq[kCount], ddq[kCount];
};

void Ours(benchmark::State& state, Arm (*make)()) {
  const Arm arm = make();
  const RobotModel model = RobotModel::FromUrdf(*arm.urdf, arm.spec, "bench");
  s4c::DynamicsWorkspace ws(model);
  States s(model.dof());
  JointVector tau;
  int i = 0;
  for (auto _ : state) {
    s4c::InverseDynamics(model, ws, s.q[i], s.dq[i], s.ddq[i], &tau);
    benchmark::DoNotOptimize(tau.data());
    i = (i + 1) % States::kCount;
  }
  state.counters["dof"] = model.dof();
}

void Kdl(benchmark::State& state, Arm (*make)()) {
  const Arm arm = make();
  const KDL::Chain chain = s4c::testing::KdlChainFromUrdf(*arm.urdf, arm.spec.base_link, arm.kdl_tip);
  const unsigned n = chain.getNrOfJoints();
  KDL::ChainIdSolver_RNE solver(chain, KDL::Vector(0, 0, -9.81));
  States s(static_cast<int>(n));
  std::vector<KDL::JntArray> q(States::kCount, KDL::JntArray(n)), dq = q, ddq = q;
  for (int k = 0; k < States::kCount; ++k)
    for (unsigned j = 0; j < n; ++j) {
      q[k](j) = s.q[k](j);
      dq[k](j) = s.dq[k](j);
      ddq[k](j) = s.ddq[k](j);
    }
  KDL::JntArray tau(n);
  KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  int i = 0;
  for (auto _ : state) {
    solver.CartToJnt(q[i], dq[i], ddq[i], f, tau);
    benchmark::DoNotOptimize(tau.data.data());
    i = (i + 1) % States::kCount;
  }
  state.counters["dof"] = n;
}

void MujocoInverse(benchmark::State& state, Arm (*make)()) {
  const Arm arm = make();
  const RobotModel model = RobotModel::FromUrdf(*arm.urdf, arm.spec, "bench");
  const std::string xml = s4c::sim::ArmMjcfFromUrdf(*arm.urdf, model, s4c::ArmPlant::Ideal(model.dof()), "").xml;
  const std::string scene =
      "<mujoco><compiler angle=\"radian\" inertiafromgeom=\"false\"/><option><flag contact=\"disable\"/></option>"
      "<worldbody><include file=\"arm.xml\"/></worldbody></mujoco>";
  std::string error;
  mjModel* m = s4c::testing::LoadMjcfStrings({{"scene.xml", scene}, {"arm.xml", xml}}, "scene.xml", &error);
  if (!m) {
    state.SkipWithError(error.c_str());
    return;
  }
  mjData* d = mj_makeData(m);
  States s(m->nv);
  int i = 0;
  for (auto _ : state) {
    for (int j = 0; j < m->nv; ++j) {
      d->qpos[j] = s.q[i](j);
      d->qvel[j] = s.dq[i](j);
      d->qacc[j] = s.ddq[i](j);
    }
    mj_inverse(m, d);
    benchmark::DoNotOptimize(d->qfrc_inverse);
    i = (i + 1) % States::kCount;
  }
  state.counters["dof"] = m->nv;
  mj_deleteData(d);
  mj_deleteModel(m);
}

BENCHMARK_CAPTURE(Ours, leader4, Leader);
BENCHMARK_CAPTURE(Kdl, leader4, Leader);
BENCHMARK_CAPTURE(MujocoInverse, leader4, Leader);
BENCHMARK_CAPTURE(Ours, follower7, Follower7);
BENCHMARK_CAPTURE(Kdl, follower7, Follower7);
BENCHMARK_CAPTURE(MujocoInverse, follower7, Follower7);
BENCHMARK_CAPTURE(Ours, follower4_locked_wrist, Follower4);

}  // namespace

BENCHMARK_MAIN();
