// Identification costs (issue 3 targets): OLS on 60 s at 500 Hz (30,000 samples x 4 joints,
// 26 base parameters), the feasible estimate, the excitation optimization, and the 500 Hz
// evaluation of Y_b pi_b (RNEA on the equivalent standard parameters) against our RNEA.

#include <s4c/controller/ident/estimation.h>
#include <s4c/controller/ident/excitation.h>
#include <s4c/scenarios/config.h>

#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace s4c;

struct Setup {
  Setup()
      : arm(LoadArmFile(scenarios::ModelPath("wam/leader.yaml"))),
        model(RobotModel::FromUrdfFile(arm.urdf_path, arm.chain)),
        regressor(model, {}),
        base(ComputeBaseParameters(regressor)) {
    traj = RandomTrajectory(*arm.excitation, 5, 0.1 * M_PI, 3);
    // 60 s at 500 Hz of the trajectory, torques from the URDF model plus noise.
    const int m = 30000;
    W.resize(m * 4, base.count());
    tau.resize(m * 4);
    RegressorMatrix Y(4, regressor.cols());
    DynamicsWorkspace ws(model);
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0.0, 0.3);
    JointVector q, dq, ddq, t;
    for (int s = 0; s < m; ++s) {
      traj.Evaluate(0.002 * s, &q, &dq, &ddq);
      regressor.Compute(q, dq, ddq, &Y);
      W.middleRows(s * 4, 4) = base.Select(Y);
      InverseDynamics(model, ws, q, dq, ddq, &t);
      for (int j = 0; j < 4; ++j) tau(s * 4 + j) = t(j) + noise(rng);
    }
  }
  ArmFile arm;
  RobotModel model;
  Regressor regressor;
  BaseParameters base;
  FourierTrajectory traj;
  Eigen::MatrixXd W;
  Eigen::VectorXd tau;
};

Setup& S() {
  static Setup s;
  return s;
}

void BM_Ols_30000x4_26(benchmark::State& state) {
  Setup& s = S();
  for (auto _ : state) benchmark::DoNotOptimize(SolveOls(s.W, s.tau).pi_b.data());
}
BENCHMARK(BM_Ols_30000x4_26)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_FeasibleEstimate(benchmark::State& state) {
  Setup& s = S();
  const OlsResult ols = SolveOls(s.W, s.tau);
  Eigen::VectorXd prior = s.regressor.ToStandard(DynamicParameters::Nominal(s.model));
  for (int j = 0; j < 4; ++j) prior(j * 11 + 10) = 0.1;
  for (auto _ : state) benchmark::DoNotOptimize(SolveFeasible(s.regressor, s.base, ols, prior).pi.data());
}
BENCHMARK(BM_FeasibleEstimate)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ExcitationOptimization(benchmark::State& state) {
  Setup& s = S();
  ExcitationOptions o;  // defaults of `s4c identify`: 4000 evaluations, 45 s cap
  for (auto _ : state) {
    const ExcitationResult r = OptimizeExcitation(s.regressor, s.base, *s.arm.excitation, o);
    state.counters["condition"] = r.condition_number;
    state.counters["evaluations"] = r.evaluations;
  }
}
BENCHMARK(BM_ExcitationOptimization)->Unit(benchmark::kMillisecond)->Iterations(2);

// Y_b pi_b at 500 Hz without building Y: RNEA on the equivalent standard parameters.
void BM_BaseModelEvaluation(benchmark::State& state) {
  Setup& s = S();
  const Eigen::VectorXd pi_b = s.base.Project(s.regressor.ToStandard(DynamicParameters::Nominal(s.model)));
  const DynamicParameters params = s.regressor.FromStandard(s.base.EquivalentStandard(pi_b));
  DynamicsWorkspace ws(s.model);
  JointVector q, dq, ddq, tau;
  s.traj.Evaluate(1.0, &q, &dq, &ddq);
  for (auto _ : state) {
    InverseDynamics(s.model, params, ws, q, dq, ddq, &tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_BaseModelEvaluation);

void BM_RneaUrdfModel(benchmark::State& state) {
  Setup& s = S();
  DynamicsWorkspace ws(s.model);
  JointVector q, dq, ddq, tau;
  s.traj.Evaluate(1.0, &q, &dq, &ddq);
  for (auto _ : state) {
    InverseDynamics(s.model, ws, q, dq, ddq, &tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_RneaUrdfModel);

// The regressor route, for comparison: build Y, then multiply.
void BM_RegressorTimesParameters(benchmark::State& state) {
  Setup& s = S();
  const Eigen::VectorXd pi = s.regressor.ToStandard(DynamicParameters::Nominal(s.model));
  RegressorMatrix Y(4, s.regressor.cols());
  JointVector q, dq, ddq;
  s.traj.Evaluate(1.0, &q, &dq, &ddq);
  Eigen::VectorXd tau(4);
  for (auto _ : state) {
    s.regressor.Compute(q, dq, ddq, &Y);
    tau.noalias() = Y * pi;
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_RegressorTimesParameters);

}  // namespace

BENCHMARK_MAIN();
