// Scoring of a door run: per-phase tracking and estimation (the primitives of scoring.h over
// the samples of each phase), task outcome.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/scoring.h>

#include <cmath>

namespace s4c::scenarios {

DoorMetrics ScoreDoor(const DoorStudyConfig& config, const DoorLog& log) {
  DoorMetrics m;
  m.controller = log.controller;
  m.faults = log.faults;
  m.fault_description = log.fault_description;
  const Log& L = log.log;
  const double cycle = L.rows() > 1 ? L.Value(L.Index("t"), 1) - L.Value(L.Index("t"), 0) : 0.002;
  m.saturation[0] = Saturation(L.Values("sat_l"), cycle);
  m.saturation[1] = Saturation(L.Values("sat_f"), cycle);
  const Eigen::VectorXd t = L.Values("t").col(0), door_angle = L.Values("door_angle").col(0),
                        latched = L.Values("latched").col(0), hand_power = L.Values("hand_power").col(0);
  const Eigen::MatrixXd contacts = L.Values("contact"), hand_force = L.Values("hand_force"), q_l = L.Values("q_l"),
                        q_f = L.Values("q_f"), tau_h_hat = L.Values("tau_h_hat"), tau_e_hat = L.Values("tau_e_hat"),
                        tau_e_true = L.Values("tau_e_true");
  const size_t n = L.rows();
  const double dt = n > 1 ? t(1) - t(0) : 0.002;
  std::vector<char> free(n), contact(n), body(n);
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Index K = static_cast<Eigen::Index>(k);
    double total = 0;
    for (int p = 0; p < kBodyParts; ++p) {
      total += contacts(K, p);
      if (contacts(K, p) > config.contact_threshold) m.contact_time[p] += dt;
    }
    const bool in_contact = total > config.contact_threshold;
    const bool settled = t(K) >= 0.5;  // estimator and filter start-up
    contact[k] = settled && in_contact;
    free[k] = settled && !in_contact;
    body[k] = settled && (contacts(K, static_cast<int>(BodyPart::kUpperArm)) > config.contact_threshold ||
                          contacts(K, static_cast<int>(BodyPart::kForearm)) > config.contact_threshold);
    m.contact_time_any += in_contact ? dt : 0.0;
    m.peak_contact_force = std::max(m.peak_contact_force, total);
    m.peak_hand_force = std::max(m.peak_hand_force, hand_force.row(K).norm());
    m.operator_work += hand_power(K) * dt;
    m.max_door_angle = std::max(m.max_door_angle, door_angle(K));
    if (std::isnan(m.time_to_unlatch) && latched(K) == 0.0) m.time_to_unlatch = t(K);
    if (std::isnan(m.time_to_open) && door_angle(K) >= config.open_angle) m.time_to_open = t(K);
  }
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
