//! The prescribed plunger motion: the host (or the rig) drives stroke and velocity.

use serde::{Deserialize, Serialize};

/// Stroke, velocity and acceleration of the plunger at one time (compression positive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Stroke into the housing from the installed position (m).
    pub s: f64,
    /// Velocity (m/s).
    pub v: f64,
    /// Acceleration (m/s2).
    pub a: f64,
}

/// Plunger motion as a function of time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Excitation {
    /// `s = s0 + v0 (t - t0) + a0 (t - t0)^2 / 2`: an FMU's inputs over one communication step
    /// (`a0` = 0 unless the importer sets the velocity's derivative).
    Polynomial {
        /// Start of the interval (s).
        t0: f64,
        /// Stroke at `t0` (m).
        s0: f64,
        /// Velocity at `t0` (m/s).
        v0: f64,
        /// Constant acceleration (m/s2).
        a0: f64,
    },
    /// `s = amplitude sin(omega t)`: the rig's sinusoidal excitation (paper Fig. 8).
    Sine {
        /// Amplitude (m).
        amplitude: f64,
        /// Angular frequency (rad/s).
        omega: f64,
    },
}

impl Excitation {
    /// The plunger held at rest at stroke `s`.
    pub fn at_rest(s: f64) -> Self {
        Excitation::Polynomial {
            t0: 0.0,
            s0: s,
            v0: 0.0,
            a0: 0.0,
        }
    }

    /// The mean stroke over `[t0, t0 + tau]`, `(1/tau) int s dt`, exact (`tau > 0`).
    pub fn mean_stroke(&self, t0: f64, tau: f64) -> f64 {
        match *self {
            Excitation::Polynomial {
                t0: start,
                s0,
                v0,
                a0,
            } => {
                // The path's own time from its start: the integral of a quadratic.
                let a = t0 - start;
                let b = a + tau;
                let mean_pow = |n: i32| (b.powi(n + 1) - a.powi(n + 1)) / ((n + 1) as f64 * tau);
                if a == 0.0 {
                    s0 + tau * (0.5 * v0 + a0 * tau / 6.0)
                } else {
                    s0 + v0 * mean_pow(1) + 0.5 * a0 * mean_pow(2)
                }
            }
            Excitation::Sine { amplitude, omega } => {
                let mid = t0 + 0.5 * tau;
                let x = 0.5 * omega * tau;
                // (1/tau) int a sin(w t) dt = a sin(w mid) sin(x)/x.
                let sinc = if x.abs() < 1e-4 {
                    1.0 - x * x / 6.0
                } else {
                    x.sin() / x
                };
                amplitude * (omega * mid).sin() * sinc
            }
        }
    }

    /// Stroke, velocity and acceleration at `t`.
    pub fn at(&self, t: f64) -> Kinematics {
        match *self {
            Excitation::Polynomial { t0, s0, v0, a0 } => {
                let tau = t - t0;
                Kinematics {
                    s: s0 + tau * (v0 + 0.5 * a0 * tau),
                    v: v0 + a0 * tau,
                    a: a0,
                }
            }
            Excitation::Sine { amplitude, omega } => {
                let (sin, cos) = (omega * t).sin_cos();
                Kinematics {
                    s: amplitude * sin,
                    v: amplitude * omega * cos,
                    a: -amplitude * omega * omega * sin,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Excitation;

    /// `mean_stroke` against composite Simpson of `at(t).s` on 2000 intervals.
    #[test]
    fn mean_stroke_is_the_mean_of_the_stroke() {
        let cases = [
            (
                Excitation::Polynomial {
                    t0: 0.3,
                    s0: 1e-4,
                    v0: 0.2,
                    a0: -300.0,
                },
                0.3,
                1e-4,
            ),
            // An interval that starts after the path's own start.
            (
                Excitation::Polynomial {
                    t0: 0.3,
                    s0: 1e-4,
                    v0: 0.2,
                    a0: -300.0,
                },
                0.30002,
                1e-4,
            ),
            (
                Excitation::Sine {
                    amplitude: 2e-4,
                    omega: 628.3,
                },
                0.0123,
                1e-3,
            ),
            (
                Excitation::Sine {
                    amplitude: 2e-4,
                    omega: 628.3,
                },
                0.0123,
                1e-7,
            ),
        ];
        for (e, t0, tau) in cases {
            let n = 2000;
            let dt = tau / n as f64;
            let mut sum = e.at(t0).s + e.at(t0 + tau).s;
            for i in 1..n {
                sum += e.at(t0 + i as f64 * dt).s * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let simpson = sum * dt / 3.0 / tau;
            let mean = e.mean_stroke(t0, tau);
            assert!(
                (mean - simpson).abs() <= 1e-12 * simpson.abs() + 1e-18,
                "{:?} over [{}, +{}]: {} against {}",
                e,
                t0,
                tau,
                mean,
                simpson
            );
        }
    }
}
