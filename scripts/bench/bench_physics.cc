// Where the physics' time goes and how fast it runs, on the scenes every trial pays for:
//  - bare: mj_step on the teleop scene, the arms held by constant gravity torques (no s4c code);
//  - lockstep: the same scene through World::Step with both arms holding (JointHoldController);
//  - free motion, hard contact, door: one trial each (4c-DC, trial 0; free motion at magnitude 0,
//    hard contact with the 1 kg weight, magnitude 1, which brings the hand down on the scale: the
//    0.5 kg one does not), as the evaluation and the door study run them (no rendering, no files).
// Each case runs twice: once with MuJoCo's timers on, for the profile (mj_step's stages, per
// physics substep), once with them off, for the real-time factor (simulated s per wall s).
// Usage: bench_physics [--seconds S] [--case NAME]... [--no-filter] (default: every case, 10
// simulated s for bare and lockstep, the scenario files' own durations for the trials;
// --no-filter: every scene with `filter_contacts: false`, the physics as it was before the World
// dropped the geom pairs that cannot touch).
//
// bench_physics --accuracy: the solver settings' accuracy check. The hard-contact trial (4c-DC,
// 1 kg, trial 0) and the door run (4c-DC) with each candidate setting against a reference
// (Newton, up to 1000 iterations, tolerance 1e-15: converged to rounding), comparing what the
// scenarios measure: the kitchen scale's steady reading and its time series, the follower's
// contact torques, the door's angle and the time it takes to open. Prints one table.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/hold_run.h>
#include <s4c/sim/physics_profile.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>
#include <string>
#include <vector>

using namespace s4c;
using namespace s4c::scenarios;

namespace {

double g_seconds = 10.0;
std::string g_scene_extra;  // appended to every scene file the cases load ("filter_contacts: false")

// A copy of scene file `scene` (models/scenes/...) with absolute paths and `extra` appended.
std::string SceneCopy(const std::string& scene, const std::string& extra, const std::string& dir) {
  const std::string src = ModelPath(scene);
  const std::string scenes = src.substr(0, src.rfind('/') + 1);
  std::ifstream in(src);
  std::string text, line;
  while (std::getline(in, line)) {
    for (const char* key : {"mjcf: ", "plant: ", "    arm: "})
      if (line.rfind(key, 0) == 0) line = key + scenes + line.substr(std::strlen(key));
    text += line + "\n";
  }
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/" + scene.substr(scene.rfind('/') + 1);
  std::ofstream(out) << text << extra << "\n";
  return out;
}

std::string TempDir() {
  return (std::filesystem::temp_directory_path() / ("s4c_bench_physics_" + std::to_string(getpid()))).string();
}

std::string Scene(const std::string& scene) { return g_scene_extra.empty() ? scene : SceneCopy(scene, g_scene_extra, TempDir()); }

sim::SceneConfig Teleop() { return LoadScene(ModelPath(Scene("scenes/teleop.yaml"))); }

// Returns the simulated seconds it ran. `disable`: MuJoCo's mjDSBL_* flags to add (what the
// step costs without its contact phase, or without the drives' dry friction as well: not the
// plant, a floor for what any scene of these arms can cost).
double Bare(int disable = 0) {
  sim::World world(Teleop());
  mjModel* m = world.mutable_model();
  m->opt.disableflags |= disable;
  mjData* d = world.data();
  mj_forward(m, d);
  for (int i = 0; i < m->nv; ++i) d->qfrc_applied[i] = d->qfrc_bias[i];
  const long steps = std::lround(g_seconds / m->opt.timestep);
  for (long s = 0; s < steps; ++s) mj_step(m, d);
  // mj_step is not World::Step: count its substeps for the profile by hand.
  return d->time;
}

double Lockstep() {
  sim::World world(Teleop());
  HoldControllers controllers(world);
  const long cycles = std::lround(g_seconds / world.control_period());
  for (long c = 0; c < cycles; ++c) controllers.Cycle(nullptr);
  return world.time();
}

double Trial(const char* file, int magnitude) {
  ExperimentConfig e = LoadExperiment(ModelPath(file));
  e.scene = Scene(e.scene);
  const TrialLog log = RunTrial(e, "4c-DC", magnitude, 0, "");
  return log.log.rows() ? log.log.Value(log.log.Index("t"), log.log.rows() - 1) : 0.0;
}

double Door() {
  DoorStudyConfig c = LoadDoorStudy(ModelPath("scenarios/door.yaml"));
  c.scene = Scene(c.scene);
  const DoorLog log = RunDoorTrial(c, "4c-DC");
  return log.end_time();
}

struct Measured {
  std::vector<double> scale, tau_contact, tau_door, door_angle;
  double scale_steady = 0, time_to_open = 0, wall = 0;
};

Measured RunAccuracyCase(const std::string& solver) {
  const std::string dir = TempDir();
  Measured r;
  const auto t0 = std::chrono::steady_clock::now();
  {
    ExperimentConfig e = LoadExperiment(ModelPath("scenarios/hard_contact.yaml"));
    e.scene = SceneCopy(e.scene, "solver: " + solver, dir);
    const TrialLog log = RunTrial(e, "4c-DC", 1, 0, "");
    const TrialMetrics m = Score(e, log);
    r.scale_steady = m.scale_mean_newton;
    const int scale = log.log.Index("scale"), tau = log.log.Index("tau_e_true");
    for (std::size_t row = 0; row < log.log.rows(); ++row) {
      r.scale.push_back(log.log.Value(scale, row));
      for (int j = 0; j < 4; ++j) r.tau_contact.push_back(log.log.Value(tau + j, row));
    }
  }
  {
    DoorStudyConfig c = LoadDoorStudy(ModelPath("scenarios/door.yaml"));
    c.scene = SceneCopy(c.scene, "solver: " + solver, dir);
    const DoorLog log = RunDoorTrial(c, "4c-DC");
    const DoorMetrics m = ScoreDoor(c, log);
    r.time_to_open = m.time_to_open;
    const int angle = log.log.Index("door_angle"), tau = log.log.Index("tau_e_true");
    for (std::size_t row = 0; row < log.log.rows(); ++row) {
      r.door_angle.push_back(log.log.Value(angle, row));
      for (int j = 0; j < 4; ++j) r.tau_door.push_back(log.log.Value(tau + j, row));
    }
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::remove_all(dir);
  return r;
}

// RMS of a - b over RMS of b (the common length).
double RelativeRms(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0, n = 0;
  const std::size_t k = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < k; ++i) {
    e += (a[i] - b[i]) * (a[i] - b[i]);
    n += b[i] * b[i];
  }
  return n > 0 ? std::sqrt(e / n) : 0.0;
}

double MaxAbs(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

int Accuracy() {
  const char* reference = "{kind: newton, iterations: 1000, tolerance: 1.0e-15}";
  const std::vector<std::pair<const char*, const char*>> candidates = {
      {"reference at tolerance 1e-14 (the runs' own sensitivity)", "{kind: newton, iterations: 1000, tolerance: 1.0e-14}"},
      {"MJCF default (newton, 100, 1e-8)", "{kind: scene}"},
      {"newton, 100, 1e-6", "{kind: newton, tolerance: 1.0e-6}"},
      {"newton, 100, 1e-4", "{kind: newton, tolerance: 1.0e-4}"},
      {"newton, 2 iterations", "{kind: newton, iterations: 2}"},
      {"cg, 100, 1e-8", "{kind: cg}"},
      {"pgs, 100, 1e-8", "{kind: pgs}"},
  };
  std::printf("reference: %s\n", reference);
  const Measured ref = RunAccuracyCase(reference);
  std::printf("reference: scale %.4f N steady, door open at %.3f s, %.2f wall s\n\n", ref.scale_steady, ref.time_to_open,
              ref.wall);
  std::printf("| setting | scale steady, rel. error | scale series, rel. RMS | contact torques, rel. RMS | door: contact torques, rel. RMS | door angle, max error [rad] | time to open, error [s] | wall [s] |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, solver] : candidates) {
    const Measured m = RunAccuracyCase(solver);
    std::printf("| %s | %.2e | %.2e | %.2e | %.2e | %.2e | %+.3f | %.2f |\n", name,
                std::fabs(m.scale_steady - ref.scale_steady) / std::fabs(ref.scale_steady), RelativeRms(m.scale, ref.scale),
                RelativeRms(m.tau_contact, ref.tau_contact), RelativeRms(m.tau_door, ref.tau_door), MaxAbs(m.door_angle, ref.door_angle), m.time_to_open - ref.time_to_open,
                m.wall);
    std::fflush(stdout);
  }
  std::filesystem::remove_all(TempDir());
  return 0;
}

struct Case {
  const char* name;
  std::function<double()> run;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) {
      g_seconds = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--no-filter")) {
      g_scene_extra = "filter_contacts: false";
    } else if (!std::strcmp(argv[i], "--accuracy")) {
      return Accuracy();
    } else if (!std::strcmp(argv[i], "--case") && i + 1 < argc) {
      only.push_back(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--seconds S] [--case bare|bare_without_contacts|bare_without_contacts_and_dry_friction|lockstep|free_motion|hard_contact|door]... [--no-filter]\n"
                   "       %s --accuracy\n", argv[0], argv[0]);
      return 2;
    }
  }
  const std::vector<Case> cases = {{"bare", [] { return Bare(); }},
                                   {"bare_without_contacts", [] { return Bare(mjDSBL_CONTACT); }},
                                   {"bare_without_contacts_and_dry_friction",
                                    [] { return Bare(mjDSBL_CONTACT | mjDSBL_FRICTIONLOSS); }},
                                   {"lockstep", Lockstep},
                                   {"free_motion", [] { return Trial("scenarios/free_motion.yaml", 0); }},
                                   {"hard_contact", [] { return Trial("scenarios/hard_contact.yaml", 1); }},
                                   {"door", Door}};
  for (const Case& c : cases) {
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    sim::EnablePhysicsProfile(true);
    const double simulated = c.run();
    sim::EnablePhysicsProfile(false);
    sim::PhysicsProfile p = sim::TakePhysicsProfile();
    if (p.substeps == 0) p.substeps = p.calls[mjTIMER_STEP];  // the bare loop's mj_step calls
    const auto t0 = std::chrono::steady_clock::now();
    c.run();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("== %s: %.1f simulated s in %.3f wall s: %.1fx real time, %.2f us per substep\n%s\n", c.name, simulated,
                wall, simulated / wall, 1e6 * wall / (simulated / 0.0005), p.Table().c_str());
  }
  std::filesystem::remove_all(TempDir());
  return 0;
}
