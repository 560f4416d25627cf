// Compiled as C++14 (it includes libbarrett): no s4c header but the C++14-clean ones.
#include <s4c/hw/barrett/wam_session.h>

#include <s4c/hw/barrett/wam_adapter.h>

#include <barrett/bus/abstract/communications_bus.h>
#include <barrett/bus/bus_manager.h>
#include <barrett/products/product_manager.h>
#include <barrett/products/safety_module.h>
#include <barrett/systems/helpers.h>
#include <barrett/systems/real_time_execution_manager.h>
#include <barrett/systems/wam.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace s4c {
namespace hw {

const char* ToString(WamEvent e) noexcept {
  switch (e) {
    case WamEvent::kStopRequested: return "stop requested";
    case WamEvent::kShiftIdle: return "Shift-idle";
    case WamEvent::kEStop: return "E-stop";
    case WamEvent::kNone: break;
  }
  return "none";
}

namespace {

// One arm size; the session picks 4 or 7 at run time.
class Arm {
 public:
  virtual ~Arm() = default;
  virtual void Prime(WamCycle* io) = 0;
  virtual void Connect(barrett::systems::ExecutionManager* em, const WamAdapterConfig& config, WamCycle* io,
                       WamCycleCallback* cb, WamTimeSource* time) = 0;
  virtual void Disconnect(barrett::systems::ExecutionManager* em) = 0;
  virtual bool connected() const = 0;
};

template <std::size_t DOF>
class ArmOf final : public Arm {
 public:
  explicit ArmOf(barrett::systems::Wam<DOF>* wam) : wam_(*wam) {}
  ~ArmOf() override {
    if (adapter_) {
      try {
        barrett::systems::disconnect(wam_.input);
        wam_.gravityCompensate(true);
      } catch (...) {
      }
    }
  }
  void Prime(WamCycle* io) override {
    const auto q = wam_.getJointPositions();
    for (std::size_t j = 0; j < DOF; ++j) io->q[j] = q[j];
  }
  void Connect(barrett::systems::ExecutionManager* em, const WamAdapterConfig& config, WamCycle* io,
               WamCycleCallback* cb, WamTimeSource* time) override {
    adapter_.reset(new WamAdapter<DOF>(config, io, cb, time));
    BARRETT_SCOPED_LOCK(em->getMutex());
    barrett::systems::connect(wam_.jpOutput, adapter_->jpInput);
    barrett::systems::connect(wam_.jvOutput, adapter_->jvInput);
    barrett::systems::connect(wam_.gravity.output, adapter_->gravityInput);
    barrett::systems::forceConnect(adapter_->output, wam_.input);
    wam_.gravityCompensate(false);
  }
  void Disconnect(barrett::systems::ExecutionManager* em) override {
    if (!adapter_) return;
    {
      BARRETT_SCOPED_LOCK(em->getMutex());
      barrett::systems::disconnect(wam_.input);
      wam_.gravityCompensate(true);
    }
    // libbarrett's own joint position hold (its PID, with gravity compensation) at the pose the
    // adapter held; non-blocking, so it never waits on an arm that is idle.
    wam_.moveTo(wam_.getJointPositions(), false);
    adapter_.reset();
  }
  bool connected() const override { return adapter_ != nullptr; }

 private:
  barrett::systems::Wam<DOF>& wam_;
  std::unique_ptr<WamAdapter<DOF>> adapter_;
};

}  // namespace

// Destroyed in reverse: the arm (its adapter points into io, its Wam belongs to pm) first.
struct WamSession::Impl {
  WamSessionConfig config;
  WamCycle io;
  std::unique_ptr<barrett::bus::BusManager> bus;  // the CAN bus opened here (can_port), outlives pm
  std::unique_ptr<barrett::ProductManager> pm;
  std::unique_ptr<Arm> arm;
};

WamSession::WamSession(const WamSessionConfig& config) : impl_(new Impl) {
  Impl& m = *impl_;
  m.config = config;
  const int dof = config.adapter.dof;
  if (dof != 4 && dof != 7)
    throw std::runtime_error("WamSession: adapter.dof must be 4 (the leader) or 7 (the follower), found " +
                             std::to_string(dof));
  if (config.adapter.controlled < 1 || config.adapter.controlled > dof)
    throw std::runtime_error("WamSession: adapter.controlled must be in [1, " + std::to_string(dof) + "], found " +
                             std::to_string(config.adapter.controlled));
  barrett::bus::CommunicationsBus* bus = static_cast<barrett::bus::CommunicationsBus*>(config.bus);
  if (!bus && config.can_port >= 0) {
    // Opened here rather than by ProductManager, so that a missing bus is named as such
    // instead of surfacing as a bare socket error, and so that the config file may be an
    // arm's own (wam4.conf has no bus block).
    m.bus.reset(new barrett::bus::BusManager);
    try {
      m.bus->open(config.can_port);
    } catch (const std::exception& e) {
      throw std::runtime_error("no CAN bus 'can" + std::to_string(config.can_port) + "': " + e.what());
    }
    bus = m.bus.get();
  }
  m.pm.reset(new barrett::ProductManager(config.config_file.empty() ? nullptr : config.config_file.c_str(), bus));
  if (!m.pm->foundSafetyModule())
    throw std::runtime_error("WamSession: no safety module on the bus (expected the WAM's safety board, puck id 10)");
  m.pm->waitForWam(config.prompt_on_zeroing);
  m.pm->wakeAllPucks();
  barrett::SafetyModule* sm = m.pm->getSafetyModule();
  if (config.torque_fault > 0) sm->setTorqueLimit(config.torque_fault);
  if (config.velocity_fault > 0) sm->setVelocityLimit(config.velocity_fault);

  const char* setting = config.wam_setting.empty() ? nullptr : config.wam_setting.c_str();
  if (dof == 4) {
    if (!m.pm->foundWam4())
      throw std::runtime_error("WamSession: asked for a 4-DOF WAM, the bus has " +
                               std::string(m.pm->foundWam7() ? "a 7-DOF WAM" : "no 4-DOF WAM"));
    barrett::systems::Wam<4>* wam = m.pm->getWam4(config.wait_for_shift_activate, setting);
    wam->gravityCompensate(true);
    m.arm.reset(new ArmOf<4>(wam));
  } else {
    if (!m.pm->foundWam7())
      throw std::runtime_error("WamSession: asked for a 7-DOF WAM, the bus has " +
                               std::string(m.pm->foundWam4() ? "a 4-DOF WAM" : "no 7-DOF WAM"));
    barrett::systems::Wam<7>* wam = m.pm->getWam7(config.wait_for_shift_activate, setting);
    wam->gravityCompensate(true);
    m.arm.reset(new ArmOf<7>(wam));
  }
  m.io.dof = dof;
  m.io.controlled = config.adapter.controlled;
  m.io.period = m.pm->getExecutionManager()->getPeriod();
  m.arm->Prime(&m.io);
}

WamSession::~WamSession() {
  try {
    Stop(false);
  } catch (...) {
  }
}

WamCycle& WamSession::cycle() noexcept { return impl_->io; }

bool WamSession::connected() const noexcept { return impl_->arm && impl_->arm->connected(); }

void WamSession::Connect(WamCycleCallback* callback, WamTimeSource* time) {
  if (connected()) throw std::runtime_error("WamSession::Connect: the arm is already connected to a loop");
  impl_->arm->Connect(impl_->pm->getExecutionManager(), impl_->config.adapter, &impl_->io, callback, time);
}

WamEvent WamSession::Monitor(const std::atomic<bool>& stop) {
  barrett::SafetyModule* sm = impl_->pm->getSafetyModule();
  const auto poll = std::chrono::duration<double>(impl_->config.poll_period > 0 ? impl_->config.poll_period : 0.01);
  for (;;) {
    WamEvent e = WamEvent::kNone;
    if (stop.load()) {
      e = WamEvent::kStopRequested;
    } else {
      const barrett::SafetyModule::SafetyMode mode = sm->getMode();
      if (mode == barrett::SafetyModule::ESTOP) e = WamEvent::kEStop;
      if (mode == barrett::SafetyModule::IDLE) e = WamEvent::kShiftIdle;
    }
    if (e != WamEvent::kNone) {
      impl_->io.Hold(kWamHoldSafety);
      return e;
    }
    std::this_thread::sleep_for(poll);
  }
}

void WamSession::Stop(bool wait_for_idle) {
  Impl& m = *impl_;
  if (!m.arm) return;
  if (m.arm->connected()) {
    m.io.Hold(kWamHoldSafety);
    // Two execution-manager cycles, so the adapter has latched its hold before libbarrett's
    // controller takes over.
    std::this_thread::sleep_for(std::chrono::duration<double>(2 * (m.io.period > 0 ? m.io.period : 0.002)));
    m.arm->Disconnect(m.pm->getExecutionManager());
  }
  if (wait_for_idle) {
    std::printf(">>> s4c: press Shift-idle to end the session.\n");
    m.pm->getSafetyModule()->waitForMode(barrett::SafetyModule::IDLE);
  }
}

}  // namespace hw
}  // namespace s4c
