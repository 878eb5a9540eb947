#include "formsim/core/bias_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace formsim {
namespace {

// Whether n doubles hold the same bits (not operator==: +0 and -0, NaN), as 64-bit words: a
// loop the compiler unrolls, where memcmp was a library call on every step of every filter.
bool SameWords(const double* a, const double* b, int n) {
  bool same = true;
  for (int i = 0; i < n; ++i) {
    std::uint64_t x, y;
    std::memcpy(&x, a + i, sizeof(x));
    std::memcpy(&y, b + i, sizeof(y));
    same = same && x == y;
  }
  return same;
}

}  // namespace

const ParamTable<BiasFilterParams>& BiasFilterParamTable() {
  using B = BiasFilterParams;
  // clang-format off
  static const ParamTable<B> table = {
    {"model", EnumOf<&B::axes>(), "", ParamRange::OneOf({"shared_axes", "per_axis"}), "shared_axes: one bias on both axes (the report's); per_axis: one per axis"},
    {"fuse_every", &B::fuse_every, "steps", ParamRange::Integers(1, 1e6), "fuse a position measurement every this many steps"},
    // Bounds: a standard deviation of 1 km (positions) or 1 km/s (bias) at the start, of 100 m/s
    // on the command and 1 km on the measurement; far beyond any vehicle, finite for the filter.
    {"initial_covariance_diag", &B::initial_covariance_diag, "m^2, (m/s)^2", ParamRange::PositiveDiagonal(1e6), "diagonal of P(0), eq. 4: [p_N, p_E, b] (per_axis: [p_N, p_E, b_N, b_E] or 3 entries)"},
    {"input_covariance_diag", &B::input_covariance_diag, "(m/s)^2", ParamRange::PositiveDiagonal(1e4), "Q, eq. 6: the command's noise per axis"},
    {"measurement_covariance_diag", &B::measurement_covariance_diag, "m^2", ParamRange::PositiveDiagonal(1e6), "P_ym, eq. 7: the position measurement's noise per axis"},
    {"bias_process_noise_psd", &B::bias_process_noise_psd, "(m/s)^2/s", ParamRange::Closed(0.0, 100.0), "random-walk PSD of the modelled bias (0: the report's filter)"},
  };
  // clang-format on
  return table;
}

void BiasFilterParams::Validate() const {
  ThrowIfInvalidParam(BiasFilterParamTable(), *this, "estimator");
  const bool size_ok = axes == BiasAxes::kShared
                           ? initial_covariance_diag.size() == 3
                           : (initial_covariance_diag.size() == 3 || initial_covariance_diag.size() == 4);
  if (!size_ok) {
    throw std::invalid_argument(
        std::string("estimator.initial_covariance_diag needs ") +
        (axes == BiasAxes::kShared ? "3 entries [p_N, p_E, b]" : "3 or 4 entries [p_N, p_E, b_N, b_E]") +
        ", got " + std::to_string(initial_covariance_diag.size()));
  }
}

template <int NB>
BiasKalmanFilter<NB>::BiasKalmanFilter(const BiasFilterParams& params) {
  params.Validate();
  Eigen::Matrix<double, kStateDim, 1> diag;
  const Eigen::VectorXd& d = params.initial_covariance_diag;
  diag(0) = d(0);
  diag(1) = d(1);
  for (int i = 0; i < NB; ++i) diag(2 + i) = d(d.size() == kStateDim ? 2 + i : 2);
  P0_ = diag.asDiagonal();
  Q_ = params.input_covariance_diag.asDiagonal();
  R_ = params.measurement_covariance_diag.asDiagonal();
  bias_psd_ = params.bias_process_noise_psd;
  P_ = P0_;
}

template <int NB>
void BiasKalmanFilter<NB>::Reset(const Vector2d& initial_position_ne_m) {
  q_.setZero();
  q_.template head<2>() = initial_position_ne_m;
  P_ = P0_;
  fusions_rejected_ = 0;
}

template <int NB>
void BiasKalmanFilter<NB>::Predict(const Vector2d& u_ne_mps, double dt_s) {
  PredictState(u_ne_mps, dt_s);
  PredictCovariance(dt_s);
}

template <int NB>
typename BiasKalmanFilter<NB>::Covariance BiasKalmanFilter<NB>::Transition(double dt_s) {
  Covariance F = Covariance::Identity();
  if constexpr (NB == 1) {
    F(0, 2) = dt_s;  // eq. 3: the one bias drives both axes
    F(1, 2) = dt_s;
  } else {
    F(0, 2) = dt_s;
    F(1, 3) = dt_s;
  }
  return F;
}

template <int NB>
typename BiasKalmanFilter<NB>::InputMatrix BiasKalmanFilter<NB>::Input(double dt_s) {
  InputMatrix G = InputMatrix::Zero();
  G(0, 0) = dt_s;
  G(1, 1) = dt_s;
  return G;
}

// Eq. 2. For the shared model, the products F q + G u written out term by term, in the order
// in which Eigen sums them (j = 0, 1, 2 for F q, then 0, 1 for G u) and with its multiplications
// by the exact zeros of F and G kept (0 x can be -0 or NaN), so that the bits are the same;
// BiasFilterTest.SharedStatePredictionEqualsTheMatrixProducts compares the two.
template <int NB>
void BiasKalmanFilter<NB>::PredictState(const Vector2d& u_ne_mps, double dt_s) {
  if constexpr (NB == 1) {
    const double pn = q_(0), pe = q_(1), b = q_(2);
    const double un = u_ne_mps(0), ue = u_ne_mps(1);
    q_(0) = ((pn + 0.0 * pe) + dt_s * b) + (dt_s * un + 0.0 * ue);
    q_(1) = ((0.0 * pn + pe) + dt_s * b) + (0.0 * un + dt_s * ue);
    q_(2) = ((0.0 * pn + 0.0 * pe) + b) + (0.0 * un + 0.0 * ue);
  } else {
    const Covariance F = Transition(dt_s);
    const InputMatrix G = Input(dt_s);
    q_ = F * q_ + G * u_ne_mps;
  }
}

// Eq. 5. G Q G^T depends on dt alone: it is formed once per dt (the products, as Eigen forms them),
// and added coefficient by coefficient, as in the expression F P F^T + G Q G^T. For the shared
// model, F P F^T is written out term by term in the order in which Eigen sums the products
// (F P first, then (F P) F^T, each coefficient over l = 0, 1, 2), with the multiplications by the
// exact zeros of F kept (0 x is -0 for a negative x and NaN for an infinite one) and those by its
// ones dropped (1 x is x): the same bits as the general products for every P, without 3x3
// products (BiasFilterTest.SharedCovariancePredictionEqualsTheMatrixProducts compares them).
template <int NB>
void BiasKalmanFilter<NB>::PredictCovariance(double dt_s) {
  if (!SameWords(&dt_s, &gqg_dt_s_, 1)) {
    const InputMatrix G = Input(dt_s);
    gqg_ = G * Q_ * G.transpose();
    gqg_dt_s_ = dt_s;
  }
  if constexpr (NB == 1) {
    const double dt = dt_s;
    const double* P = P_.data();  // column-major: P[i + 3 j] = P(i, j)
    double A[9];                  // F P, same layout
    for (int j = 0; j < 3; ++j) {
      const double p0 = P[3 * j], p1 = P[3 * j + 1], p2 = P[3 * j + 2];
      A[3 * j] = (p0 + 0.0 * p1) + dt * p2;
      A[3 * j + 1] = (0.0 * p0 + p1) + dt * p2;
      A[3 * j + 2] = (0.0 * p0 + 0.0 * p1) + p2;
    }
    const double* C = gqg_.data();
    double* out = P_.data();
    for (int i = 0; i < 3; ++i) {  // (F P) F^T + G Q G^T, row i
      const double a0 = A[i], a1 = A[i + 3], a2 = A[i + 6];
      out[i] = ((a0 + a1 * 0.0) + a2 * dt) + C[i];
      out[i + 3] = ((a0 * 0.0 + a1) + a2 * dt) + C[i + 3];
      out[i + 6] = ((a0 * 0.0 + a1 * 0.0) + a2) + C[i + 6];
    }
  } else {
    const Covariance F = Transition(dt_s);
    P_ = F * P_ * F.transpose() + gqg_;
  }
  if (bias_psd_ > 0.0) {
    P_.template bottomRightCorner<NB, NB>().diagonal().array() += bias_psd_ * dt_s;
  }
}

template <int NB>
bool BiasKalmanFilter<NB>::SameModel(const BiasKalmanFilter& o) const {
  return SameWords(Q_.data(), o.Q_.data(), 4) && SameWords(R_.data(), o.R_.data(), 4) &&
         SameWords(&bias_psd_, &o.bias_psd_, 1);
}

template <int NB>
typename BiasKalmanFilter<NB>::Gain BiasKalmanFilter<NB>::ComputeGain() const {
  Gain g;
  // H = [I2 0] (eq. 9): the filter observes the position part of its state.
  const Eigen::Matrix2d S = P_.template topLeftCorner<2, 2>() + R_;      // P_y + P_ym, eqs. 10-11
  const Eigen::Matrix<double, kStateDim, 2> PHt = P_.template leftCols<2>();
  g.S_ldlt.compute(S);
  // eq. 11, K = P H^T S^-1, one row at a time: a vector right-hand side takes Eigen's small
  // fixed-size path (a matrix one its blocked solver), with the same operations per column.
  for (int r = 0; r < kStateDim; ++r) {
    g.K.row(r) = g.S_ldlt.solve(PHt.row(r).transpose()).transpose();
  }
  g.P_f = P_ - g.K * PHt.transpose();                                    // eq. 13: P - K H P
  g.P_f = 0.5 * (g.P_f + g.P_f.transpose());
  const Eigen::LLT<Covariance> llt(g.P_f);
  g.positive_definite = llt.info() == Eigen::Success;
  return g;
}

template <int NB>
FusionResult BiasKalmanFilter<NB>::Fuse(const Vector2d& measured_position_ne_m) {
  return FuseWith(ComputeGain(), measured_position_ne_m);
}

template <int NB>
FusionResult BiasKalmanFilter<NB>::FuseWith(const Gain& g, const Vector2d& measured_position_ne_m) {
  FusionResult result;
  result.innovation_ne_m = measured_position_ne_m - q_.template head<2>();
  result.nis = result.innovation_ne_m.dot(g.S_ldlt.solve(result.innovation_ne_m));
  const State q_f = q_ + g.K * result.innovation_ne_m;                   // eq. 12
  result.accepted = g.positive_definite && q_f.allFinite();
  if (result.accepted) {
    q_ = q_f;
    P_ = g.P_f;
  } else {
    ++fusions_rejected_;
  }
  return result;
}

template <int NB>
Vector2d BiasKalmanFilter<NB>::bias_ne_mps() const {
  if constexpr (NB == 1) {
    return Vector2d(q_(2), q_(2));
  } else {
    return q_.template tail<2>();
  }
}

template <int NB>
double BiasKalmanFilter<NB>::bias_error_sigma_mps() const {
  if constexpr (NB == 1) {
    return std::sqrt(2.0 * std::max(P_(2, 2), 0.0));
  } else {
    const Eigen::Matrix2d B = P_.template bottomRightCorner<2, 2>();
    // Largest eigenvalue of a symmetric 2 x 2 matrix in closed form.
    const double mean = 0.5 * (B(0, 0) + B(1, 1));
    const double half_diff = 0.5 * (B(0, 0) - B(1, 1));
    const double lambda = mean + std::sqrt(half_diff * half_diff + B(0, 1) * B(0, 1));
    return std::sqrt(std::max(lambda, 0.0));
  }
}

template <int NB>
BiasKalmanFilter<NB>::NeesFactor::NeesFactor(const Covariance& P) {
  // Column by column: L_jj = sqrt(P_jj - sum_k<j L_jk^2), L_ij = (P_ij - sum_k<j L_ik L_jk) / L_jj.
  constexpr int n = kStateDim;
  for (int j = 0; j < n; ++j) {
    double d = P(j, j);
    for (int k = 0; k < j; ++k) d -= L_(j, k) * L_(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) {
      ldlt_.emplace(P);
      return;
    }
    const double inv = 1.0 / std::sqrt(d);
    L_(j, j) = inv;
    for (int i = j + 1; i < n; ++i) {
      double s = P(i, j);
      for (int k = 0; k < j; ++k) s -= L_(i, k) * L_(j, k);
      L_(i, j) = s * inv;
    }
  }
}

template <int NB>
double BiasKalmanFilter<NB>::NeesFactor::Nees(const State& err) const {
  if (ldlt_) return err.dot(ldlt_->solve(err));
  // y = L^-1 err by forward substitution; the NEES is |y|^2.
  double y[kStateDim];
  double sum = 0.0;
  for (int i = 0; i < kStateDim; ++i) {
    double s = err(i);
    for (int k = 0; k < i; ++k) s -= L_(i, k) * y[k];
    y[i] = s * L_(i, i);
    sum += y[i] * y[i];
  }
  return sum;
}

template <int NB>
double BiasKalmanFilter<NB>::Nees(const Vector2d& true_position_ne_m,
                                  const Vector2d& true_bias_ne_mps) const {
  return NeesWith(NeesFactor(P_), true_position_ne_m, true_bias_ne_mps);
}

template <int NB>
double BiasKalmanFilter<NB>::NeesWith(const NeesFactor& P_factor,
                                      const Vector2d& true_position_ne_m,
                                      const Vector2d& true_bias_ne_mps) const {
  State truth;
  truth.template head<2>() = true_position_ne_m;
  if constexpr (NB == 1) {
    truth(2) = true_bias_ne_mps.mean();
  } else {
    truth.template tail<2>() = true_bias_ne_mps;
  }
  return P_factor.Nees(q_ - truth);
}

template class BiasKalmanFilter<1>;
template class BiasKalmanFilter<2>;

namespace {
std::variant<BiasKalmanFilter<1>, BiasKalmanFilter<2>> MakeFilter(const BiasFilterParams& p) {
  if (p.axes == BiasAxes::kShared) return BiasKalmanFilter<1>(p);
  return BiasKalmanFilter<2>(p);
}
}  // namespace

BiasFilter::BiasFilter(const BiasFilterParams& params) : filter_(MakeFilter(params)) {}

void BiasFilter::Reset(const Vector2d& p) {
  std::visit([&](auto& f) { f.Reset(p); }, filter_);
}
void BiasFilter::Predict(const Vector2d& u, double dt_s) {
  std::visit([&](auto& f) { f.Predict(u, dt_s); }, filter_);
}
FusionResult BiasFilter::Fuse(const Vector2d& y) {
  return std::visit([&](auto& f) { return f.Fuse(y); }, filter_);
}
Vector2d BiasFilter::bias_ne_mps() const {
  return std::visit([](const auto& f) { return f.bias_ne_mps(); }, filter_);
}
double BiasFilter::bias_error_sigma_mps() const {
  return std::visit([](const auto& f) { return f.bias_error_sigma_mps(); }, filter_);
}
Vector2d BiasFilter::position_ne_m() const {
  return std::visit([](const auto& f) { return f.position_ne_m(); }, filter_);
}
int BiasFilter::fusions_rejected() const {
  return std::visit([](const auto& f) { return f.fusions_rejected(); }, filter_);
}
double BiasFilter::Nees(const Vector2d& p, const Vector2d& b) const {
  return std::visit([&](const auto& f) { return f.Nees(p, b); }, filter_);
}
BiasFilterBank::BiasFilterBank(std::vector<BiasFilter> filters) : filters_(std::move(filters)) {
  FindSharing();
}

void BiasFilterBank::FindSharing() {
  shares_lead_.assign(filters_.size(), 0);
  if (filters_.empty()) return;
  std::visit(
      [&](const auto& lead) {
        using Filter = std::decay_t<decltype(lead)>;
        for (size_t i = 1; i < filters_.size(); ++i) {
          const Filter* f = std::get_if<Filter>(&filters_[i].filter_);
          shares_lead_[i] = f != nullptr && f->SameModel(lead) &&
                            SameWords(f->covariance().data(), lead.covariance().data(),
                                      Filter::Covariance::SizeAtCompileTime);
        }
      },
      filters_[0].filter_);
}

int BiasFilterBank::sharing_count() const {
  if (filters_.empty()) return 0;
  int count = 1;
  for (size_t i = 1; i < shares_lead_.size(); ++i) count += shares_lead_[i];
  return count;
}

void BiasFilterBank::Reset(const TeamMatrix& initial_positions_ne_m) {
  for (size_t i = 0; i < filters_.size(); ++i) {
    filters_[i].Reset(initial_positions_ne_m.row(static_cast<Eigen::Index>(i)).transpose());
  }
  FindSharing();
}

// The rows of an N x 2 matrix are read from its column-major storage (North column, then East).
void BiasFilterBank::Predict(const TeamMatrix& u_ne_mps, double dt_s) {
  if (filters_.empty()) return;
  const Eigen::Index n = u_ne_mps.rows();
  const double* u = u_ne_mps.data();
  std::visit(
      [&](auto& lead) {
        using Filter = std::decay_t<decltype(lead)>;
        lead.Predict(Vector2d(u[0], u[n]), dt_s);
        for (size_t i = 1; i < filters_.size(); ++i) {
          const Vector2d ui(u[i], u[static_cast<Eigen::Index>(i) + n]);
          if (shares_lead_[i] != 0) {
            Filter* f = std::get_if<Filter>(&filters_[i].filter_);
            f->PredictState(ui, dt_s);
            f->set_covariance(lead.covariance());
          } else {
            filters_[i].Predict(ui, dt_s);
          }
        }
      },
      filters_[0].filter_);
}

void BiasFilterBank::Fuse(const TeamMatrix& measured_positions_ne_m,
                          std::vector<double>& nis_out) {
  nis_out.resize(filters_.size());
  if (filters_.empty()) return;
  const Eigen::Index n = measured_positions_ne_m.rows();
  const double* y = measured_positions_ne_m.data();
  std::visit(
      [&](auto& lead) {
        using Filter = std::decay_t<decltype(lead)>;
        const typename Filter::Gain gain = lead.ComputeGain();
        const FusionResult first = lead.FuseWith(gain, Vector2d(y[0], y[n]));
        nis_out[0] = first.nis;
        for (size_t i = 1; i < filters_.size(); ++i) {
          const Vector2d yi(y[i], y[static_cast<Eigen::Index>(i) + n]);
          if (shares_lead_[i] != 0) {
            const FusionResult r = std::get_if<Filter>(&filters_[i].filter_)->FuseWith(gain, yi);
            nis_out[i] = r.nis;
            // One took P_f and the other kept P: their P differ from now on.
            if (r.accepted != first.accepted) shares_lead_[i] = 0;
          } else {
            nis_out[i] = filters_[i].Fuse(yi).nis;
          }
        }
      },
      filters_[0].filter_);
}

void BiasFilterBank::Nees(const TeamMatrix& true_positions_ne_m,
                          const TeamMatrix& true_biases_ne_mps,
                          std::vector<double>& nees_out) const {
  nees_out.resize(filters_.size());
  if (filters_.empty()) return;
  const auto row = [](const TeamMatrix& m, size_t i) {
    return Vector2d(m(static_cast<Eigen::Index>(i), 0), m(static_cast<Eigen::Index>(i), 1));
  };
  std::visit(
      [&](const auto& lead) {
        using Filter = std::decay_t<decltype(lead)>;
        const typename Filter::NeesFactor factor(lead.covariance());
        for (size_t i = 0; i < filters_.size(); ++i) {
          const Vector2d p = row(true_positions_ne_m, i);
          const Vector2d b = row(true_biases_ne_mps, i);
          if (i == 0 || shares_lead_[i] != 0) {
            nees_out[i] = std::get_if<Filter>(&filters_[i].filter_)->NeesWith(factor, p, b);
          } else {
            nees_out[i] = filters_[i].Nees(p, b);
          }
        }
      },
      filters_[0].filter_);
}

int BiasFilter::state_dim() const {
  return std::visit([](const auto& f) { return std::decay_t<decltype(f)>::kStateDim; }, filter_);
}

}  // namespace formsim
