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
JointVector MaskedNrmse(const Eigen::MatrixXd& x, const Eigen::MatrixXd& ref, const std::vector<char>& mask) {
  std::vector<Eigen::Index> rows;
  for (std::size_t k = 0; k < mask.size(); ++k)
    if (mask[k]) rows.push_back(static_cast<Eigen::Index>(k));
  if (rows.empty()) {
    JointVector n(static_cast<int>(ref.cols()));
    n.setConstant(std::nan(""));
    return n;
  }
  Eigen::MatrixXd a(rows.size(), x.cols()), b(rows.size(), ref.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) = x.row(rows[i]);
    b.row(static_cast<Eigen::Index>(i)) = ref.row(rows[i]);
  }
  return Nrmse(a, b, 0);
}

}  // namespace

DoorMetrics ScoreDoor(const DoorStudyConfig& config, const DoorLog& log) {
  DoorMetrics m;
  m.controller = log.controller;
  m.faults = log.faults;
  m.fault_description = log.fault_description;
  const Log& L = log.log;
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
  m.tracking_free = MaskedNrmse(q_f, q_l, free);
  m.tracking_contact = MaskedNrmse(q_f, q_l, contact);
  m.force_tracking_contact = MaskedNrmse(tau_e_hat, tau_h_hat, contact);
  m.estimation_contact = MaskedNrmse(tau_e_hat, tau_e_true, contact);
  m.estimation_body = MaskedNrmse(tau_e_hat, tau_e_true, body);
  return m;
}

}  // namespace s4c::scenarios
