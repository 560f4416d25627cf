// Scoring of a door run: per-phase tracking and estimation (the primitives of scoring.h over
// the samples of each phase), task outcome.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/scoring.h>

#include <cmath>

namespace s4c::scenarios {
namespace {

Eigen::MatrixXd Stack(const std::vector<JointVector>& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), rows.empty() ? 0 : rows[0].size());
  for (size_t k = 0; k < rows.size(); ++k) m.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  return m;
}

}  // namespace

DoorMetrics ScoreDoor(const DoorStudyConfig& config, const DoorLog& log) {
  DoorMetrics m;
  m.controller = log.controller;
  m.faults = log.faults;
  m.fault_description = log.fault_description;
  const size_t n = log.t.size();
  const double dt = n > 1 ? log.t[1] - log.t[0] : 0.002;
  std::vector<char> free(n), contact(n), body(n);
  for (size_t k = 0; k < n; ++k) {
    double total = 0;
    for (int p = 0; p < kBodyParts; ++p) {
      total += log.contact[k][p];
      if (log.contact[k][p] > config.contact_threshold) m.contact_time[p] += dt;
    }
    const bool in_contact = total > config.contact_threshold;
    const bool settled = log.t[k] >= 0.5;  // estimator and filter start-up
    contact[k] = settled && in_contact;
    free[k] = settled && !in_contact;
    body[k] = settled && (log.contact[k][static_cast<int>(BodyPart::kUpperArm)] > config.contact_threshold ||
                          log.contact[k][static_cast<int>(BodyPart::kForearm)] > config.contact_threshold);
    m.contact_time_any += in_contact ? dt : 0.0;
    m.peak_contact_force = std::max(m.peak_contact_force, total);
    m.peak_hand_force = std::max(m.peak_hand_force, log.hand_force[k].norm());
    m.operator_work += log.hand_power[k] * dt;
    m.max_door_angle = std::max(m.max_door_angle, log.door_angle[k]);
    if (std::isnan(m.time_to_unlatch) && !log.latched[k]) m.time_to_unlatch = log.t[k];
    if (std::isnan(m.time_to_open) && log.door_angle[k] >= config.open_angle) m.time_to_open = log.t[k];
  }
  const Eigen::MatrixXd q_l = Stack(log.q_l), q_f = Stack(log.q_f), tau_h_hat = Stack(log.tau_h_hat),
                        tau_e_hat = Stack(log.tau_e_hat), tau_e_true = Stack(log.tau_e_true);
  auto in = [](const Eigen::MatrixXd& x, const std::vector<char>& mask) { return SelectRows(x, mask); };
  m.tracking_free = TrackingNrmse(in(q_f, free), in(q_l, free));
  m.tracking_contact = TrackingNrmse(in(q_f, contact), in(q_l, contact));
  m.force_tracking_contact = ForceTrackingNrmse(in(tau_e_hat, contact), in(tau_h_hat, contact));
  m.force_tracking_free = ForceTrackingNrmse(in(tau_e_hat, free), in(tau_h_hat, free));
  m.estimation_contact = EstimationNrmse(in(tau_e_hat, contact), in(tau_e_true, contact));
  m.estimation_body = EstimationNrmse(in(tau_e_hat, body), in(tau_e_true, body));
  return m;
}

}  // namespace s4c::scenarios
