// The soak run: long randomized free-motion and door runs, checked and summarized as they go.

#include <s4c/scenarios/soak.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/hand_plan.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/scenario_fields.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace s4c::scenarios {

namespace {

namespace fs = std::filesystem;

// The operator's torque noise: white Gaussian noise through two first-order low-passes of this
// time constant (corner 0.53 Hz, the band of the transparency trials' 0.5-0.7 Hz sinusoids).
constexpr double kNoiseTimeConstant = 0.3;  // [s]
// Zero-mean torques do not keep a joint without gravity in place: J1 of the transparency trials
// ratchets by a few mrad/s (docs/stability.md), and noise makes a random walk of it. The
// operator keeps the hand in a working region instead, with a spring to the start pose that
// gives the joint's whole amplitude at this distance (a few N m/rad, far softer than the hand's
// own grip stiffness seen at the joints).
constexpr double kWorkspaceRadius = 0.5;  // [rad]

// Hand ranges of a randomized door episode, inside what docs/door.md cites for each: endpoint
// stiffness a few hundred to about 1000 N/m (Burdet et al. 2001; 300 relaxed, Mussa-Ivaldi et
// al. 1985); damping the upper half of the 5-50 N s/m of Tsuji et al. 1995 (the door sweep
// finds the four-channel controllers at Cf = 0.5 unstable with the lightest damping, a known
// boundary a soak is not for); hand and forearm mass 0.45-1.65 kg (Dempster via Winter).
constexpr double kStiffness[2] = {300.0, 1000.0};  // [N/m]
constexpr double kDamping[2] = {27.5, 50.0};       // [N s/m]
constexpr double kMass[2] = {0.45, 1.65};          // [kg]

// Accumulates the two-port's energy and the run's extremes after each cycle; real-time safe.
struct EnergyMeter {
  double energy = 0, min_energy = 0, max_error = 0;
  void Add(double dt, const JointVector& tau_h, const JointVector& dq_l, const JointVector& tau_e,
           const JointVector& dq_f, const JointVector& q_l, const JointVector& q_f) noexcept {
    energy += dt * (tau_h.dot(dq_l) - tau_e.dot(dq_f));
    min_energy = std::min(min_energy, energy);
    max_error = std::max(max_error, (q_l - q_f).cwiseAbs().maxCoeff());
  }
};

// Free motion: the noise torque on the leader before each cycle, the meter after it.
class FreeMotionHooks final : public LoopHooks {
 public:
  FreeMotionHooks(const ExperimentConfig& config, sim::World& world, std::uint64_t seed)
      : world_(world), leader_(world.arm("leader")), follower_(world.arm("follower")), rng_(seed) {
    const int n = leader_.dof();
    amplitude_ = config.amplitudes.front().head(n);
    start_ = config.start.head(n);
    x_.setZero(n);
    y_.setZero(n);
    tau_.setZero(n);
    zero_.setZero(n);
    a_ = std::exp(-world.control_period() / kNoiseTimeConstant);
  }
  void BeforeCycle(const RunLoop&) override {
    const double b = std::sqrt(1 - a_ * a_);
    q_ = leader_.TrueQ();
    for (int j = 0; j < tau_.size(); ++j) {
      x_(j) = a_ * x_(j) + b * normal_(rng_);  // unit variance
      y_(j) = a_ * y_(j) + (1 - a_) * x_(j);   // variance 1/2
      // RMS half the amplitude row, never beyond it.
      const double A = amplitude_(j);
      const double keep = -A / kWorkspaceRadius * (q_(j) - start_(j));
      tau_(j) = std::clamp(0.5 * A * std::sqrt(2.0) * y_(j) + keep, -A, A);
      max_tau_ = std::max(max_tau_, std::abs(tau_(j)));
    }
    leader_.SetExternalJointTorque(tau_);
  }
  void AfterCycle(const RunLoop&) override {
    meter.Add(world_.control_period(), tau_, leader_.TrueDq(), zero_, follower_.TrueDq(), leader_.TrueQ(),
              follower_.TrueQ());
  }
  EnergyMeter meter;
  double max_tau() const { return max_tau_; }

 private:
  sim::World& world_;
  sim::SimArm& leader_;
  sim::SimArm& follower_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  JointVector amplitude_, start_, q_, x_, y_, tau_, zero_;
  double a_ = 0, max_tau_ = 0;
};

// Door: the operator's hand along the plan and the latch before each cycle, the meter after.
class DoorSoakHooks final : public LoopHooks {
 public:
  DoorSoakHooks(sim::World& world, sim::Door& door, const HandPlan& plan, sim::OperatorHand& hand)
      : world_(world), door_(door), plan_(plan), hand_(hand), leader_(world.arm("leader")), follower_(world.arm("follower")) {
    // The scoring's body parts (door_trial.cc): link 3 the upper arm, link 4 the forearm.
    for (const auto& b : follower_.body_names()) {
      upper_.push_back(b.find("link3") != std::string::npos);
      fore_.push_back(b.find("link4") != std::string::npos);
    }
  }
  void BeforeCycle(const RunLoop&) override {
    plan_.At(world_.time(), &target_, &phase_);
    hand_.Apply(target_);
    door_.Update();
  }
  void AfterCycle(const RunLoop&) override {
    tau_e_ = -follower_.TrueContactTorque();
    meter.Add(world_.control_period(), hand_.joint_torque(), leader_.TrueDq(), tau_e_, follower_.TrueDq(),
              leader_.TrueQ(), follower_.TrueQ());
    upper_force = fore_force = 0;
    const auto& f = follower_.BodyContactForce();
    for (std::size_t b = 0; b < f.size(); ++b) {
      if (upper_[b]) upper_force += f[b];
      if (fore_[b]) fore_force += f[b];
    }
  }
  EnergyMeter meter;
  double upper_force = 0, fore_force = 0;  ///< normal contact force on link 3 / link 4 [N], last cycle

 private:
  sim::World& world_;
  sim::Door& door_;
  const HandPlan& plan_;
  sim::OperatorHand& hand_;
  sim::SimArm& leader_;
  sim::SimArm& follower_;
  sim::HandTarget target_;
  int phase_ = 0;
  JointVector tau_e_;
  std::vector<bool> upper_, fore_;
};

// Steps the loop `cycles` times or until a fault; `tick(c)` after the c-th cycle of this call
// whenever the run's cycle count `clock` reaches a multiple of `every` (progress and memory
// samples keep their pace across episodes). Returns the cycles run.
std::size_t RunCycles(Bilateral& system, LoopHooks* hooks, std::size_t cycles, std::size_t every, std::size_t* clock,
                      const std::function<void(std::size_t)>& tick) {
  std::size_t c = 0;
  while (c < cycles) {
    system.Cycle(hooks);
    ++c;
    if (++*clock % every == 0) tick(c);
    if (system.loop().faulted_cycles() > 0) break;
  }
  return c;
}

void Absorb(SoakRun* run, const EnergyMeter& m) {
  run->min_energy = std::min(run->min_energy, m.min_energy);
  run->final_energy = m.energy;
  run->max_position_error = std::max(run->max_position_error, m.max_error);
}

// `fault`: the episode, its start and (a door episode's) hand, filled in with the description.
void NoteFault(SoakRun* run, const Bilateral& system, SoakFault fault) {
  if (system.loop().faulted_cycles() == 0) return;
  fault.episode = run->episodes;
  fault.description = system.loop().DescribeFirstFault();
  NoteSoakFault(run, fault);
}

std::string HandText(const SoakFault& f) {
  if (!std::isfinite(f.hand_stiffness)) return "";
  return "; hand K " + Num(f.hand_stiffness, 4) + " N/m, D " + Num(f.hand_damping, 3) + " N s/m, m " +
         Num(f.hand_mass, 3) + " kg";
}

double Megabytes(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

}  // namespace

void NoteSoakFault(SoakRun* run, const SoakFault& fault) {
  ++run->faulted_episodes;
  if (run->first_fault.empty())
    run->first_fault = "episode " + std::to_string(fault.episode) + " (started at " + Num(fault.start, 4) +
                       " s of the run" + HandText(fault) + "): " + fault.description;
  if (run->faults.size() < kSoakListedFaults) run->faults.push_back(fault);
  else ++run->unlisted_faults;
}

void SoakOptions::Validate() const {
  auto positive = [](double v, const char* flag) {
    if (!std::isfinite(v) || v <= 0)
      throw ConfigError(std::string(flag) + ": expected a positive finite number of seconds, found " + Num(v));
  };
  positive(duration, "--duration");
  positive(report_every, "--report-every");
  if (!std::isfinite(door_hold) || door_hold < 0)
    throw ConfigError("--door-hold: expected seconds >= 0 and finite, found " + Num(door_hold));
  if (!std::isfinite(energy_bound) || energy_bound <= 0)
    throw ConfigError("--energy-bound: expected a positive finite energy [J], found " + Num(energy_bound));
  if (controllers.empty()) throw ConfigError("--controllers: expected at least one controller, found none");
  if (parts.empty()) throw ConfigError("--parts: expected free_motion, door or both, found none");
  for (const auto& p : parts)
    if (p != "free_motion" && p != "door")
      throw ConfigError("--parts: expected free_motion or door, found '" + p + "'");
}

bool SoakResult::passed() const {
  return std::all_of(runs.begin(), runs.end(), [&](const SoakRun& r) { return r.passed(options.energy_bound); });
}

SoakResult RunSoak(const SoakOptions& o, const std::function<void(double, const std::string&)>& progress) {
  o.Validate();
  const auto wall0 = std::chrono::steady_clock::now();
  SoakResult result;
  result.options = o;
  const bool free_part = std::find(o.parts.begin(), o.parts.end(), "free_motion") != o.parts.end();
  const bool door_part = std::find(o.parts.begin(), o.parts.end(), "door") != o.parts.end();
  ExperimentConfig free_config;
  DoorStudyConfig door_config;
  if (free_part) free_config = LoadExperiment(ModelPath(o.free_scenario));
  if (door_part) door_config = LoadDoorStudy(ModelPath(o.door_scenario));
  const double total = o.duration * static_cast<double>(o.controllers.size() * o.parts.size());
  double done = 0;  // simulated seconds of the whole soak
  std::mt19937_64 draw(o.seed);

  for (const std::string& part : o.parts) {
    for (const std::string& controller : o.controllers) {
      SoakRun run;
      run.part = part;
      run.controller = controller;
      const std::string label = part + "/" + controller;
      double t = 0;  // simulated seconds of this run
      std::size_t clock = 0;  // cycles of this run
      std::uint64_t episode_seed = o.seed * 1000003u + static_cast<std::uint64_t>(result.runs.size()) * 1009u;
      while (t < o.duration - 1e-9) {
        ++run.episodes;
        ++episode_seed;
        auto tick_at = [&](double period, double t_start) {
          return [&, period, t_start](std::size_t c) {
            const double now = t_start + static_cast<double>(c) * period;
            result.rss_mb.emplace_back(done + now, Megabytes(ResidentBytes()));
            if (progress) progress((done + now) / total, label + " " + Num(now, 4) + " s");
          };
        };
        if (part == "free_motion") {
          sim::SceneConfig scene = LoadScene(ModelPath(free_config.scene));
          scene.seed = episode_seed;
          for (auto& arm : scene.arms) arm.q_initial = free_config.start;
          sim::World world(scene);
          Bilateral system(world, MakeBilateralConfig(free_config, controller));
          FreeMotionHooks hooks(free_config, world, episode_seed);
          const double T = world.control_period();
          const auto cycles = static_cast<std::size_t>(std::lround((o.duration - t) / T));
          const auto every = static_cast<std::size_t>(std::max(1L, std::lround(o.report_every / T)));
          const std::size_t ran = RunCycles(system, &hooks, cycles, every, &clock, tick_at(T, t));
          Absorb(&run, hooks.meter);
          run.max_operator_torque = std::max(run.max_operator_torque, hooks.max_tau());
          run.mujoco_warnings += world.warning_count();
          const double nan = std::numeric_limits<double>::quiet_NaN();
          NoteFault(&run, system, {0, t, nan, nan, nan, ""});
          t += static_cast<double>(ran) * T;
          if (ran == 0) break;
        } else {
          DoorStudyConfig c = door_config;
          double hold = o.door_hold;
          if (o.randomize_hand) {
            std::uniform_real_distribution<double> u(0.0, 1.0);
            auto in = [&](const double (&r)[2]) { return r[0] + (r[1] - r[0]) * u(draw); };
            c.hand.stiffness = in(kStiffness);
            c.hand.damping = in(kDamping);
            c.hand.mass = in(kMass);
            hold = o.door_hold * u(draw);
          }
          const double episode = std::min(c.duration + hold, o.duration - t);
          // With the file's hand, the first episode is the door study's own run (`s4c door`).
          sim::World world(DoorScene(c, o.randomize_hand || run.episodes > 1 ? episode_seed : c.settings.seed));
          sim::Door door(world, c.door);
          Bilateral system(world, MakeBilateralConfig(c.settings, controller));
          const HandPlan plan = MakeHandPlan(c, world, MapPlanToLeader(c, world));
          sim::OperatorHand hand(world, "leader", c.hand.hand_link, c.hand);
          DoorSoakHooks hooks(world, door, plan, hand);
          const double T = world.control_period();
          const auto every = static_cast<std::size_t>(std::max(1L, std::lround(o.report_every / T)));
          // The plan, then the hold, so the angle at the plan's end is read between them.
          const auto plan_cycles = static_cast<std::size_t>(std::lround(std::min(c.duration, episode) / T));
          const auto all_cycles = static_cast<std::size_t>(std::lround(episode / T));
          const double t0 = t;
          auto door_tick = [&](double t_start) {
            auto base = tick_at(T, t_start);
            return [&, base, t_start](std::size_t k) {
              base(k);
              run.door_trace.push_back({t_start - t0 + static_cast<double>(k) * T, door.angle(), hooks.upper_force,
                                        hooks.fore_force});
            };
          };
          std::size_t ran = RunCycles(system, &hooks, plan_cycles, every, &clock, door_tick(t));
          const double plan_angle = door.angle();
          // The hold, cycle by cycle, watching the upper arm.
          const auto hold_tick = door_tick(t);
          while (system.loop().faulted_cycles() == 0 && ran < all_cycles) {
            system.Cycle(&hooks);
            ++ran;
            if (run.upper_arm_touch_after_plan < 0 && hooks.upper_force > c.contact_threshold)
              run.upper_arm_touch_after_plan = static_cast<double>(ran) * T;
            if (++clock % every == 0) hold_tick(ran);
          }
          run.door_angles.emplace_back(plan_angle, door.angle());
          Absorb(&run, hooks.meter);
          run.mujoco_warnings += world.warning_count();
          NoteFault(&run, system, {0, t0, c.hand.stiffness, c.hand.damping, c.hand.mass, ""});
          t += static_cast<double>(ran) * T;
          // A fault ends an episode early; the next starts a new door.
          if (ran == 0) break;
        }
      }
      run.simulated_seconds = t;
      done += o.duration;
      result.runs.push_back(std::move(run));
    }
  }
  result.peak_rss_mb = Megabytes(PeakResidentBytes());
  result.rss_mb.emplace_back(done, Megabytes(ResidentBytes()));
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

nlohmann::json SoakJson(const SoakResult& r) {
  const SoakOptions& o = r.options;
  nlohmann::json j;
  j["options"] = {{"duration", o.duration}, {"controllers", o.controllers}, {"parts", o.parts},
                  {"seed", o.seed}, {"free_scenario", o.free_scenario}, {"door_scenario", o.door_scenario},
                  {"door_hold", o.door_hold}, {"randomize_hand", o.randomize_hand},
                  {"energy_bound", o.energy_bound}, {"report_every", o.report_every}};
  nlohmann::json runs = nlohmann::json::array();
  for (const SoakRun& s : r.runs) {
    nlohmann::json angles = nlohmann::json::array();
    for (const auto& [a, b] : s.door_angles) angles.push_back({a, b});
    nlohmann::json faults = nlohmann::json::array();
    for (const SoakFault& f : s.faults) {
      nlohmann::json jf = {{"episode", f.episode}, {"start_s", f.start}, {"description", f.description}};
      // Free motion has no hand: null rather than NaN, which JSON cannot hold.
      if (std::isfinite(f.hand_stiffness))
        jf["hand"] = {{"stiffness", f.hand_stiffness}, {"damping", f.hand_damping}, {"mass", f.hand_mass}};
      else
        jf["hand"] = nullptr;
      faults.push_back(jf);
    }
    runs.push_back({{"part", s.part}, {"controller", s.controller}, {"simulated_seconds", s.simulated_seconds},
                    {"episodes", s.episodes}, {"faulted_episodes", s.faulted_episodes}, {"first_fault", s.first_fault},
                    {"faults", faults}, {"unlisted_faults", s.unlisted_faults},
                    {"min_energy", s.min_energy}, {"final_energy", s.final_energy},
                    {"mujoco_warnings", s.mujoco_warnings}, {"max_position_error", s.max_position_error},
                    {"max_operator_torque", s.max_operator_torque}, {"door_angles", angles},
                    {"door_trace", s.door_trace}, {"upper_arm_touch_after_plan", s.upper_arm_touch_after_plan},
                    {"passed", s.passed(o.energy_bound)}});
  }
  j["runs"] = runs;
  nlohmann::json rss = nlohmann::json::array();
  for (const auto& [t, mb] : r.rss_mb) rss.push_back({t, mb});
  j["memory"] = {{"peak_rss_mb", r.peak_rss_mb}, {"rss_mb", rss}};
  j["wall_seconds"] = r.wall_seconds;
  j["passed"] = r.passed();
  return j;
}

std::string SoakMarkdown(const nlohmann::json& j) {
  const auto& o = j["options"];
  std::ostringstream s;
  s << "# Soak run\n\n"
    << (j["passed"].get<bool>() ? "**Passed**" : "**Failed**")
    << ": no supervisor fault, no MuJoCo warning, and the two-port never gave out more than "
    << Num(o["energy_bound"].get<double>()) << " J (min E(t) > -" << Num(o["energy_bound"].get<double>())
    << " J, E(t) = integral(tau_h . dq_l - tau_e . dq_f) dt with the sim's true torques).\n\n"
    << Num(o["duration"].get<double>()) << " simulated s per part and controller, seed " << o["seed"].get<std::uint64_t>()
    << "; free motion on `" << o["free_scenario"].get<std::string>() << "` (operator torque: low-passed noise of RMS half its "
    << "first amplitude row plus a spring to the start pose, clipped at that row); door episodes on `" << o["door_scenario"].get<std::string>() << "` "
    << (o["randomize_hand"].get<bool>() ? "with a random hand and a random hold of up to " : "with the file's hand and a hold of ")
    << Num(o["door_hold"].get<double>()) << " s. Wall time " << Num(j["wall_seconds"].get<double>(), 3) << " s.\n\n"
    << "| part | controller | simulated [s] | episodes | faulted | min E [J] | final E [J] | MuJoCo warnings | max abs(q_l - q_f) [rad] | passed |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : j["runs"]) {
    s << "| " << r["part"].get<std::string>() << " | " << r["controller"].get<std::string>() << " | "
      << Num(r["simulated_seconds"].get<double>(), 5) << " | " << r["episodes"].get<int>() << " | "
      << r["faulted_episodes"].get<int>() << " | " << Num(r["min_energy"].get<double>(), 3) << " | "
      << Num(r["final_energy"].get<double>(), 4) << " | " << r["mujoco_warnings"].get<int>() << " | "
      << Num(r["max_position_error"].get<double>(), 3) << " | " << (r["passed"].get<bool>() ? "yes" : "**no**") << " |\n";
  }
  s << "\n";
  for (const auto& r : j["runs"]) {
    const auto& faults = r["faults"];
    if (faults.empty()) continue;
    s << "\nFaulted episodes of " << r["part"].get<std::string>() << "/" << r["controller"].get<std::string>() << " ("
      << r["faulted_episodes"].get<int>() << "):\n\n"
      << "| episode | started [s] | hand K [N/m] | hand D [N s/m] | hand m [kg] | fault |\n|---|---|---|---|---|---|\n";
    for (const auto& f : faults) {
      const auto& h = f["hand"];
      auto hand = [&](const char* k, int digits) { return h.is_object() ? Num(h[k].get<double>(), digits) : std::string("-"); };
      s << "| " << f["episode"].get<int>() << " | " << Num(f["start_s"].get<double>(), 5) << " | " << hand("stiffness", 4)
        << " | " << hand("damping", 3) << " | " << hand("mass", 3) << " | " << f["description"].get<std::string>() << " |\n";
    }
    if (r["unlisted_faults"].get<int>() > 0)
      s << "\n" << r["unlisted_faults"].get<int>() << " more faulted episodes not listed (the first " << faults.size()
        << " are).\n";
  }
  s << "\n";
  for (const auto& r : j["runs"]) {
    if (r["door_angles"].empty()) continue;
    double lo = 1e9, hi = -1e9, drop = 0;
    for (const auto& a : r["door_angles"]) {
      lo = std::min(lo, a[1].get<double>());
      hi = std::max(hi, a[1].get<double>());
      drop = std::max(drop, a[0].get<double>() - a[1].get<double>());
    }
    s << "- door/" << r["controller"].get<std::string>() << ": door angle at the end of each episode "
      << Num(lo, 3) << "-" << Num(hi, 3) << " rad; largest fall during a hold " << Num(drop, 3) << " rad\n";
  }
  const auto& m = j["memory"];
  const auto& rss = m["rss_mb"];
  s << "\nMemory: peak resident " << Num(m["peak_rss_mb"].get<double>(), 4) << " MB (getrusage)";
  if (!rss.empty())
    s << "; resident " << Num(rss.front()[1].get<double>(), 4) << " MB at " << Num(rss.front()[0].get<double>(), 4)
      << " simulated s and " << Num(rss.back()[1].get<double>(), 4) << " MB at the end ("
      << Num(rss.back()[0].get<double>(), 5) << " s)";
  s << ". The soak keeps running summaries only, no per-cycle log.\n";
  return s.str();
}

void WriteSoak(const std::string& out, const SoakResult& result) {
  fs::create_directories(out);
  const nlohmann::json j = SoakJson(result);
  WriteFileAtomically((fs::path(out) / "soak.json").string(), j.dump(2) + "\n");
  WriteFileAtomically((fs::path(out) / "soak.md").string(), SoakMarkdown(j));
}

}  // namespace s4c::scenarios
