// Compiled as C++14 (libbarrett).
#include "wam_bench.h"

#include <s4c/hw/barrett/wam_adapter.h>

#include <barrett/systems/exposed_output.h>
#include <barrett/systems/helpers.h>
#include <barrett/systems/manual_execution_manager.h>

#include <stdexcept>

namespace s4c {
namespace hw {
namespace {

// Stands in for the Wam's torque input: pulls the adapter's output every cycle (a managed
// system is updated by the execution manager; its inputs pull their sources).
template <std::size_t DOF>
class TorqueSink : public barrett::systems::System,
                   public barrett::systems::SingleInput<typename barrett::units::JointTorques<DOF>::type> {
 public:
  explicit TorqueSink(barrett::systems::ExecutionManager* manager)
      : System("sink"), barrett::systems::SingleInput<typename barrett::units::JointTorques<DOF>::type>(this) {
    tau.setZero();
    manager->startManaging(*this);
  }
  ~TorqueSink() override { mandatoryCleanUp(); }
  typename barrett::units::JointTorques<DOF>::type tau;
  int cycles = 0;

 protected:
  void operate() override {
    tau = this->input.getValue();
    ++cycles;
  }
};

class Graph {
 public:
  virtual ~Graph() = default;
  virtual void Set(const double* q, const double* dq, const double* g) = 0;
  virtual double torque(int j) const = 0;
  virtual int cycles() const = 0;
};

template <std::size_t DOF>
class GraphOf final : public Graph {
  BARRETT_UNITS_TEMPLATE_TYPEDEFS(DOF);

 public:
  GraphOf(barrett::systems::ExecutionManager* em, const WamAdapterConfig& c, WamCycle* io, WamCycleCallback* cb,
          WamTimeSource* time)
      : jp_(jp_type(0.0)), jv_(jv_type(0.0)), g_(jt_type(0.0)), adapter_(c, io, cb, time), sink_(em) {
    barrett::systems::connect(jp_.output, adapter_.jpInput);
    barrett::systems::connect(jv_.output, adapter_.jvInput);
    barrett::systems::connect(g_.output, adapter_.gravityInput);
    barrett::systems::connect(adapter_.output, sink_.input);
  }
  void Set(const double* q, const double* dq, const double* g) override {
    if (q) jp_.setValue(Vec<jp_type>(q));
    if (dq) jv_.setValue(Vec<jv_type>(dq));
    if (g) g_.setValue(Vec<jt_type>(g));
  }
  double torque(int j) const override { return sink_.tau[j]; }
  int cycles() const override { return sink_.cycles; }

 private:
  template <class V>
  static V Vec(const double* x) {
    V v;
    for (std::size_t j = 0; j < DOF; ++j) v[j] = x[j];
    return v;
  }
  barrett::systems::ExposedOutput<jp_type> jp_;
  barrett::systems::ExposedOutput<jv_type> jv_;
  barrett::systems::ExposedOutput<jt_type> g_;
  WamAdapter<DOF> adapter_;
  TorqueSink<DOF> sink_;
};

}  // namespace

struct WamBench::Impl {
  explicit Impl(double period) : em(period) {}
  barrett::systems::ManualExecutionManager em;
  std::unique_ptr<Graph> graph;
};

WamBench::WamBench(const WamAdapterConfig& config, WamCycle* io, WamCycleCallback* callback, WamTimeSource* time,
                   double period)
    : impl_(new Impl(period)) {
  if (config.dof == 4)
    impl_->graph.reset(new GraphOf<4>(&impl_->em, config, io, callback, time));
  else if (config.dof == 7)
    impl_->graph.reset(new GraphOf<7>(&impl_->em, config, io, callback, time));
  else
    throw std::invalid_argument("WamBench: dof 4 or 7");
}

WamBench::~WamBench() = default;

void WamBench::SetInputs(const double* q, const double* dq, const double* gravity) {
  impl_->graph->Set(q, dq, gravity);
}
void WamBench::Step() { impl_->em.runExecutionCycle(); }
double WamBench::torque(int j) const { return impl_->graph->torque(j); }
int WamBench::sink_cycles() const { return impl_->graph->cycles(); }
double WamBench::period() const { return impl_->em.getPeriod(); }

}  // namespace hw
}  // namespace s4c
