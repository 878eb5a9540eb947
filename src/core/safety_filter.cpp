#include "formsim/core/safety_filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "formsim/core/format.hpp"

namespace formsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSatisfiedTol = 1e-9;  // x scale: a row holds when n^T v - c <= this
constexpr double kActiveTol = 1e-8;     // x scale: a row is active when |n^T v - c| <= this
constexpr double kParallel = 1e-12;     // |sin| between unit normals below which lines are parallel
constexpr double kCoincident = 1e-9;    // x radius: centre distance below which p_ij has no direction

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Rows here are normalised: |a| = 1, b is then c (m/s). `shift` is added to every c.
// Incremental (Seidel-order, deterministic) projection of v_nom; false if the rows are empty.
bool ProjectNormalised(const Vector2d& v_nom, const HalfPlane* rows, int m, double shift,
                       double tol, Vector2d* v_out) {
  Vector2d v = v_nom;
  for (int k = 0; k < m; ++k) {
    const Vector2d& n = rows[k].a;
    const double c = rows[k].b + shift;
    if (n.dot(v) - c <= tol) continue;
    // The optimum of rows 0..k lies on row k's line: x0 + t d, x0 the foot of v_nom, so the
    // objective is |x - v_nom|^2 = dist^2 + t^2 and the best t is the one nearest 0.
    const Vector2d x0 = v_nom - (n.dot(v_nom) - c) * n;
    const Vector2d d(-n.y(), n.x());
    double lo = -kInf, hi = kInf;
    for (int l = 0; l < k; ++l) {
      const double num = rows[l].b + shift - rows[l].a.dot(x0);
      const double den = rows[l].a.dot(d);
      if (std::abs(den) <= kParallel) {
        if (num < -tol) return false;  // parallel and on the wrong side: empty
        continue;
      }
      const double t = num / den;
      if (den > 0.0) {
        hi = std::min(hi, t);
      } else {
        lo = std::max(lo, t);
      }
    }
    double t = 0.0;
    if (lo <= hi) {
      t = std::clamp(0.0, lo, hi);
    } else {
      // Empty interval, unless by rounding only: accept its midpoint if it holds to tolerance.
      t = 0.5 * (lo + hi);
      const Vector2d x = x0 + t * d;
      for (int l = 0; l < k; ++l) {
        if (rows[l].a.dot(x) - rows[l].b - shift > tol) return false;
      }
    }
    v = x0 + t * d;
  }
  *v_out = v;
  return true;
}

// s* = min_v max_k (n_k^T v - c_k) of an infeasible normalised set, from the LP dual
// max { -sum lambda_k c_k : lambda >= 0, sum lambda = 1, sum lambda_k n_k = 0 }, whose vertices
// have at most 3 non-zeros: antipodal pairs and triples of normals whose triangle holds the origin.
// -inf if no such support exists (then the set is not infeasible beyond tolerance).
double MinRelaxation(const HalfPlane* rows, int m) {
  double s = -kInf;
  for (int k = 0; k < m; ++k) {
    for (int l = k + 1; l < m; ++l) {
      const Vector2d& nk = rows[k].a;
      const Vector2d& nl = rows[l].a;
      if (std::abs(Cross(nk, nl)) <= kParallel && nk.dot(nl) < 0.0) {
        s = std::max(s, -0.5 * (rows[k].b + rows[l].b));
      }
      for (int q = l + 1; q < m; ++q) {
        const Vector2d& nq = rows[q].a;
        const double det = Cross(nl - nk, nq - nk);
        if (std::abs(det) <= kParallel) continue;
        const double ll = Cross(-nk, nq - nk) / det;
        const double lq = Cross(nl - nk, -nk) / det;
        const double lk = 1.0 - ll - lq;
        if (lk < 0.0 || ll < 0.0 || lq < 0.0) continue;
        s = std::max(s, -(lk * rows[k].b + ll * rows[l].b + lq * rows[q].b));
      }
    }
  }
  return s;
}

double Scale(const Vector2d& v_nom, const HalfPlane* rows, int m) {
  double scale = std::max({1.0, std::abs(v_nom.x()), std::abs(v_nom.y())});
  for (int k = 0; k < m; ++k) scale = std::max(scale, std::abs(rows[k].b));
  return scale;
}

int CountActive(const Vector2d& v, const HalfPlane* rows, int m, double shift, double tol) {
  int active = 0;
  for (int k = 0; k < m; ++k) {
    if (std::abs(rows[k].a.dot(v) - rows[k].b - shift) <= tol) ++active;
  }
  return active;
}

// The projection with its fallback on normalised rows; `impossible`: a dropped row (a = 0, b < 0)
// already makes the set empty.
ProjectionResult SolveNormalised(const Vector2d& v_nom, const HalfPlane* rows, int m,
                                 bool impossible) {
  ProjectionResult r;
  const double scale = Scale(v_nom, rows, m);
  const double tol = kSatisfiedTol * scale;
  if (!impossible && ProjectNormalised(v_nom, rows, m, 0.0, tol, &r.v)) {
    r.feasible = true;
    r.active = CountActive(r.v, rows, m, 0.0, kActiveTol * scale);
    return r;
  }
  r.feasible = false;
  double s = MinRelaxation(rows, m);
  if (!(s > 0.0)) s = 0.0;  // -inf: empty by tolerance only (or only through a dropped row)
  r.relaxation = s;
  // The relaxed set may be a single point: loosen by the tolerance until the solver accepts it.
  double margin = tol;
  bool ok = false;
  for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
    ok = ProjectNormalised(v_nom, rows, m, s + margin, tol, &r.v);
    margin *= 4.0;
  }
  if (!ok || !r.v.allFinite()) r.v = Vector2d::Zero();
  r.active = CountActive(r.v, rows, m, s, kActiveTol * std::max(scale, s));
  return r;
}

ProjectionResult SolveNormalisedWithDisc(const Vector2d& v_nom, const HalfPlane* rows, int m,
                                         bool impossible, double vmax) {
  ProjectionResult r = SolveNormalised(v_nom, rows, m, impossible);
  const double speed = r.v.norm();
  if (speed <= vmax) return r;
  const double scale = Scale(v_nom, rows, m);
  const double tol = kSatisfiedTol * std::max(scale, vmax);
  if (r.feasible) {
    // The disc is active at the optimum: the best feasible point among the radial projection of
    // v_nom and the circle's intersections with the rows' lines.
    Vector2d best = Vector2d::Zero();
    double best_d2 = kInf;
    auto consider = [&](const Vector2d& q) {
      for (int k = 0; k < m; ++k) {
        if (rows[k].a.dot(q) - rows[k].b > tol) return;
      }
      const double d2 = (q - v_nom).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = q;
      }
    };
    const double nominal_speed = v_nom.norm();
    if (nominal_speed > vmax) consider(v_nom * (vmax / nominal_speed));
    for (int k = 0; k < m; ++k) {
      const double c = rows[k].b;
      if (std::abs(c) > vmax) continue;
      const Vector2d& n = rows[k].a;
      const Vector2d foot = c * n;
      const Vector2d d(-n.y(), n.x());
      const double half = std::sqrt(std::max(0.0, vmax * vmax - c * c));
      consider(foot + half * d);
      consider(foot - half * d);
    }
    if (best_d2 < kInf) {
      r.v = best;
      r.active = CountActive(r.v, rows, m, 0.0, kActiveTol * std::max(scale, vmax));
      return r;
    }
    r.feasible = false;  // rows and disc disjoint: keep the speed limit, not the rows
  }
  r.v *= vmax / speed;
  r.active = CountActive(r.v, rows, m, r.relaxation, kActiveTol * std::max(scale, vmax));
  return r;
}

// Normalises rows into `out` (room for count rows); returns how many were kept.
int Normalise(const HalfPlane* planes, int count, HalfPlane* out, bool* impossible) {
  int m = 0;
  *impossible = false;
  for (int k = 0; k < count; ++k) {
    const double norm = std::hypot(planes[k].a.x(), planes[k].a.y());
    if (!(norm > 0.0)) {
      if (planes[k].b < 0.0) *impossible = true;
      continue;
    }
    const double c = planes[k].b / norm;
    if (!std::isfinite(c)) {
      if (c < 0.0) *impossible = true;
      continue;
    }
    out[m].a = planes[k].a / norm;
    out[m].b = c;
    ++m;
  }
  return m;
}

template <typename F>
ProjectionResult WithNormalised(const HalfPlane* planes, int count, F&& solve) {
  std::array<HalfPlane, 32> local;
  std::vector<HalfPlane> heap;
  HalfPlane* rows = local.data();
  if (count > static_cast<int>(local.size())) {
    heap.resize(static_cast<size_t>(count));
    rows = heap.data();
  }
  bool impossible = false;
  const int m = Normalise(planes, std::max(count, 0), rows, &impossible);
  return solve(rows, m, impossible);
}

std::uint64_t HashCell(long long cn, long long ce) {
  std::uint64_t h = static_cast<std::uint64_t>(cn) * 0x9E3779B97F4A7C15ull;
  h ^= (static_cast<std::uint64_t>(ce) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29;
  return h;
}

long long CellIndex(double x_m, double inverse_cell_m) {
  constexpr double kLimit = 1e15;  // far cells merge; the distance test keeps the answer right
  double cell = std::floor(x_m * inverse_cell_m);
  if (!(cell >= -kLimit)) cell = -kLimit;  // also NaN: never an undefined cast
  if (!(cell <= kLimit)) cell = kLimit;
  return static_cast<long long>(cell);
}

}  // namespace

const ParamTable<SafetyParams>& SafetyFilterParamTable() {
  using S = SafetyParams;
  // clang-format off
  static const ParamTable<S> table = {
    {"enabled", &S::enabled, "", {}, "filter the command with the barrier certificate"},
    // Radii: 1 km is no longer a collision; speeds: 100 m/s is beyond any rotorcraft.
    {"radius_m", &S::radius_m, "m", ParamRange::LeftOpen(0.0, 1e3), "minimum centre distance kept"},
    {"gain_per_s", &S::gain_per_s, "1/s", ParamRange::LeftOpen(0.0, 100.0), "gamma in dh/dt >= -gamma h, h = |p_i - p_j|^2 - r^2"},
    {"sensing_radius_m", &S::sensing_radius_m, "m", ParamRange::LeftOpen(0.0, 1e4), "neighbours within this centre distance (> the barrier radius)"},
    {"max_speed_mps", &S::max_speed_mps, "m/s", ParamRange::LeftOpen(0.0, 100.0), "|v| limit on the filtered velocity (default: none)"},
    {"stall_fraction", &S::stall_fraction, "", ParamRange::Open(0.0, 1.0), "kappa of the deadlock tie-break"},
    {"max_neighbours", &S::max_neighbours, "", ParamRange::Integers(1, 1e6), "rows per vehicle at most (the closest sensed neighbours)"},
  };
  // clang-format on
  return table;
}

std::optional<std::string> SafetyParams::SensingRadiusProblem(double barrier_radius_m,
                                                              const std::string& radius_text) const {
  if (sensing_radius_m > barrier_radius_m) return std::nullopt;
  return "must exceed " + radius_text + ", got " + FormatNumber(sensing_radius_m);
}

void SafetyParams::Validate() const {
  ThrowIfInvalidParam(SafetyFilterParamTable(), *this, "safety");
  if (const auto problem =
          SensingRadiusProblem(radius_m, "safety.radius_m (" + FormatNumber(radius_m) + ")")) {
    throw std::invalid_argument("safety.sensing_radius_m " + *problem);
  }
}

ProjectionResult ProjectOntoHalfPlanes(const Vector2d& v_nom, const HalfPlane* planes, int count) {
  return WithNormalised(planes, count, [&](const HalfPlane* rows, int m, bool impossible) {
    return SolveNormalised(v_nom, rows, m, impossible);
  });
}

ProjectionResult ProjectOntoHalfPlanesAndDisc(const Vector2d& v_nom, const HalfPlane* planes,
                                              int count, double max_speed_mps) {
  return WithNormalised(planes, count, [&](const HalfPlane* rows, int m, bool impossible) {
    return SolveNormalisedWithDisc(v_nom, rows, m, impossible, max_speed_mps);
  });
}

SafetyFilter::SafetyFilter(SafetyParams params, int vehicle_count)
    : params_(params), n_(vehicle_count) {
  params_.Validate();
  if (vehicle_count < 1) {
    throw std::invalid_argument("SafetyFilter needs at least 1 vehicle, got " +
                                std::to_string(vehicle_count));
  }
  std::size_t buckets = 16;
  while (buckets < 2 * static_cast<std::size_t>(n_)) buckets *= 2;
  bucket_mask_ = static_cast<unsigned>(buckets - 1);
  const auto n = static_cast<std::size_t>(n_);
  cell_n_.assign(n, 0);
  cell_e_.assign(n, 0);
  bucket_of_.assign(n, 0);
  bucket_start_.assign(buckets + 1, 0);
  sorted_.assign(n, 0);
  sorted_n_m_.assign(n, 0.0);
  sorted_e_m_.assign(n, 0.0);
  neighbours_.resize(256);
  planes_.reserve(64);
  active_.assign(n, 0);
  min_barrier_m2_ = kInf;
}

void SafetyFilter::BuildGrid(const TeamMatrix& positions_ne_m) {
  const double inverse_cell = 1.0 / params_.sensing_radius_m;
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0);
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    cell_n_[k] = CellIndex(positions_ne_m(i, 0), inverse_cell);
    cell_e_[k] = CellIndex(positions_ne_m(i, 1), inverse_cell);
    bucket_of_[k] = static_cast<unsigned>(HashCell(cell_n_[k], cell_e_[k]) & bucket_mask_);
    ++bucket_start_[bucket_of_[k] + 1];
  }
  for (std::size_t b = 1; b < bucket_start_.size(); ++b) bucket_start_[b] += bucket_start_[b - 1];
  // Counting sort, stable (ascending ids within a bucket), advancing each bucket's start.
  for (int i = 0; i < n_; ++i) {
    const unsigned b = bucket_of_[static_cast<std::size_t>(i)];
    const auto slot = static_cast<std::size_t>(bucket_start_[b]++);
    sorted_[slot] = i;
    sorted_n_m_[slot] = positions_ne_m(i, 0);
    sorted_e_m_[slot] = positions_ne_m(i, 1);
  }
  // bucket_start_[b] now holds the end of bucket b, i.e. the start of b + 1: shift back.
  for (std::size_t b = bucket_start_.size() - 1; b > 0; --b) bucket_start_[b] = bucket_start_[b - 1];
  bucket_start_[0] = 0;
}

int SafetyFilter::GatherNeighbours(const TeamMatrix& positions_ne_m, int i,
                                   std::vector<Sensed>* buffer) const {
  const auto k = static_cast<std::size_t>(i);
  const double sensing2 = params_.sensing_radius_m * params_.sensing_radius_m;
  const double pn = positions_ne_m(i, 0), pe = positions_ne_m(i, 1);
  std::array<unsigned, 9> visited{};
  int visited_count = 0;
  std::size_t count = 0;
  for (long long dn = -1; dn <= 1; ++dn) {
    for (long long de = -1; de <= 1; ++de) {
      const auto b = static_cast<unsigned>(HashCell(cell_n_[k] + dn, cell_e_[k] + de) & bucket_mask_);
      bool seen = false;
      for (int v = 0; v < visited_count; ++v) seen = seen || visited[static_cast<std::size_t>(v)] == b;
      if (seen) continue;  // two cells hashed to one bucket: visit it once
      visited[static_cast<std::size_t>(visited_count++)] = b;
      const auto begin = static_cast<std::size_t>(bucket_start_[b]);
      const auto end = static_cast<std::size_t>(bucket_start_[b + 1]);
      if (buffer->size() < count + (end - begin)) buffer->resize(2 * (count + (end - begin)));
      Sensed* out = buffer->data();
      for (std::size_t slot = begin; slot < end; ++slot) {
        const double dn_m = pn - sorted_n_m_[slot];
        const double de_m = pe - sorted_e_m_[slot];
        const double d2 = dn_m * dn_m + de_m * de_m;
        const int j = sorted_[slot];
        out[count] = Sensed{j, dn_m, de_m, d2};
        count += static_cast<std::size_t>((d2 < sensing2) & (j != i));
      }
    }
  }
  return static_cast<int>(count);
}

std::vector<int> SafetyFilter::Neighbours(const TeamMatrix& positions_ne_m, int i) const {
  std::vector<Sensed> sensed;
  const int count = GatherNeighbours(positions_ne_m, i, &sensed);
  std::vector<int> out;
  for (int k = 0; k < count; ++k) out.push_back(sensed[static_cast<std::size_t>(k)].id);
  std::sort(out.begin(), out.end());
  return out;
}

void SafetyFilter::Apply(const TeamMatrix& positions_ne_m, const TeamMatrix& v_nominal_ne_mps,
                         const std::vector<double>* disturbance_mps, TeamMatrix* v_safe_ne_mps) {
  if (positions_ne_m.rows() != n_ || v_nominal_ne_mps.rows() != n_ ||
      (disturbance_mps != nullptr && static_cast<int>(disturbance_mps->size()) != n_)) {
    throw std::invalid_argument("SafetyFilter::Apply: sizes differ from the vehicle count " +
                                std::to_string(n_));
  }
  if (v_safe_ne_mps->rows() != n_) v_safe_ne_mps->resize(n_, 2);
  BuildGrid(positions_ne_m);
  const double r = params_.radius_m;
  const double r2 = r * r;
  const double gamma = params_.gain_per_s;
  const double min_distance = kCoincident * r;
  const bool limited = params_.max_speed_mps.has_value();
  const double vmax = limited ? *params_.max_speed_mps : kInf;
  min_barrier_m2_ = kInf;
  infeasible_count_ = 0;
  tie_break_count_ = 0;
  auto solve = [&](const Vector2d& v_nom) {
    const int m = static_cast<int>(planes_.size());
    return limited ? SolveNormalisedWithDisc(v_nom, planes_.data(), m, false, vmax)
                   : SolveNormalised(v_nom, planes_.data(), m, false);
  };
  for (int i = 0; i < n_; ++i) {
    int sensed = GatherNeighbours(positions_ne_m, i, &neighbours_);
    const double w = disturbance_mps != nullptr ? (*disturbance_mps)[static_cast<std::size_t>(i)] : 0.0;
    double closest2 = kInf;
    for (int k = 0; k < sensed; ++k) {
      closest2 = std::min(closest2, neighbours_[static_cast<std::size_t>(k)].d2_m2);
    }
    min_barrier_m2_ = std::min(min_barrier_m2_, closest2 - r2);
    if (sensed > params_.max_neighbours) {
      // Keep the closest max_neighbours (ties by id, so the choice is deterministic).
      std::nth_element(neighbours_.begin(), neighbours_.begin() + (params_.max_neighbours - 1),
                       neighbours_.begin() + sensed, [](const Sensed& a, const Sensed& b) {
                         return a.d2_m2 < b.d2_m2 || (a.d2_m2 == b.d2_m2 && a.id < b.id);
                       });
      sensed = params_.max_neighbours;
    }
    const Vector2d v_nom = v_nominal_ne_mps.row(i).transpose();
    // Rows that cannot bind are skipped before their square root. A row's bound
    // c(d) = gamma (d^2 - r^2) / (4 d) - w grows with d, so the closest neighbour has the smallest:
    // if it is >= 0, v = 0 is feasible and the optimum is within |v_nom| of v_nom, so |v| <= 2|v_nom|
    // (also for the right-hand rule's turned nominal, of the same length); with the speed limit
    // |v| <= vmax. A row with c > B >= |v| is slack at every candidate answer: c(d) > B exactly when
    // d > d_B = (2 (B + w) + sqrt(4 (B + w)^2 + gamma^2 r^2)) / gamma. If the reduced QP is
    // infeasible all rows are built again (the fallback is defined on all of them).
    double bound = vmax;
    const double closest = std::sqrt(closest2);
    if (sensed > 0 && closest > min_distance && gamma * (closest2 - r2) / (4.0 * closest) - w >= 0.0) {
      bound = std::min(bound, 2.0 * v_nom.norm());
    }
    bound += 1e-6 * std::max(1.0, bound);  // slack rows stay 1e-6 m/s clear of being active
    const double skip_beyond2 =
        std::isfinite(bound)
            ? std::pow((2.0 * (bound + w) + std::sqrt(4.0 * (bound + w) * (bound + w) + gamma * gamma * r2)) / gamma, 2)
            : kInf;
    auto build_rows = [&](double beyond2) {
      planes_.clear();
      for (int k = 0; k < sensed; ++k) {
        const Sensed& s = neighbours_[static_cast<std::size_t>(k)];
        if (s.d2_m2 > beyond2) continue;
        const int j = s.id;
        const Vector2d pij(s.dn_m, s.de_m);
        double d = std::sqrt(s.d2_m2);
        const double h = s.d2_m2 - r2;
        Vector2d u;
        if (d < min_distance) {
          u = Vector2d(i < j ? 1.0 : -1.0, 0.0);
          d = min_distance;
        } else {
          u = pij / d;
        }
        // -2 p_ij^T v <= gamma h / 2 - 2 |p_ij| w, divided by 2 |p_ij|.
        planes_.push_back(HalfPlane{-u, gamma * h / (4.0 * d) - w});
      }
      return static_cast<int>(planes_.size());
    };
    const int built = build_rows(skip_beyond2);
    ProjectionResult result = solve(v_nom);
    if (!result.feasible && built < sensed) {
      build_rows(kInf);
      result = solve(v_nom);
    }
    if (params_.right_hand_rule && result.feasible && result.active > 0) {
      const double reference = std::min(v_nom.norm(), vmax);
      if (reference > 0.0 && result.v.norm() < params_.stall_fraction * reference) {
        const ProjectionResult turned = solve(Vector2d(-v_nom.y(), v_nom.x()));
        if (turned.feasible) {
          result = turned;
          ++tie_break_count_;
        }
      }
    }
    v_safe_ne_mps->row(i) = result.v.transpose();
    // The fallback acts too: an infeasible QP changed the command as much as an active row does.
    active_[static_cast<std::size_t>(i)] = result.active > 0 || !result.feasible ? 1 : 0;
    if (!result.feasible) ++infeasible_count_;
  }
}

}  // namespace formsim
