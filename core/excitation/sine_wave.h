// core/excitation/sine_wave.h: the seed's §6.2 input, a sinusoidal ground acceleration
// of a whole number of waves:
//
//   ug''(t) = A sin(2 pi f (t - t0))   for t0 <= t <= t0 + waves / f,   0 otherwise.
//
// (seed: A = 5.4 m/s^2, f = 1 Hz, five waves, transverse, at the base of all piers.)
#pragma once

namespace rq::excitation {

struct SineWave {
  double amplitude_m_s2 = 0.0;
  double frequency_hz = 0.0;
  int waves = 1;
  double start_s = 0.0;

  // throws InputError naming the field when it is out of range.
  void Validate() const;
  double Acceleration(double t_s) const;  // m/s^2
  double end_s() const { return start_s + waves / frequency_hz; }
};

}  // namespace rq::excitation
