#include "formsim/core/position_sensor.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

const ParamTable<PositionSensorParams>& PositionSensorParamTable() {
  using P = PositionSensorParams;
  // clang-format off
  static const ParamTable<P> table = {
    {"noise_std_m", &P::noise_std_m, "m", ParamRange::Closed(0.0, 1e4), "standard deviation of each axis' white position noise"},
    {"seed", &P::seed, "", ParamRange::Any(), "seed of the noise generator"},
  };
  // clang-format on
  return table;
}

void PositionSensorParams::Validate() const {
  ThrowIfInvalidParam(PositionSensorParamTable(), *this, "measurement");
}

PositionSensor::PositionSensor(PositionSensorParams params) : params_(params) {
  params_.Validate();
  Reset();
}

void PositionSensor::Reset() {
  rng_.seed(params_.seed);
  normal_.reset();
}

TeamMatrix PositionSensor::Measure(const TeamMatrix& p) {
  TeamMatrix y;
  Measure(p, y);
  return y;
}

void PositionSensor::Measure(const TeamMatrix& p, TeamMatrix& y) {
  y = p;
  if (params_.noise_std_m == 0.0) return;
  for (int i = 0; i < y.rows(); ++i) {
    y(i, 0) += params_.noise_std_m * normal_(rng_);
    y(i, 1) += params_.noise_std_m * normal_(rng_);
  }
}

}  // namespace formsim
