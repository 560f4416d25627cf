// Scoring of a door run: per-phase tracking and estimation, task outcome.

#include <s4c/scenarios/door_study.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace s4c::scenarios {

namespace {

// NRMSE over the samples where `mask` holds.
JointVector MaskedNrmse(const std::vector<JointVector>& x, const std::vector<JointVector>& ref, const std::vector<char>& mask) {
  std::vector<JointVector> a, b;
  for (size_t k = 0; k < mask.size(); ++k)
    if (mask[k]) a.push_back(x[k]), b.push_back(ref[k]);
  if (a.empty()) {
    JointVector n(ref.empty() ? 4 : static_cast<int>(ref[0].size()));
    n.setConstant(std::nan(""));
    return n;
  }
  return Nrmse(a, b, 0);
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
  m.tracking_free = MaskedNrmse(log.q_f, log.q_l, free);
  m.tracking_contact = MaskedNrmse(log.q_f, log.q_l, contact);
  m.force_tracking_contact = MaskedNrmse(log.tau_e_hat, log.tau_h_hat, contact);
  m.estimation_contact = MaskedNrmse(log.tau_e_hat, log.tau_e_true, contact);
  m.estimation_body = MaskedNrmse(log.tau_e_hat, log.tau_e_true, body);
  return m;
}

}  // namespace s4c::scenarios
