//! A recorded plunger stroke as the rig's excitation: samples `(t, s)` (optionally with the
//! velocity `v`) turned into a C1 piecewise-quadratic motion that the existing
//! [`Excitation::Polynomial`] drives interval by interval, as an FMU's host drives it over
//! communication steps. No I/O here: the `tensioner` CLI reads the file and names its lines.
//!
//! Without a velocity, the velocity comes from a cubic smoothing spline of the stroke
//! (Reinsch): the curve `f` that minimises `sum (s_i - f(t_i))^2 + lambda int f''^2 dt`. For
//! evenly spaced samples `h` apart it filters a sinusoid of angular frequency `w` by
//! `1 / (1 + lambda w^4 / h)`, so [`Smoothing::Cutoff`] states the frequency `f_c` where the
//! response is 1/2 and `lambda = 1 / (h (2 pi f_c)^4)` (with `h` the median step). Below
//! `f_c / 3` the curve keeps more than 99 % of the amplitude; above it, noise is cut with the
//! fourth power of the frequency, which the velocity (noise times `w`) needs.
//!
//! Between two samples the motion is two quadratics joined at the interval's midpoint, with
//! the spline's stroke and velocity at both samples and a continuous velocity at the
//! midpoint: the C1 quadratic spline of the spline's Hermite data. It meets the spline's
//! stroke and velocity at every sample exactly (no drift over a long record) and its constant
//! acceleration per half interval is the spline's curvature to within `O(h)`.

use crate::model::{Excitation, Kinematics};
use serde::{Deserialize, Serialize};

/// Fewest samples a record may have.
pub const MIN_SAMPLES: usize = 4;

/// How the velocity is obtained from the stroke samples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Smoothing {
    /// The interpolating cubic spline (`lambda = 0`): for clean, computed records.
    None,
    /// A smoothing spline whose response is 1/2 at this frequency (Hz).
    Cutoff(f64),
}

impl Smoothing {
    /// The default for samples `dt` apart: a cutoff at 1/10 of the sampling rate (1 kHz for a
    /// 10 kHz record). It keeps more than 99 % of the amplitude below `fs / 32` (300 Hz) and
    /// cuts white stroke noise `sigma` to about `0.15 sigma fs` of velocity noise, 8 times
    /// less than the interpolating spline (docs/cli.md argues the choice).
    pub fn default_for(dt: f64) -> Self {
        Smoothing::Cutoff(0.1 / dt)
    }
}

/// A record that cannot be used, with the 0-based index of the sample that is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordError {
    /// The sample at fault (0-based, in the order given).
    pub index: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for RecordError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "sample {}: {}", self.index, self.message)
    }
}

impl std::error::Error for RecordError {}

/// One piece of the motion: `s = s0 + v0 tau + a0 tau^2 / 2` from `phase` (s since the
/// record's first sample) to the next piece's `phase`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Piece {
    /// Start, from the record's first sample (s).
    pub phase: f64,
    /// Stroke at the start (m).
    pub s0: f64,
    /// Velocity at the start (m/s).
    pub v0: f64,
    /// Acceleration over the piece (m/s2).
    pub a0: f64,
}

impl Piece {
    /// Stroke, velocity and acceleration `tau` after the piece's start.
    pub fn at(&self, tau: f64) -> Kinematics {
        Kinematics {
            s: self.s0 + tau * (self.v0 + 0.5 * self.a0 * tau),
            v: self.v0 + self.a0 * tau,
            a: self.a0,
        }
    }
}

/// A stroke record ready to drive the rig: its knots and the C1 piecewise-quadratic motion
/// through them. Time is counted from the first sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrokeRecord {
    /// Sample times from the first sample (s).
    pub times: Vec<f64>,
    /// Stroke at the samples after smoothing (m).
    pub stroke: Vec<f64>,
    /// Velocity at the samples (m/s): the spline's slope or the given column.
    pub velocity: Vec<f64>,
    /// Two pieces per interval, in order.
    pub pieces: Vec<Piece>,
    /// The record's length (s): the last sample's time from the first.
    pub duration: f64,
    /// The smoothing used (`None` with a given velocity).
    pub smoothing: Smoothing,
    /// Whether the record was smoothed as one period of a periodic motion.
    pub periodic: bool,
}

/// Median of the time steps of `t` (at least two samples).
pub fn median_step(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(|a, b| a.partial_cmp(b).expect("finite steps"));
    let k = d.len() / 2;
    if d.len() % 2 == 1 {
        d[k]
    } else {
        0.5 * (d[k - 1] + d[k])
    }
}

/// Checks samples: enough of them, finite, times strictly increasing and no step more than
/// `max_gap` times the median step. `Err` names the first sample at fault.
pub fn check_samples(
    t: &[f64],
    s: &[f64],
    v: Option<&[f64]>,
    max_gap: f64,
) -> Result<(), RecordError> {
    let err = |index: usize, message: String| Err(RecordError { index, message });
    if t.len() < MIN_SAMPLES {
        return err(
            t.len().saturating_sub(1),
            format!(
                "{} samples are too few: a record needs at least {}",
                t.len(),
                MIN_SAMPLES
            ),
        );
    }
    for i in 0..t.len() {
        let bad = |what: &str, x: f64| format!("{} is {}: every value must be finite", what, x);
        if !t[i].is_finite() {
            return err(i, bad("time", t[i]));
        }
        if !s[i].is_finite() {
            return err(i, bad("stroke", s[i]));
        }
        if let Some(v) = v {
            if !v[i].is_finite() {
                return err(i, bad("velocity", v[i]));
            }
        }
        if i > 0 && t[i] <= t[i - 1] {
            let how = if t[i] == t[i - 1] {
                "repeats the previous sample's time"
            } else {
                "is before the previous sample's time"
            };
            return err(
                i,
                format!(
                    "time {} s {} {} s: times must increase strictly",
                    t[i],
                    how,
                    t[i - 1]
                ),
            );
        }
    }
    let median = median_step(t);
    for i in 1..t.len() {
        let dt = t[i] - t[i - 1];
        if dt > max_gap * median {
            return err(
                i,
                format!(
                    "a gap: the time step {} s from the previous sample is more than {} times the record's median step {} s",
                    dt, max_gap, median
                ),
            );
        }
    }
    Ok(())
}

/// Largest time step over the median that [`StrokeRecord::new`] accepts.
pub const MAX_GAP: f64 = 10.0;

impl StrokeRecord {
    /// The motion through samples `t` (s, any origin), `s` (m) and optionally `v` (m/s),
    /// after [`check_samples`]. With `v` the samples are used as given; without, the velocity
    /// is the slope of the smoothing spline `smoothing` (the stroke is smoothed too).
    /// `periodic`: the record is one period, its last sample the same phase as its first;
    /// the spline is then periodic (the record wrapped around before smoothing) and the last
    /// sample's stroke and velocity are set to the first's.
    pub fn new(
        t: &[f64],
        s: &[f64],
        v: Option<&[f64]>,
        smoothing: Smoothing,
        periodic: bool,
    ) -> Result<Self, RecordError> {
        check_samples(t, s, v, MAX_GAP)?;
        if let Smoothing::Cutoff(fc) = smoothing {
            if !(fc.is_finite() && fc > 0.0) {
                return Err(RecordError {
                    index: 0,
                    message: format!("smoothing cutoff {} Hz must be positive", fc),
                });
            }
        }
        let times: Vec<f64> = t.iter().map(|x| x - t[0]).collect();
        let n = times.len();
        let (stroke, velocity, smoothing) = match v {
            Some(v) => (s.to_vec(), v.to_vec(), Smoothing::None),
            None => {
                let (f, d) = if periodic {
                    periodic_spline(&times, s, smoothing)
                } else {
                    let h = median_step(&times);
                    smoothing_spline(&times, s, lambda(smoothing, h))
                };
                (f, d, smoothing)
            }
        };
        let (mut stroke, mut velocity) = (stroke, velocity);
        if periodic {
            stroke[n - 1] = stroke[0];
            velocity[n - 1] = velocity[0];
        }
        let pieces = quadratic_pieces(&times, &stroke, &velocity);
        Ok(StrokeRecord {
            duration: times[n - 1],
            times,
            stroke,
            velocity,
            pieces,
            smoothing,
            periodic,
        })
    }

    /// The index of the piece that holds `phase` (clamped to the record).
    fn piece_index(&self, phase: f64) -> usize {
        // The last piece whose start is at or before `phase`.
        let k = self.pieces.partition_point(|p| p.phase <= phase);
        k.saturating_sub(1)
    }

    /// Stroke, velocity and acceleration at `phase` (s from the first sample; clamped to the
    /// first and last piece outside the record).
    pub fn at(&self, phase: f64) -> Kinematics {
        let p = &self.pieces[self.piece_index(phase)];
        p.at(phase - p.phase)
    }

    /// Piece `k` as the excitation of a cycle that starts at time `t_start`.
    pub fn excitation(&self, k: usize, t_start: f64) -> Excitation {
        let p = &self.pieces[k];
        Excitation::Polynomial {
            t0: t_start + p.phase,
            s0: p.s0,
            v0: p.v0,
            a0: p.a0,
        }
    }

    /// Where piece `k` ends, from the first sample (s).
    pub fn piece_end(&self, k: usize) -> f64 {
        self.pieces.get(k + 1).map_or(self.duration, |p| p.phase)
    }

    /// Smallest and largest stroke of the motion (m), between samples too.
    pub fn stroke_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (k, p) in self.pieces.iter().enumerate() {
            let len = self.piece_end(k) - p.phase;
            let mut include = |tau: f64| {
                let s = p.at(tau).s;
                lo = lo.min(s);
                hi = hi.max(s);
            };
            include(0.0);
            include(len);
            if p.a0 != 0.0 {
                let vertex = -p.v0 / p.a0;
                if vertex > 0.0 && vertex < len {
                    include(vertex);
                }
            }
        }
        (lo, hi)
    }
}

/// The smoothing weight for steps `h` (s).
fn lambda(smoothing: Smoothing, h: f64) -> f64 {
    match smoothing {
        Smoothing::None => 0.0,
        Smoothing::Cutoff(fc) => 1.0 / (h * (2.0 * std::f64::consts::PI * fc).powi(4)),
    }
}

/// The periodic smoothing spline of one period `t[0] .. t[n-1]` (`s[n-1]` the same phase as
/// `s[0]` and not used): the natural spline of the record wrapped around by enough samples on
/// each side that its ends no longer reach the middle, which is kept.
fn periodic_spline(t: &[f64], s: &[f64], smoothing: Smoothing) -> (Vec<f64>, Vec<f64>) {
    let n = t.len() - 1; // samples per period
    let period = t[n] - t[0];
    let h = median_step(t);
    // The spline's kernel decays over sqrt(2) / (2 pi f_c) in time (a few samples for the
    // default cutoff); the interpolating spline's by a factor 0.27 per sample.
    let reach = match smoothing {
        Smoothing::None => 0.0,
        Smoothing::Cutoff(fc) => std::f64::consts::SQRT_2 / (2.0 * std::f64::consts::PI * fc * h),
    };
    let pad = 40 + (12.0 * reach).ceil() as usize;
    let total = n + 1 + 2 * pad;
    let mut tt = Vec::with_capacity(total);
    let mut ss = Vec::with_capacity(total);
    for j in 0..total {
        // Index `j - pad` into the periodic sequence of `n` samples per period.
        let i = j as i64 - pad as i64;
        let wraps = i.div_euclid(n as i64);
        let r = i.rem_euclid(n as i64) as usize;
        tt.push(t[r] + wraps as f64 * period);
        ss.push(s[r]);
    }
    let (f, d) = smoothing_spline(&tt, &ss, lambda(smoothing, h));
    (f[pad..pad + n + 1].to_vec(), d[pad..pad + n + 1].to_vec())
}

/// The cubic smoothing spline (Reinsch) of `(t, y)` with weight `lambda` on `int f''^2`:
/// its values and slopes at the samples. Natural ends (`f'' = 0`). `lambda = 0` interpolates.
/// Time is scaled by the median step inside, which keeps the banded system well conditioned.
pub fn smoothing_spline(t: &[f64], y: &[f64], lambda: f64) -> (Vec<f64>, Vec<f64>) {
    let n = t.len();
    assert!(n >= 3 && y.len() == n, "a spline needs three samples");
    let scale = median_step(t);
    // In time units of `scale`: int f''^2 dt = scale^-3 int f_tau''^2 dtau.
    let lam = lambda / (scale * scale * scale);
    let h: Vec<f64> = t.windows(2).map(|w| (w[1] - w[0]) / scale).collect();
    // Q (n x n-2), column j = 1..n-2 nonzero at rows j-1, j, j+1.
    let qm = |j: usize| 1.0 / h[j - 1];
    let q0 = |j: usize| -(1.0 / h[j - 1] + 1.0 / h[j]);
    let qp = |j: usize| 1.0 / h[j];
    let m = n - 2;
    // A = R + lam Q^T Q, pentadiagonal: diagonals d0 (j, j), d1 (j, j+1), d2 (j, j+2), with
    // the unknowns numbered 0..m for knots 1..n-2.
    let mut d0 = vec![0.0; m];
    let mut d1 = vec![0.0; m];
    let mut d2 = vec![0.0; m];
    let mut rhs = vec![0.0; m];
    for k in 0..m {
        let j = k + 1;
        d0[k] = (h[j - 1] + h[j]) / 3.0 + lam * (qm(j).powi(2) + q0(j).powi(2) + qp(j).powi(2));
        if k + 1 < m {
            d1[k] = h[j] / 6.0 + lam * (q0(j) * qm(j + 1) + qp(j) * q0(j + 1));
        }
        if k + 2 < m {
            d2[k] = lam * qp(j) * qm(j + 2);
        }
        rhs[k] = (y[j + 1] - y[j]) / h[j] - (y[j] - y[j - 1]) / h[j - 1];
    }
    let gamma_inner = solve_pentadiagonal(&d0, &d1, &d2, &rhs);
    // Second derivatives at every knot, natural ends.
    let mut gamma = vec![0.0; n];
    gamma[1..n - 1].copy_from_slice(&gamma_inner);
    // f = y - lam Q gamma.
    let f: Vec<f64> = (0..n)
        .map(|r| {
            let mut qg = 0.0;
            if r >= 2 {
                qg += qp(r - 1) * gamma[r - 1];
            }
            if r >= 1 && r + 1 < n {
                qg += q0(r) * gamma[r];
            }
            if r + 2 < n {
                qg += qm(r + 1) * gamma[r + 1];
            }
            y[r] - lam * qg
        })
        .collect();
    // Slopes of the cubic pieces at the knots, back to seconds.
    let mut d = vec![0.0; n];
    for i in 0..n - 1 {
        d[i] = ((f[i + 1] - f[i]) / h[i] - h[i] * (2.0 * gamma[i] + gamma[i + 1]) / 6.0) / scale;
    }
    let i = n - 2;
    d[n - 1] = ((f[i + 1] - f[i]) / h[i] + h[i] * (gamma[i] + 2.0 * gamma[i + 1]) / 6.0) / scale;
    (f, d)
}

/// Solves the symmetric positive definite pentadiagonal system with diagonals `d0`, `d1`
/// (first super-diagonal) and `d2` (second) by banded Cholesky.
fn solve_pentadiagonal(d0: &[f64], d1: &[f64], d2: &[f64], b: &[f64]) -> Vec<f64> {
    let m = d0.len();
    // L with diagonals l0 (k, k), l1 (k, k-1), l2 (k, k-2).
    let mut l0 = vec![0.0; m];
    let mut l1 = vec![0.0; m];
    let mut l2 = vec![0.0; m];
    for k in 0..m {
        if k >= 2 {
            l2[k] = d2[k - 2] / l0[k - 2];
        }
        if k >= 1 {
            let mut x = d1[k - 1];
            if k >= 2 {
                x -= l2[k] * l1[k - 1];
            }
            l1[k] = x / l0[k - 1];
        }
        let x = d0[k] - l1[k] * l1[k] - l2[k] * l2[k];
        l0[k] = x.max(f64::MIN_POSITIVE).sqrt();
    }
    let mut z = vec![0.0; m];
    for k in 0..m {
        let mut x = b[k];
        if k >= 1 {
            x -= l1[k] * z[k - 1];
        }
        if k >= 2 {
            x -= l2[k] * z[k - 2];
        }
        z[k] = x / l0[k];
    }
    let mut x = vec![0.0; m];
    for k in (0..m).rev() {
        let mut v = z[k];
        if k + 1 < m {
            v -= l1[k + 1] * x[k + 1];
        }
        if k + 2 < m {
            v -= l2[k + 2] * x[k + 2];
        }
        x[k] = v / l0[k];
    }
    x
}

/// Two quadratics per interval with stroke `s` and velocity `v` at both samples and a
/// continuous velocity at the midpoint.
fn quadratic_pieces(t: &[f64], s: &[f64], v: &[f64]) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(2 * (t.len() - 1));
    for i in 0..t.len() - 1 {
        let m = 0.5 * (t[i + 1] - t[i]);
        let ds = s[i + 1] - s[i];
        // s_i + v_i m + a1 m^2/2 = s_{i+1} - v_{i+1} m + a2 m^2/2 and v_i + a1 m = v_{i+1} - a2 m.
        let a1 = (ds - 0.5 * m * (3.0 * v[i] + v[i + 1])) / (m * m);
        let a2 = (v[i + 1] - v[i]) / m - a1;
        let first = Piece {
            phase: t[i],
            s0: s[i],
            v0: v[i],
            a0: a1,
        };
        let mid = first.at(m);
        pieces.push(first);
        pieces.push(Piece {
            phase: t[i] + m,
            s0: mid.s,
            v0: mid.v,
            a0: a2,
        });
    }
    pieces
}

/// Slope at `t[end]` of the least-squares quadratic through `k` samples ending (or starting)
/// there: a noise-robust end velocity for the closure check.
pub fn end_slope(t: &[f64], s: &[f64], at_start: bool, k: usize) -> f64 {
    let n = t.len();
    let k = k.clamp(3, n);
    let idx: Vec<usize> = if at_start {
        (0..k).collect()
    } else {
        (n - k..n).collect()
    };
    let t_ref = if at_start { t[0] } else { t[n - 1] };
    // Normal equations of s = c0 + c1 x + c2 x^2, x = t - t_ref (scaled).
    let scale = (t[idx[k - 1]] - t[idx[0]]).abs().max(f64::MIN_POSITIVE);
    let mut a = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    for &i in &idx {
        let x = (t[i] - t_ref) / scale;
        let p = [1.0, x, x * x];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] += p[r] * p[c];
            }
            b[r] += p[r] * s[i];
        }
    }
    // Cramer's rule for c1.
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let mut a1 = a;
    for r in 0..3 {
        a1[r][1] = b[r];
    }
    det(&a1) / det(&a) / scale
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(n: usize, f: f64, amp: f64, fs: f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
        let s = t.iter().map(|&t| amp * (2.0 * PI * f * t).sin()).collect();
        (t, s)
    }

    #[test]
    fn the_interpolating_spline_reproduces_a_sine_and_its_slope() {
        // One period of 100 Hz at 10 kHz, periodic.
        let (t, s) = sine(101, 100.0, 2e-4, 1e4);
        let r = StrokeRecord::new(&t, &s, None, Smoothing::None, true).unwrap();
        let w = 2.0 * PI * 100.0;
        for (i, &ti) in r.times.iter().enumerate() {
            assert!((r.stroke[i] - s[i]).abs() < 1e-15);
            let v = 2e-4 * w * (w * ti).cos();
            assert!(
                (r.velocity[i] - v).abs() < 1e-6 * 2e-4 * w,
                "{} {}",
                r.velocity[i],
                v
            );
        }
        // Between samples too: the quadratics' O(h^3) stroke and O(h^2) velocity errors,
        // measured 1.5e-10 m (7.5e-7 of the amplitude) and 2.0e-5 m/s (1.6e-4 of the peak).
        for k in 0..1000 {
            let ph = k as f64 * 1e-5 + 3e-7;
            let m = r.at(ph);
            assert!((m.s - 2e-4 * (w * ph).sin()).abs() < 2e-10, "{}", ph);
            assert!((m.v - 2e-4 * w * (w * ph).cos()).abs() < 2.5e-5, "{}", ph);
        }
    }

    #[test]
    fn the_smoothing_spline_halves_the_cutoff_frequency() {
        // A long sine at exactly the cutoff: half its amplitude survives in the middle.
        let fs = 1e4;
        for f in [200.0, 500.0] {
            let (t, s) = sine(4001, f, 1.0, fs);
            let (y, _) = smoothing_spline(&t, &s, lambda(Smoothing::Cutoff(f), 1.0 / fs));
            let amp = y[1000..3000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((amp - 0.5).abs() < 0.01, "{} Hz: {}", f, amp);
        }
    }

    /// White noise of unit RMS (a fixed linear congruential generator, Box-Muller).
    fn noise(n: usize) -> Vec<f64> {
        let mut state: u64 = 12345;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (u1, u2) = (uniform(), uniform());
                (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
            })
            .collect()
    }

    #[test]
    fn velocity_noise_is_what_docs_cli_md_says() {
        // Stroke noise sigma = 1 at fs = 1: the slope's RMS noise is about 1.2 sigma fs
        // interpolated and 0.15 sigma fs with the default cutoff fs / 10 (docs/cli.md).
        let n = 20001;
        let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let y = noise(n);
        let rms = |smoothing| {
            let (_, d) = smoothing_spline(&t, &y, lambda(smoothing, 1.0));
            let mid = &d[100..n - 100];
            (mid.iter().map(|v| v * v).sum::<f64>() / mid.len() as f64).sqrt()
        };
        let none = rms(Smoothing::None);
        let default = rms(Smoothing::default_for(1.0));
        // Measured 1.186 and 0.1487; the default's from its response, `2 pi f_c
        // sqrt(2 f_c / fs int x^2 / (1 + x^4)^2 dx)` = 0.148 sigma fs.
        assert!((none / 1.19 - 1.0).abs() < 0.1, "interpolating: {}", none);
        assert!((default / 0.148 - 1.0).abs() < 0.1, "default: {}", default);
    }

    #[test]
    fn pieces_are_continuous_in_stroke_and_velocity() {
        let t = [0.0, 1e-3, 2.5e-3, 3e-3, 4e-3];
        let s = [0.0, 1e-4, -5e-5, 2e-5, 0.0];
        let r = StrokeRecord::new(&t, &s, None, Smoothing::Cutoff(300.0), false).unwrap();
        for k in 0..r.pieces.len() - 1 {
            let end = r.pieces[k].at(r.piece_end(k) - r.pieces[k].phase);
            let next = &r.pieces[k + 1];
            assert!((end.s - next.s0).abs() < 1e-18, "{}", k);
            assert!((end.v - next.v0).abs() < 1e-12, "{}", k);
        }
        let (lo, hi) = r.stroke_range();
        assert!(lo <= r.stroke.iter().cloned().fold(f64::INFINITY, f64::min));
        assert!(hi >= r.stroke.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
    }

    #[test]
    fn bad_samples_name_the_sample() {
        let t = [0.0, 1.0, 2.0, 2.0, 3.0];
        let s = [0.0; 5];
        assert_eq!(check_samples(&t, &s, None, 10.0).unwrap_err().index, 3);
        let t = [0.0, 1.0, 2.0, 3.0, 40.0];
        let e = check_samples(&t, &s, None, 10.0).unwrap_err();
        assert!(e.index == 4 && e.message.contains("gap"), "{}", e);
        let e = check_samples(&t[..3], &s[..3], None, 10.0).unwrap_err();
        assert!(e.message.contains("too few"), "{}", e);
    }

    #[test]
    fn end_slopes_of_a_quadratic_are_exact() {
        let t: Vec<f64> = (0..10).map(|i| i as f64 * 0.1).collect();
        let s: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t - 3.0 * t * t).collect();
        assert!((end_slope(&t, &s, true, 5) - 2.0).abs() < 1e-9);
        assert!((end_slope(&t, &s, false, 5) - (2.0 - 6.0 * 0.9)).abs() < 1e-9);
    }
}
