#pragma once
/// @file
/// The report's Kalman filter for a vehicle's velocity-command bias (section II.A, eqs. 2-13).

#include <limits>
#include <optional>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Which bias the filter estimates.
enum class BiasAxes {
  kShared,   ///< one scalar bias added to both axes: state [p_N, p_E, b] (the report's model)
  kPerAxis,  ///< one bias per axis: state [p_N, p_E, b_N, b_E]
};

/// Parameters of the bias filter. Units: positions m, velocities m/s.
struct BiasFilterParams {
  BiasAxes axes = BiasAxes::kShared;
  int fuse_every = 10;  ///< fuse a position measurement every this many steps (report: 10)
  /// Diagonal of P(0), eq. 4: [p_N (m^2), p_E (m^2), b ((m/s)^2)]; per-axis takes 3 entries (the
  /// third for both biases) or 4 ([p_N, p_E, b_N, b_E]).
  Eigen::VectorXd initial_covariance_diag = Eigen::Vector3d(1.0, 1.0, 1.0);
  Vector2d input_covariance_diag{1e-4, 1e-4};        ///< Q, eq. 6 ((m/s)^2)
  Vector2d measurement_covariance_diag{1e-4, 1e-4};  ///< P_ym, eq. 7 (m^2)
  /// Power spectral density of a random-walk bias ((m/s)^2/s). 0 is the report's filter, whose
  /// bias variance only shrinks; > 0 lets the filter follow a drifting bias (at the cost of noise).
  double bias_process_noise_psd = 0.0;

  /// @throws std::invalid_argument naming the parameter (as its scenario key) when out of range
  ///         (BiasFilterParamTable()) or when initial_covariance_diag has the wrong size.
  void Validate() const;
};

/// The keys of the scenario's `estimator:` block that fill BiasFilterParams: each member's unit,
/// range and doc (the block's `compensate` is TeamParamTable()'s).
const ParamTable<BiasFilterParams>& BiasFilterParamTable();

/// Outcome of one measurement fusion.
struct FusionResult {
  bool accepted = false;     ///< false when P_f was not positive definite (eq. 13 rejected)
  Vector2d innovation_ne_m;  ///< y_m - H q_hat
  double nis = 0.0;          ///< normalised innovation squared, innovation^T S^-1 innovation
};

/// Kalman filter with state q = [p_N, p_E, b...]: NB = 1 (shared bias) or 2 (per-axis).
///
/// Prediction (eqs. 2, 5): q <- F q + G u, P <- F P F^T + G Q G^T (+ bias process noise), with
/// F = [I2, dt*S; 0, I_NB] (S maps the bias onto both axes), G = [dt*I2; 0].
/// Fusion (eqs. 8-13): S = H P H^T + P_ym, K = P H^T S^-1, q_f = q + K (y_m - H q),
/// P_f = P - K H P; the fused pair replaces the predicted one only if P_f is positive definite.
/// P_f is stored symmetrised (0.5 (P_f + P_f^T)) so that rounding cannot make it drift asymmetric
/// over long runs; the report does not say, and the difference is at rounding level.
template <int NB>
class BiasKalmanFilter {
  static_assert(NB == 1 || NB == 2, "the bias is shared (1) or per axis (2)");

 public:
  static constexpr int kStateDim = 2 + NB;
  using State = Eigen::Matrix<double, kStateDim, 1>;
  using Covariance = Eigen::Matrix<double, kStateDim, kStateDim>;

  /// @throws std::invalid_argument if @p params fail Validate().
  explicit BiasKalmanFilter(const BiasFilterParams& params);

  /// Sets q = [p0, 0] and P = P(0) (eq. 4); clears the rejection count.
  void Reset(const Vector2d& initial_position_ne_m);

  /// Prediction with the command u actually sent to the vehicle (before its bias acts).
  void Predict(const Vector2d& u_ne_mps, double dt_s);
  /// Predict()'s two halves: eq. 2 (the state, which depends on u) and eq. 5 (P, which does not).
  void PredictState(const Vector2d& u_ne_mps, double dt_s);
  void PredictCovariance(double dt_s);

  /// Fusion with a measured absolute position.
  FusionResult Fuse(const Vector2d& measured_position_ne_m);

  /// What a fusion computes from P and R alone (eqs. 10, 11, 13 and the positive-definiteness
  /// test of P_f): the same for every filter whose P and parameters are the same.
  struct Gain {
    Eigen::LDLT<Eigen::Matrix2d> S_ldlt;
    Eigen::Matrix<double, kStateDim, 2> K;
    Covariance P_f;
    bool positive_definite = false;
  };
  Gain ComputeGain() const;
  /// Fuse() with a gain from ComputeGain() of this filter's P (or of a filter with the same P
  /// and parameters): the same result, to the bit.
  FusionResult FuseWith(const Gain& gain, const Vector2d& measured_position_ne_m);

  /// Bias estimate as a North/East vector (both components equal for the shared model).
  Vector2d bias_ne_mps() const;
  /// Standard deviation of the bias error along its worst North/East direction (m/s): the square
  /// root of the largest eigenvalue of the bias vector's covariance (shared model: 2 P_bb, the
  /// error [e, e] having |.| = sqrt(2) |e|).
  double bias_error_sigma_mps() const;
  Vector2d position_ne_m() const { return q_.template head<2>(); }
  const State& state() const { return q_; }
  const Covariance& covariance() const { return P_; }
  /// Replaces P (to restore a saved filter, or to probe the positive-definiteness check).
  void set_covariance(const Covariance& P) { P_ = P; }
  int fusions_rejected() const { return fusions_rejected_; }
  /// Whether @p other has the same Q, R and bias noise, bit for bit (then the same P evolves the
  /// same way in both).
  bool SameModel(const BiasKalmanFilter& other) const;

  /// What the NEES needs of P, factorised once for every filter that has that P: e^T P^-1 e is
  /// |L^-1 e|^2 with P = L L^T (Cholesky, written out for the 3 or 4 states). A P that is not
  /// positive definite (one set by hand, say, or not finite) takes Eigen's pivoting LDLT instead,
  /// which every P took before (at several times the cost).
  class NeesFactor {
   public:
    explicit NeesFactor(const Covariance& P);
    /// err^T P^-1 err.
    double Nees(const State& err) const;
    /// Whether the Cholesky factor is used (P positive definite), not the LDLT.
    bool cholesky() const { return !ldlt_.has_value(); }

   private:
    Covariance L_ = Covariance::Zero();  ///< lower triangle of L, with 1 / L_ii on the diagonal
    std::optional<Eigen::LDLT<Covariance>> ldlt_;  ///< only for a P not positive definite
  };

  /// Normalised estimation error squared against the true state (NEES); for the shared model the
  /// true bias is the mean of its two components.
  double Nees(const Vector2d& true_position_ne_m, const Vector2d& true_bias_ne_mps) const;
  /// Nees() with the factorisation of this filter's P (or of a filter with the same P).
  double NeesWith(const NeesFactor& P_factor, const Vector2d& true_position_ne_m,
                  const Vector2d& true_bias_ne_mps) const;

 private:
  using InputMatrix = Eigen::Matrix<double, kStateDim, 2>;
  static Covariance Transition(double dt_s);  ///< F of eq. 3
  static InputMatrix Input(double dt_s);      ///< G of eq. 2: the command's effect over dt

  Covariance P0_;
  Eigen::Matrix2d Q_;
  Eigen::Matrix2d R_;
  double bias_psd_;
  /// G Q G^T for the dt it was formed with (NaN: none yet); see PredictCovariance().
  Covariance gqg_ = Covariance::Zero();
  double gqg_dt_s_ = std::numeric_limits<double>::quiet_NaN();
  State q_ = State::Zero();
  Covariance P_ = Covariance::Identity();
  int fusions_rejected_ = 0;
};

/// A vehicle's bias filter of either model, chosen at run time by BiasFilterParams::axes.
class BiasFilter {
 public:
  explicit BiasFilter(const BiasFilterParams& params);

  void Reset(const Vector2d& initial_position_ne_m);
  void Predict(const Vector2d& u_ne_mps, double dt_s);
  FusionResult Fuse(const Vector2d& measured_position_ne_m);
  Vector2d bias_ne_mps() const;
  /// BiasKalmanFilter::bias_error_sigma_mps().
  double bias_error_sigma_mps() const;
  Vector2d position_ne_m() const;
  int fusions_rejected() const;
  double Nees(const Vector2d& true_position_ne_m, const Vector2d& true_bias_ne_mps) const;
  /// Dimension of the state (3 or 4): the expected value of the NEES.
  int state_dim() const;
  /// The trace of the state covariance P (its variances summed; m^2 and (m/s)^2 as they come);
  /// NaN or inf once one of them is.
  double covariance_trace() const {
    if (const auto* shared = std::get_if<0>(&filter_)) return shared->covariance().trace();
    return std::get_if<1>(&filter_)->covariance().trace();
  }

 private:
  friend class BiasFilterBank;
  std::variant<BiasKalmanFilter<1>, BiasKalmanFilter<2>> filter_;
};

/// A team's bias filters, filter i for vehicle i, predicted and fused together.
///
/// P evolves without the data, so filters of the same model (SameModel) whose P is, bit for bit,
/// the first filter's (the lead's) keep it so through every prediction, and through every fusion
/// that they and the lead both accept or both reject. The bank finds those filters when it is
/// built or reset (in a team built from one BiasFilterParams, all of them), and then computes P,
/// the gain and the factorisation of P once per step for all of them, where each filter's own
/// Predict() / Fuse() / Nees() would each compute it: the same bits, since the same operations
/// run on the same numbers. A filter drops out of the sharing at the first fusion whose outcome
/// differs from the lead's, and computes its own from then on.
class BiasFilterBank {
 public:
  BiasFilterBank() = default;
  /// The filters as they are (their P may differ): the sharing is found by comparing bits.
  explicit BiasFilterBank(std::vector<BiasFilter> filters);

  /// Reset() of filter i at row i of @p initial_positions_ne_m; the sharing is found again.
  void Reset(const TeamMatrix& initial_positions_ne_m);
  /// Predict() of filter i with row i of @p u_ne_mps.
  void Predict(const TeamMatrix& u_ne_mps, double dt_s);
  /// Fuse() of filter i with row i of @p measured_positions_ne_m; its NIS goes to @p nis_out[i]
  /// (resized to the team).
  void Fuse(const TeamMatrix& measured_positions_ne_m, std::vector<double>& nis_out);
  /// Nees() of filter i against row i of the true positions and biases, into @p nees_out[i]
  /// (resized to the team).
  void Nees(const TeamMatrix& true_positions_ne_m, const TeamMatrix& true_biases_ne_mps,
            std::vector<double>& nees_out) const;

  size_t size() const { return filters_.size(); }
  const BiasFilter& operator[](size_t i) const { return filters_[i]; }
  /// How many filters (the lead included) use the lead's P now; size() while every fusion has
  /// gone the same way in a team of one model and P(0).
  int sharing_count() const;
  /// Whether filter @p i (>= 1) uses the lead's P now, bit for bit (then its P needs no check of
  /// its own).
  bool shares_lead(size_t i) const { return shares_lead_[i] != 0; }

 private:
  void FindSharing();

  std::vector<BiasFilter> filters_;
  std::vector<unsigned char> shares_lead_;  ///< filter i's P and model are the lead's (i >= 1)
};

}  // namespace formsim
