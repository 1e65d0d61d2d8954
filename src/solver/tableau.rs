//! Coefficients of the Rosenbrock methods RODAS4 and RODAS5, in the transformed (W) form of
//! Hairer's `rodas.f`. With the stage increments `U_i`:
//!
//! ```text
//! (1/(h*GAMMA) I - J) U_i = f(t + C_i h, y + sum_j A_ij U_j) + sum_j (CC_ij / h) U_j + h D_i f_t
//! ```
//!
//! Both methods are stiffly accurate: the stages after the last one with its own row of `A`
//! are each evaluated at the previous stage's argument plus that stage's increment, the new
//! solution is the last argument plus the last increment, and the last increment is the error
//! estimate. `H` gives the continuous extension
//! `y(s) = (1 - s) y0 + s (y1 + (1 - s) (k1 + s (k2 + s k3)))`, `k_r = sum_j H_rj U_j`.
//!
//! - RODAS4: E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II: Stiff and
//!   Differential-Algebraic Problems*, 2nd ed., Springer 1996, Section IV.7 (code RODAS); the
//!   values are those of the routine `RODAS4` in `rodas.f` (method choice 1). Order 4, embedded
//!   order 3, continuous extension of order 3 (`k3 = 0`).
//! - RODAS5: G. A. Di Marzo, *RODAS5(4) - Methodes de Rosenbrock d'ordre 5(4) adaptees aux
//!   problemes differentiels-algebriques*, Universite de Geneve, 1993; the values as tabulated in
//!   OrdinaryDiffEq.jl (`Rodas5Tableau`, lib/OrdinaryDiffEqRosenbrock/src/rosenbrock_tableaus.jl,
//!   commit 1d7f56b7), with its continuous extension of order 4. Order 5, embedded order 4.
//!
//! Transcription errors would show in the order-of-convergence tests of `tests/solver.rs`.

/// Room for the stages of the longest method (RODAS5's eight).
pub const MAX_STAGES: usize = 8;

/// A Rosenbrock method's coefficients, padded with zeros to [`MAX_STAGES`].
pub trait Tableau: Copy + Clone + std::fmt::Debug + Default + PartialEq + 'static {
    /// Number of stages.
    const STAGES: usize;
    /// The last stage with its own row of `A` (the later ones add the previous increment).
    const OWN_ROWS: usize;
    /// Rows of `H` in use (2: a continuous extension of order 3; 3: order 4).
    const DENSE_ROWS: usize;
    /// Diagonal coefficient gamma.
    const GAMMA: f64;
    /// Stage times c_i.
    const C: [f64; MAX_STAGES];
    /// Coefficients d_i of the time derivative f_t.
    const D: [f64; MAX_STAGES];
    /// Stage-argument coefficients a_ij (row i, columns j < i).
    const A: [[f64; MAX_STAGES]; MAX_STAGES];
    /// Coupling coefficients c_ij of the previous increments (row i, columns j < i).
    const CC: [[f64; MAX_STAGES]; MAX_STAGES];
    /// Continuous-extension coefficients.
    const H: [[f64; MAX_STAGES]; 3];
    /// `x^(1/q)`, `q` the order of the error estimate's leading term (the embedded order plus
    /// one): the step-size controller's root.
    fn controller_root(x: f64) -> f64;
}

/// RODAS4 (Hairer and Wanner).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rodas4Tableau;

/// RODAS5 (Di Marzo).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rodas5Tableau;

impl Tableau for Rodas4Tableau {
    const STAGES: usize = 6;
    const OWN_ROWS: usize = 4;
    const DENSE_ROWS: usize = 2;
    const GAMMA: f64 = RODAS4_GAMMA;
    const C: [f64; MAX_STAGES] = pad(&RODAS4_C);
    const D: [f64; MAX_STAGES] = pad(&RODAS4_D);
    const A: [[f64; MAX_STAGES]; MAX_STAGES] = pad_rows(&RODAS4_A);
    const CC: [[f64; MAX_STAGES]; MAX_STAGES] = pad_rows(&RODAS4_CC);
    const H: [[f64; MAX_STAGES]; 3] = pad_rows(&RODAS4_H);
    /// Two square roots: exact to rounding and several times cheaper than `powf` (which was
    /// 4 % of an FMU step, measured with callgrind).
    #[inline(always)]
    fn controller_root(x: f64) -> f64 {
        x.sqrt().sqrt()
    }
}

impl Tableau for Rodas5Tableau {
    const STAGES: usize = 8;
    const OWN_ROWS: usize = 5;
    const DENSE_ROWS: usize = 3;
    const GAMMA: f64 = RODAS5_GAMMA;
    const C: [f64; MAX_STAGES] = RODAS5_C;
    const D: [f64; MAX_STAGES] = RODAS5_D;
    const A: [[f64; MAX_STAGES]; MAX_STAGES] = pad_rows(&RODAS5_A);
    const CC: [[f64; MAX_STAGES]; MAX_STAGES] = pad_rows(&RODAS5_CC);
    const H: [[f64; MAX_STAGES]; 3] = RODAS5_H;
    #[inline(always)]
    fn controller_root(x: f64) -> f64 {
        x.powf(0.2)
    }
}

/// `a` followed by zeros.
const fn pad<const K: usize>(a: &[f64; K]) -> [f64; MAX_STAGES] {
    let mut out = [0.0; MAX_STAGES];
    let mut i = 0;
    while i < K {
        out[i] = a[i];
        i += 1;
    }
    out
}

/// Rows of `a` padded with zeros, and zero rows after them.
const fn pad_rows<const R: usize, const K: usize, const M: usize>(
    a: &[[f64; K]; R],
) -> [[f64; MAX_STAGES]; M] {
    let mut out = [[0.0; MAX_STAGES]; M];
    let mut r = 0;
    while r < R {
        out[r] = pad(&a[r]);
        r += 1;
    }
    out
}

// RODAS4, as printed in rodas.f.

/// Diagonal coefficient gamma.
const RODAS4_GAMMA: f64 = 0.25;

/// Stage times c_i (i = 1..6).
const RODAS4_C: [f64; 6] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];

/// Coefficients d_i of the time derivative f_t (i = 1..4; zero for stages 5 and 6).
const RODAS4_D: [f64; 6] = [0.25, -0.1043, 0.1035, -0.0362, 0.0, 0.0];

/// Stage-argument coefficients a_ij (row i, columns j < i), stages 2..5.
const RODAS4_A: [[f64; 5]; 6] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [
        0.946_678_528_081_582_6,
        0.255_701_169_898_328_4,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.314_825_187_068_521,
        2.896_124_015_972_201,
        0.998_641_913_997_781_7,
        0.0,
        0.0,
    ],
    [
        1.221_224_509_226_641,
        6.019_134_481_288_629,
        12.537_083_329_320_87,
        -0.687_886_036_105_895,
        0.0,
    ],
    [0.0, 0.0, 0.0, 0.0, 0.0],
];

/// Coupling coefficients c_ij of the previous increments (row i, columns j < i), stages 2..6.
const RODAS4_CC: [[f64; 5]; 6] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [
        -2.430_093_356_833_875,
        -0.206_359_915_709_191_5,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.107_352_905_815_137_5,
        -9.594_562_251_023_355,
        -20.470_286_148_096_16,
        0.0,
        0.0,
    ],
    [
        7.496_443_313_967_647,
        -10.246_804_314_643_52,
        -33.999_903_528_199_05,
        11.708_908_932_061_6,
        0.0,
    ],
    [
        8.083_246_795_921_522,
        -7.981_132_988_064_893,
        -31.521_594_328_743_71,
        16.319_305_431_231_36,
        -6.058_818_238_834_054,
    ],
];

/// Dense-output coefficients: rows 1 and 2 weight the increments U_1..U_5.
const RODAS4_H: [[f64; 5]; 2] = [
    [
        10.126_235_083_445_86,
        -7.487_995_877_610_167,
        -34.800_918_615_557_47,
        -7.992_771_707_568_823,
        1.025_137_723_295_662,
    ],
    [
        -0.676_280_339_280_125_3,
        6.087_714_651_680_015,
        16.430_843_208_924_78,
        24.767_225_114_183_86,
        -6.594_389_125_716_872,
    ],
];

// RODAS5, as tabulated in OrdinaryDiffEq.jl (the digits as printed there, some beyond f64's).

#[allow(clippy::excessive_precision)]
const RODAS5_GAMMA: f64 = 0.19;

#[allow(clippy::excessive_precision)]
const RODAS5_C: [f64; 8] = [
    0.0,
    0.38,
    0.3878509998321533,
    0.4839718937873840,
    0.4570477008819580,
    1.0,
    1.0,
    1.0,
];

#[allow(clippy::excessive_precision)]
const RODAS5_D: [f64; 8] = [
    0.19,
    -0.1823079225333714636,
    -0.319231832186874912,
    0.3449828624725343,
    -0.377417564392089818,
    0.0,
    0.0,
    0.0,
];

/// Stage-argument coefficients a_ij, stages 2..6 (stages 7 and 8 are evaluated at the previous
/// argument plus increment: OrdinaryDiffEq.jl's rows for them repeat row 6 with unit entries).
#[allow(clippy::excessive_precision)]
const RODAS5_A: [[f64; 7]; 6] = [
    [0.0; 7],
    [2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        3.040894194418781,
        1.041747909077569,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.576417536461461,
        1.622083060776640,
        -0.9089668560264532,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.760842080225597,
        1.446624659844071,
        -0.3036980084553738,
        0.2877498600325443,
        0.0,
        0.0,
        0.0,
    ],
    [
        -14.09640773051259,
        6.925207756232704,
        -41.47510893210728,
        2.343771018586405,
        24.13215229196062,
        0.0,
        0.0,
    ],
];

#[allow(clippy::excessive_precision)]
const RODAS5_CC: [[f64; 7]; 8] = [
    [0.0; 7],
    [-10.31323885133993, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        -21.04823117650003,
        -7.234992135176716,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        32.22751541853323,
        -4.943732386540191,
        19.44922031041879,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -20.69865579590063,
        -8.816374604402768,
        1.260436877740897,
        -0.7495647613787146,
        0.0,
        0.0,
        0.0,
    ],
    [
        -46.22004352711257,
        -17.49534862857472,
        -289.6389582892057,
        93.60855400400906,
        318.3822534212147,
        0.0,
        0.0,
    ],
    [
        34.20013733472935,
        -14.15535402717690,
        57.82335640988400,
        25.83362985412365,
        1.408950972071624,
        -6.551835421242162,
        0.0,
    ],
    [
        42.57076742291101,
        -13.80770672017997,
        93.98938432427124,
        18.77919633714503,
        -31.58359187223370,
        -6.685968952921985,
        -5.810979938412932,
    ],
];

#[allow(clippy::excessive_precision)]
const RODAS5_H: [[f64; 8]; 3] = [
    [
        27.354592673333357,
        -6.925207756232857,
        26.40037733258859,
        0.5635230501052979,
        -4.699151156849391,
        -1.6008677469422725,
        -1.5306074446748028,
        -1.3929872940716344,
    ],
    [
        44.19024239501722,
        1.3677947663381929e-13,
        202.93261852171622,
        -35.5669339789154,
        -181.91095152160645,
        3.4116351403665033,
        2.5793540257308067,
        2.2435122582734066,
    ],
    [
        -44.0988150021747,
        -5.755396159656812e-13,
        -181.26175034586677,
        56.99302194811676,
        183.21182741427398,
        -7.480257918273637,
        -5.792426076169686,
        -5.32503859794143,
    ],
];
