#include "engine/motion_script.h"

#include <algorithm>
#include <cmath>

namespace shoal::engine {
namespace {

Eigen::Quaterniond YawRotation(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

// Index k of the waypoint segment [k, k+1] that contains t (clamped to the ends).
size_t SegmentOf(const std::vector<Waypoint>& w, double t) {
  auto it = std::upper_bound(w.begin(), w.end(), t,
                             [](double tt, const Waypoint& p) { return tt < p.time; });
  size_t k = it == w.begin() ? 0 : static_cast<size_t>(it - w.begin()) - 1;
  return std::min(k, w.size() - 2);
}

// Heading of a horizontal direction, or the start orientation when it has no horizontal part.
Eigen::Quaterniond Heading(const Eigen::Vector3d& dir, const Eigen::Quaterniond& fallback) {
  if (std::hypot(dir.x(), dir.y()) <= 0) return fallback;
  return YawRotation(std::atan2(dir.y(), dir.x()));
}

}  // namespace

Pose EvaluatePath(const PathModel& path, const Pose& start, double t) {
  switch (path.kind) {
    case PathKind::kNone:
      return start;
    case PathKind::kWaypoints: {
      const auto& w = path.waypoints;
      if (w.empty()) return start;
      if (w.size() == 1) return {w.front().p_W, start.q_WB};
      const size_t k = SegmentOf(w, t);
      const Eigen::Quaterniond q =
          path.orient_along_path ? Heading(w[k + 1].p_W - w[k].p_W, start.q_WB) : start.q_WB;
      if (t <= w.front().time) return {w.front().p_W, q};
      if (t >= w.back().time) return {w.back().p_W, q};
      const double s = (t - w[k].time) / (w[k + 1].time - w[k].time);
      return {(1 - s) * w[k].p_W + s * w[k + 1].p_W, q};
    }
    case PathKind::kConstantVelocity: {
      const double tau = std::max(0.0, t - path.start_time);
      Pose p{start.p_W + path.velocity_W * tau, start.q_WB};
      const double w = path.angular_velocity_W.norm();
      if (path.orient_along_path) {
        p.q_WB = Heading(path.velocity_W, start.q_WB);
      } else if (w > 0) {
        p.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(w * tau, path.angular_velocity_W / w)) *
                 start.q_WB;
      }
      return p;
    }
    case PathKind::kCircle: {
      const double tau = std::max(0.0, t - path.start_time);
      const double angle = path.phase + path.angular_speed * tau;
      Pose p;
      p.p_W = path.center_W + path.radius * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      const double heading = angle + (path.angular_speed >= 0 ? M_PI / 2 : -M_PI / 2);
      p.q_WB = path.orient_along_path ? YawRotation(heading) : start.q_WB;
      return p;
    }
  }
  return start;
}

Eigen::Vector3d PathVelocity(const PathModel& path, const Pose& start, double t) {
  (void)start;
  switch (path.kind) {
    case PathKind::kNone:
      return Eigen::Vector3d::Zero();
    case PathKind::kWaypoints: {
      const auto& w = path.waypoints;
      if (w.size() < 2 || t < w.front().time || t >= w.back().time) return Eigen::Vector3d::Zero();
      const size_t k = SegmentOf(w, t);
      return (w[k + 1].p_W - w[k].p_W) / (w[k + 1].time - w[k].time);
    }
    case PathKind::kConstantVelocity:
      return t >= path.start_time ? path.velocity_W : Eigen::Vector3d::Zero();
    case PathKind::kCircle: {
      if (t < path.start_time) return Eigen::Vector3d::Zero();
      const double angle = path.phase + path.angular_speed * (t - path.start_time);
      return path.radius * path.angular_speed *
             Eigen::Vector3d(-std::sin(angle), std::cos(angle), 0.0);
    }
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d ActuationTorque(const std::vector<ActuationModel>& actuations,
                                double t,
                                const Eigen::Quaterniond& q_WB) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const auto& a : actuations) {
    if (a.kind == ActuationModel::Kind::kForce && t >= a.start_time && t < a.end_time) {
      total += a.force_in_body_frame ? Eigen::Vector3d(q_WB * a.torque) : a.torque;
    }
  }
  return total;
}

Eigen::Vector3d ActuationForce(const std::vector<ActuationModel>& actuations,
                               double t,
                               const Eigen::Quaterniond& q_WB,
                               const Eigen::Vector3d& v_W) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const auto& a : actuations) {
    if (t < a.start_time || t >= a.end_time) continue;
    if (a.kind == ActuationModel::Kind::kForce) {
      total += a.force_in_body_frame ? Eigen::Vector3d(q_WB * a.force) : a.force;
    } else {
      // Proportional velocity controller with a force limit (a thruster's saturation).
      Eigen::Vector3d f = a.gain * (a.velocity_W - v_W);
      const double n = f.norm();
      if (a.max_force > 0 && n > a.max_force) f *= a.max_force / n;
      total += f;
    }
  }
  return total;
}

}  // namespace shoal::engine
