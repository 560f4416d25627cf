// Scoring of a door run: per-phase tracking and estimation (the primitives of scoring.h over
// the samples of each phase), task outcome. Reads the log (which may be spilled to disk) chunk by
// chunk: what it holds grows only with the rows of the phase metrics' two channels and their
// difference, 96 bytes a row for 4 joints (about 86 MB for a 30-minute run).

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/scoring.h>

#include <cmath>

namespace s4c::scenarios {

namespace {

// The rows of channel `name` where `mask` is set, read chunk by chunk, so that scoring holds the
// selected rows of one channel, never the whole log. The same values in the same layout as
// SelectRows(L.Values(name), mask), so the metrics computed from them are the same to the bit.
Eigen::MatrixXd Selected(const Log& L, const char* name, const std::vector<char>& mask) {
  const int c = L.Index(name);
  Eigen::Index n = 0;
  for (const char m : mask) n += m != 0;
  Eigen::MatrixXd out(n, L.width(c));
  Eigen::Index i = 0;
  for (std::size_t begin = 0; begin < L.rows(); begin += Log::kDefaultChunkRows) {
    const Log::Series x = L.Values(c, begin, Log::kDefaultChunkRows);
    for (Eigen::Index k = 0; k < x.rows(); ++k)
      if (mask[begin + static_cast<std::size_t>(k)]) out.row(i++) = x.row(k);
  }
  return out;
}

}  // namespace

DoorMetrics ScoreDoor(const DoorStudyConfig& config, const DoorLog& log) {
  DoorMetrics m;
  m.controller = log.controller;
  m.faults = log.faults;
  m.fault_description = log.fault_description;
  const Log& L = log.log;
  const size_t n = L.rows();
  const int t_c = L.Index("t");
  const double dt = n > 1 ? L.Value(t_c, 1) - L.Value(t_c, 0) : 0.002;
  std::vector<char> free(n), contact(n), body(n);
  const char* const sat_channels[2] = {"sat_l", "sat_f"};
  Eigen::MatrixXd sat_cycles = Eigen::MatrixXd::Zero(2, L.width(L.Index("sat_l")));
  // Chunk by chunk: memory of one chunk of the channels below, whatever the duration.
  for (size_t begin = 0; begin < n; begin += Log::kDefaultChunkRows) {
    const auto rows = [&](const char* name) { return L.Values(L.Index(name), begin, Log::kDefaultChunkRows); };
    const Eigen::VectorXd t = rows("t").col(0), door_angle = rows("door_angle").col(0), latched = rows("latched").col(0),
                          hand_power = rows("hand_power").col(0);
    const Eigen::MatrixXd contacts = rows("contact"), hand_force = rows("hand_force");
    for (int a = 0; a < 2; ++a) {
      const SaturationTime chunk = Saturation(rows(sat_channels[a]), 1.0);
      sat_cycles.row(a) += chunk.seconds.transpose();  // dt of 1: cycles
    }
    for (Eigen::Index K = 0; K < t.size(); ++K) {
      const size_t k = begin + static_cast<size_t>(K);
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
  }
  // The channel's energy, chunk by chunk as the rest.
  const ChannelEnergy channel = ScoreChannelEnergy(L);
  m.channel_min_energy = channel.min_energy;
  for (int side = 0; side < 2; ++side) {
    m.observed_min[side] = channel.observed_min[side];
    m.dissipated[side] = channel.dissipated[side];
    m.damping_fraction[side] = channel.damping_fraction[side];
  }
  for (int a = 0; a < 2; ++a) {
    m.saturation[a].seconds = dt * sat_cycles.row(a).transpose();
    m.saturation[a].fraction = n > 0 ? Eigen::VectorXd(sat_cycles.row(a).transpose() / static_cast<double>(n))
                                     : Eigen::VectorXd(Eigen::VectorXd::Zero(sat_cycles.cols()));
  }
  // One metric at a time, each reading only its two channels' selected rows.
  const auto in = [&](const char* name, const std::vector<char>& mask) { return Selected(L, name, mask); };
  m.tracking_free = TrackingNrmse(in("q_f", free), in("q_l", free));
  m.tracking_contact = TrackingNrmse(in("q_f", contact), in("q_l", contact));
  m.force_tracking_contact = ForceTrackingNrmse(in("tau_e_hat", contact), in("tau_h_hat", contact));
  m.force_tracking_free = ForceTrackingNrmse(in("tau_e_hat", free), in("tau_h_hat", free));
  m.estimation_contact = EstimationNrmse(in("tau_e_hat", contact), in("tau_e_true", contact));
  m.estimation_body = EstimationNrmse(in("tau_e_hat", body), in("tau_e_true", body));
  return m;
}

}  // namespace s4c::scenarios
