#include "formsim/core/position_sensor.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

void PositionSensorParams::Validate() const {
  if (!std::isfinite(noise_std_m) || noise_std_m < 0.0) {
    throw std::invalid_argument("measurement.noise_std_m must be finite and >= 0, got " +
                                FormatNumber(noise_std_m));
  }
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
