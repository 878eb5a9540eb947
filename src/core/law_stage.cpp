#include "formsim/core/law_stage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "formsim/core/rigidity.hpp"

namespace formsim {

namespace {

std::string DescribeMissing(const RigidityReport& report) {
  std::string text = "rank " + std::to_string(report.rank) + " of the required " +
                     std::to_string(report.required) + " (2N - 3); adding the edges";
  for (const auto& [i, j] : report.missing_edges) {
    text += " [" + std::to_string(i + 1) + ", " + std::to_string(j + 1) + "]";
  }
  return text + " would make it rigid";
}

}  // namespace

FormationLawStage::FormationLawStage(const ConsensusController& controller, FormationLawKind law,
                                     std::optional<ReferenceMotionParams> motion, double dt_s)
    : controller_(controller), law_(law), motion_(std::move(motion)), dt_s_(dt_s) {
  const Graph& graph = controller_.graph();
  const TeamMatrix& delta = controller_.formation().displacements_ne_m();
  const TeamMatrix& target = controller_.formation().reference_positions_ne_m();
  const int n = graph.vehicle_count();
  target_distances_m_ = TargetDistances(delta);
  if (law_ != FormationLawKind::kDisplacement) {
    for (int e = 0; e < graph.edge_count(); ++e) {
      if (!(target_distances_m_[static_cast<size_t>(e)] > 0.0)) {
        throw std::invalid_argument("formation.displacements_ne_m has an edge of zero length (edge " +
                                    std::to_string(e + 1) + "); the " + ToString(law_) +
                                    " law needs a direction and a length on every edge");
      }
    }
    const RigidityReport report = law_ == FormationLawKind::kDistance
                                      ? CheckDistanceRigidity(graph, target)
                                      : CheckBearingRigidity(graph, target);
    if (!report.rigid()) {
      throw std::invalid_argument(std::string("controller.law ") + ToString(law_) +
                                  " needs an infinitesimally " +
                                  (law_ == FormationLawKind::kBearing ? "bearing " : "distance ") +
                                  "rigid framework at the target; the " +
                                  (law_ == FormationLawKind::kBearing ? "bearing" : "distance") +
                                  " rigidity matrix has " + DescribeMissing(report));
    }
  }
  if (motion_) {
    motion_->Validate(n);
    if (!(dt_s > 0.0)) throw std::invalid_argument("dt_s must be > 0 with formation.motion");
    omega_rad_per_s_ = motion_->rotation_deg_per_s * M_PI / 180.0;
    if (omega_rad_per_s_ != 0.0 && law_ != FormationLawKind::kDisplacement) {
      throw std::invalid_argument(
          std::string("formation.motion.rotation_deg_per_s is flown by the displacement law only (the ") +
          ToString(law_) + " law leaves the formation's orientation free)");
    }
    if (omega_rad_per_s_ != 0.0 && !motion_->leaders.empty()) {
      throw std::invalid_argument(
          "formation.motion.rotation_deg_per_s needs every vehicle informed (no leaders)");
    }
    path_.emplace(*motion_);
    if (!motion_->leaders.empty()) {
      estimator_.emplace(graph, motion_->leaders, motion_->estimator_gain_per_s, dt_s);
    }
  }
  centred_target_ne_m_ = target.rowwise() - target.colwise().mean();
  Reset();
}

void FormationLawStage::Reset() {
  const int n = controller_.graph().vehicle_count();
  t0_s_.reset();
  start_ne_m_.setZero();
  reference_position_ne_m_ = path_ && !motion_->waypoints_ne_m.empty() ? motion_->waypoints_ne_m.front()
                                                                     : Vector2d::Zero();
  reference_velocity_ne_mps_.setZero();
  centroid_error_ne_m_.setZero();
  max_centroid_error_m_ = 0.0;
  informed_velocity_ne_mps_ = TeamMatrix::Zero(n, 2);
  deltas_now_ne_m_ = controller_.formation().displacements_ne_m();
  if (estimator_) estimator_->Reset();
  shape_error_m_ = 0.0;
}

const TeamMatrix& FormationLawStage::velocity_estimates_ne_mps() const {
  return informed_velocity_ne_mps_;
}

void FormationLawStage::Command(double t_s, const TeamMatrix& y, bool all_engaged,
                                Network* network, TeamMatrix& edge_errors, TeamMatrix& u) {
  const Graph& graph = controller_.graph();
  const int n = graph.vehicle_count();
  const TeamMatrix& delta = controller_.formation().displacements_ne_m();
  const Vector2d centroid = y.colwise().mean().transpose();
  // 1. The motion clock.
  if (motion_ && !t0_s_ && all_engaged) {
    t0_s_ = t_s;
    start_ne_m_ = centroid;
  }
  const double s = t0_s_ ? t_s - *t0_s_ : 0.0;
  // 2. The target now.
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  if (omega_rad_per_s_ != 0.0) {
    const double c = std::cos(omega_rad_per_s_ * s), sn = std::sin(omega_rad_per_s_ * s);
    rotation << c, -sn, sn, c;  // North towards East: clockwise seen from above
    deltas_now_ne_m_ = delta * rotation.transpose();
  }
  const TeamMatrix& deltas = omega_rad_per_s_ != 0.0 ? deltas_now_ne_m_ : delta;
  controller_.EdgeErrors(y, edge_errors);
  if (omega_rad_per_s_ != 0.0) edge_errors += delta - deltas;  // B^T y - delta(s)
  // 3. What each endpoint knows.
  if (network) {
    network->Step(y, deltas);
    z_head_ne_m_ = network->head_errors_ne_m() + deltas;
    z_tail_ne_m_ = network->tail_errors_ne_m() + deltas;
  } else {
    z_head_ne_m_ = edge_errors + deltas;
    z_tail_ne_m_ = z_head_ne_m_;
  }
  // 4. The law.
  const double k = controller_.params().gain_per_s;
  switch (law_) {
    case FormationLawKind::kDisplacement:
      if (network) {
        u = controller_.CommandFromEndpointErrors(network->head_errors_ne_m(),
                                                  network->tail_errors_ne_m());
      } else {
        controller_.CommandFromErrors(edge_errors, u);
      }
      break;
    case FormationLawKind::kDistance:
      DistanceLawCommand(graph, target_distances_m_, z_head_ne_m_, z_tail_ne_m_, k, u);
      break;
    case FormationLawKind::kBearing:
      BearingLawCommand(graph, deltas, z_head_ne_m_, z_tail_ne_m_, k, u);
      break;
  }
  // 5. Feed-forward.
  if (path_) {
    reference_velocity_ne_mps_ = t0_s_ ? path_->Velocity(s) : Vector2d::Zero();
    reference_position_ne_m_ = path_->Position(s, t0_s_ ? start_ne_m_ : centroid);
    if (t0_s_) {
      if (estimator_) {
        estimator_->Step(reference_velocity_ne_mps_, dt_s_);
        informed_velocity_ne_mps_ = estimator_->estimates_ne_mps();
      } else {
        informed_velocity_ne_mps_.rowwise() = reference_velocity_ne_mps_.transpose();
      }
      u += informed_velocity_ne_mps_;
      if (omega_rad_per_s_ != 0.0) {
        Eigen::Matrix2d j;
        j << 0.0, -1.0, 1.0, 0.0;
        u += omega_rad_per_s_ * centred_target_ne_m_ * (j * rotation).transpose();
      }
      if (motion_->path_gain_per_s > 0.0) {
        const Vector2d pull = motion_->path_gain_per_s * (reference_position_ne_m_ - centroid);
        for (int i = 0; i < n; ++i) {
          if (!estimator_ || estimator_->is_leader(i)) u.row(i) += pull.transpose();
        }
      }
      centroid_error_ne_m_ = centroid - reference_position_ne_m_;
      max_centroid_error_m_ = std::max(max_centroid_error_m_, centroid_error_ne_m_.norm());
    }
  }
  // Error measures.
  ComputeLawErrors(graph, deltas, y, errors_);
  shape_error_m_ = ShapeErrorM(y, controller_.formation().reference_positions_ne_m());
}

}  // namespace formsim
