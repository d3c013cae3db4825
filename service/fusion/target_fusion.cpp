// target_fusion.cpp: the fused track of one target: reorder by epoch, gate, update, compare pairs.
#include "service/fusion/target_fusion.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace gyrorts::service::fusion {

namespace {

double as_seconds(clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

bool positive_definite(const Eigen::Matrix3d& m) {
  if (!m.allFinite()) return false;
  const Eigen::LLT<Eigen::Matrix3d> llt(m);
  return llt.info() == Eigen::Success;
}

}  // namespace

bool usable(const fix& f) {
  return (f.quality & (quality_kalman_rejected | quality_predicted | quality_stale_setup)) == 0;
}

station_fix station_fix_of(const fix& f) {
  station_fix s;
  s.station = f.station;
  s.t = f.measured_at;
  s.position = {f.position.northing, f.position.easting, f.position.height};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      s.covariance(r, c) = f.covariance[static_cast<std::size_t>(3 * r + c)];
      s.observation_covariance(r, c) =
          f.observation_covariance[static_cast<std::size_t>(3 * r + c)];
    }
  if (f.setup) {
    setup_prior p;
    p.id = f.setup_id;
    p.station = {f.setup->station.northing, f.setup->station.easting, f.setup->station.height};
    p.covariance = f.setup->covariance;
    s.setup = p;
  }
  return s;
}

target_fusion::target_fusion(std::string target, const fusion_params& params)
    : target_(std::move(target)),
      params_(params),
      filter_([&] {
        setup_error_filter_params k;
        k.process_noise = params.process_noise;
        return k;
      }()),
      monitor_(params.consistency) {}

double target_fusion::seconds(clock::time_point t) const {
  return as_seconds(t - origin_);
}

fusion_output target_fusion::add(const station_fix& f) {
  fusion_output out;
  if (!f.position.allFinite() || !positive_definite(f.covariance) ||
      (f.setup && (!f.setup->station.allFinite() || !f.setup->covariance.allFinite() ||
                   !positive_definite(f.observation_covariance)))) {
    ++counters_.invalid;
    return out;
  }
  if (have_released_ && f.t < last_released_) {
    ++counters_.late;
    return out;
  }
  if (!have_origin_) {
    origin_ = f.t;
    have_origin_ = true;
  }
  const auto at =
      std::upper_bound(pending_.begin(), pending_.end(), f.t,
                       [](clock::time_point t, const station_fix& p) { return t < p.t; });
  pending_.insert(at, f);
  auto& arrived = last_arrived_[f.station];
  arrived = std::max(arrived, f.t);
  newest_ = std::max(newest_, f.t);
  release_ready(false, newest_, out);
  return out;
}

fusion_output target_fusion::flush(clock::time_point now) {
  fusion_output out;
  release_ready(true, now, out);
  return out;
}

void target_fusion::release_ready(bool only_by_window, clock::time_point limit,
                                  fusion_output& out) {
  const auto window = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(params_.reorder_window));
  const auto timeout = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(params_.station_timeout));
  while (!pending_.empty()) {
    const station_fix& e = pending_.front();
    bool ready = limit - e.t >= window;
    if (!ready && !only_by_window) {
      // Every other station still contributing has sent a fix at or after this epoch: nothing
      // earlier can come from it.
      ready = std::all_of(last_arrived_.begin(), last_arrived_.end(), [&](const auto& kv) {
        return kv.first == e.station || newest_ - kv.second > timeout || kv.second >= e.t;
      });
    }
    if (!ready) break;
    const station_fix f = e;
    pending_.pop_front();
    release(f, out);
  }
}

void target_fusion::release(const station_fix& f, fusion_output& out) {
  have_released_ = true;
  last_released_ = std::max(last_released_, f.t);
  const double t = seconds(f.t);
  if (filter_.initialised() && t - filter_.t() > params_.max_gap) {
    filter_.reset();
    last_taken_.clear();
    ++counters_.restarts;
  }

  // The consistency check: this fix against each other station's last one near its epoch, moved
  // to this epoch with the track's velocity.
  if (filter_.initialised()) {
    const Eigen::Vector3d velocity = filter_.velocity();
    const Eigen::Matrix3d velocity_cov = filter_.velocity_covariance();
    for (const auto& [station, other] : last_released_by_) {
      if (station == f.station) continue;
      const double dt = t - seconds(other.t);
      if (std::abs(dt) > params_.consistency.pair_window) continue;
      const Eigen::Vector3d moved = other.position + velocity * dt;
      const Eigen::Matrix3d cov = other.covariance + dt * dt * velocity_cov;
      const auto c = compare(f.position, f.covariance, moved, cov, params_.consistency.threshold);
      if (!c) continue;
      if (auto change = monitor_.record(f.station, station, *c)) {
        change->target = target_;
        out.alerts.push_back(*change);
      }
    }
  }
  last_released_by_.insert_or_assign(f.station, f);

  filter_measurement m;
  m.station = f.station;
  m.t = t;
  m.position = f.position;
  m.covariance = f.covariance;
  m.observation_covariance = f.observation_covariance;
  if (params_.estimate_setup_errors) m.setup = f.setup;
  geo::update_result r;
  try {
    r = filter_.update(m);
  } catch (const std::invalid_argument&) {
    ++counters_.invalid;
    return;
  }
  if (!r.accepted) {
    ++counters_.rejected;
    return;
  }
  ++counters_.taken;
  last_taken_.insert_or_assign(f.station, f.t);

  fused_fix fused;
  fused.target = target_;
  fused.seq = ++seq_;
  fused.t = f.t;
  fused.position = filter_.position();
  fused.covariance = filter_.position_covariance();
  fused.velocity = filter_.velocity();
  const auto timeout = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(params_.station_timeout));
  for (const auto& [station, at] : last_taken_)
    if (f.t - at <= timeout) fused.stations.push_back(station);
  fused.updated_by = f.station;
  out.fixes.push_back(std::move(fused));
}

}  // namespace gyrorts::service::fusion
