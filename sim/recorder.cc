#include <s4c/sim/recorder.h>

#include <s4c/sim/world.h>

#include <cstdio>
#include <memory>

namespace s4c::sim {

ArmRecorder::ArmRecorder(std::string name, int dof, size_t capacity)
    : name_(std::move(name)), dof_(dof), records_(capacity) {}

void ArmRecorder::Record(const ArmState& state, const JointVector& tau, const SimArm& arm,
                         Status status) noexcept {
  if (size_ >= records_.size()) {
    ++dropped_;
    return;
  }
  ArmRecord& r = records_[size_++];
  r.t = state.t;
  r.q = state.q;
  r.dq = state.dq;
  r.tau_cmd = state.tau_cmd;
  r.tau = tau;
  r.q_true = arm.TrueQ();
  r.dq_true = arm.TrueDq();
  r.tau_applied = arm.AppliedTorque();
  r.tau_contact_true = arm.TrueContactTorque();
  r.status = status;
}

void ArmRecorder::WriteCsv(const std::string& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw Error(path + ": cannot write the log");
  const char* groups[] = {"q", "dq", "tau_cmd", "tau", "q_true", "dq_true", "tau_applied",
                          "tau_contact_true"};
  std::fprintf(f.get(), "t");
  for (const char* g : groups)
    for (int k = 1; k <= dof_; ++k) std::fprintf(f.get(), ",%s%d", g, k);
  std::fprintf(f.get(), ",status\n");
  for (size_t i = 0; i < size_; ++i) {
    const ArmRecord& r = records_[i];
    std::fprintf(f.get(), "%.4f", r.t);
    for (const JointVector* v : {&r.q, &r.dq, &r.tau_cmd, &r.tau, &r.q_true, &r.dq_true,
                                 &r.tau_applied, &r.tau_contact_true})
      for (int k = 0; k < dof_; ++k) std::fprintf(f.get(), ",%.9g", k < v->size() ? (*v)(k) : 0.0);
    std::fprintf(f.get(), ",%s\n", ToString(r.status));
  }
  if (std::ferror(f.get())) throw Error(path + ": write error");
}

}  // namespace s4c::sim
