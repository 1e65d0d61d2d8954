//! The one table of model variables: name, value reference, causality, variability, unit,
//! start value, validity range, description and the source of every start value.
//!
//! Everything else derives from it: the [`Params`] struct the physics reads, get/set by value
//! reference in the FMU, the keys of the parameter JSON files and `modelDescription.xml`.
//! Value references are written out explicitly so that a reordering never renumbers them.
//!
//! Long because it is the table: some 60 rows with their descriptions and sources, kept in
//! one file so that each fact is written once.

use crate::model::quantity::Quantity;
use serde::{Deserialize, Serialize};

/// FMI causality of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Causality {
    /// Set before initialization, constant during the run.
    Parameter,
    /// Set by the importer at every communication point.
    Input,
    /// Computed by the model.
    Output,
    /// Model Exchange's continuous states and their derivatives: computed, not connected.
    Local,
}

/// FMI variability of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Variability {
    /// Parameters: fixed after initialization.
    Fixed,
    /// Inputs and outputs: change continuously in time.
    Continuous,
}

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum VarType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Boolean`, held as 0.0 / 1.0 in [`Params`].
    Boolean,
}

/// Admissible values of a parameter or input; checked on every set and on every file load.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Range {
    /// `0 < x <= max`, and not subnormal (`x >= f64::MIN_POSITIVE`).
    Positive(f64),
    /// `0 <= x <= max`.
    NonNegative(f64),
    /// `min <= x <= max`.
    Closed(f64, f64),
    /// `0 <= x < 1` (volume fractions).
    Fraction,
    /// Boolean flag: 0 or 1.
    Flag,
    /// Outputs: any finite value.
    Any,
}

impl Range {
    /// `(min, max)` as written to `modelDescription.xml` (exclusive bounds shown inclusive).
    pub fn bounds(self) -> Option<(f64, f64)> {
        match self {
            Range::Positive(max) | Range::NonNegative(max) => Some((0.0, max)),
            Range::Closed(lo, hi) => Some((lo, hi)),
            Range::Fraction => Some((0.0, 1.0)),
            Range::Flag | Range::Any => None,
        }
    }

    /// `Ok` if `x` is admissible, otherwise the reason in words.
    pub fn check(self, x: f64) -> Result<(), String> {
        if !x.is_finite() {
            return Err(format!("{} is not a finite number", x));
        }
        let ok = match self {
            // A subnormal number is positive but too small to divide by: a chamber volume of
            // 5e-324 m3 made the pressure's derivative infinite (found by the fuzzer).
            Range::Positive(max) => x >= f64::MIN_POSITIVE && x <= max,
            Range::NonNegative(max) => (0.0..=max).contains(&x),
            Range::Closed(lo, hi) => (lo..=hi).contains(&x),
            Range::Fraction => (0.0..1.0).contains(&x),
            Range::Flag => x == 0.0 || x == 1.0,
            Range::Any => true,
        };
        if ok {
            return Ok(());
        }
        Err(match self {
            Range::Positive(max) if x > 0.0 && x < f64::MIN_POSITIVE => format!(
                "{} is outside (0, {}]: a subnormal number, too small to compute with",
                x, max
            ),
            Range::Positive(max) => format!("{} is outside (0, {}]", x, max),
            Range::NonNegative(max) => format!("{} is outside [0, {}]", x, max),
            Range::Closed(lo, hi) => format!("{} is outside [{}, {}]", x, lo, hi),
            Range::Fraction => format!("{} is outside [0, 1)", x),
            Range::Flag => format!("{} is not a boolean (0 or 1)", x),
            Range::Any => unreachable!("Range::Any accepts every finite value"),
        })
    }
}

/// One row of the variable table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Variable {
    /// Structured FMI name, `component.quantity`.
    pub name: &'static str,
    /// FMI value reference (unique per base type; here unique overall).
    pub vr: u32,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// FMI base type.
    pub ty: VarType,
    /// SI unit, as named in `modelDescription.xml`'s `UnitDefinitions` ("" for Booleans).
    pub unit: &'static str,
    /// Display unit offered to the user (mm, MPa, degC, ...), if any.
    pub display_unit: Option<&'static str>,
    /// Start value (parameters and inputs).
    pub start: Option<f64>,
    /// Admissible values.
    pub range: Range,
    /// What the variable means, with the paper's symbol and equation.
    pub description: &'static str,
    /// Where the start value comes from.
    pub source: &'static str,
    /// What an output reads (`None` for parameters and inputs).
    #[serde(skip)]
    pub reading: Option<Reading>,
}

/// What an output row reads: the table is the one map from value references to the model's
/// quantities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reading {
    /// A quantity of the model at the current time.
    Now(Quantity),
    /// A property of the last communication step (its Jacobian, mean or largest force), which
    /// the FMI layer keeps.
    LastStep,
    /// Component `i` of the model's state vector (`model::tensioner::State`): a Model
    /// Exchange continuous state.
    State(usize),
    /// The time derivative of component `i` of the state vector.
    Derivative(usize),
    /// Model Exchange's event indicator `k` (`fmi2GetEventIndicators`' element `k`; FMI 3.0
    /// names each indicator by a variable: `ModelStructure/EventIndicator`).
    Indicator(usize),
}

/// Declares the parameters once: the [`Params`] struct, its defaults, get/set by value
/// reference and the rows of [`PARAMETERS`] all expand from the same lines.
macro_rules! parameters {
    ($( $field:ident: $vr:literal, $name:literal, $ty:ident, $unit:literal, $disp:expr,
        $start:expr, $range:expr, $desc:literal, $src:expr; )*) => {
        /// Every model parameter in SI units; field docs are the table's descriptions.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct Params {
            $( #[doc = $desc] pub $field: f64, )*
        }

        impl Default for Params {
            /// The FMU's start values: Table 1 of the paper plus cited values for the rest.
            fn default() -> Self {
                Params { $( $field: $start, )* }
            }
        }

        impl Params {
            /// Value of the parameter with value reference `vr`, if it is a parameter.
            pub fn get(&self, vr: u32) -> Option<f64> {
                match vr {
                    $( $vr => Some(self.$field), )*
                    _ => None,
                }
            }

            /// Mutable slot of the parameter with value reference `vr`, if it is a parameter.
            fn slot(&mut self, vr: u32) -> Option<&mut f64> {
                match vr {
                    $( $vr => Some(&mut self.$field), )*
                    _ => None,
                }
            }
        }

        /// The parameter rows of the variable table, in declaration order.
        pub const PARAMETERS: &[Variable] = &[
            $( Variable {
                name: $name,
                vr: $vr,
                causality: Causality::Parameter,
                variability: Variability::Fixed,
                ty: VarType::$ty,
                unit: $unit,
                display_unit: $disp,
                start: Some($start),
                range: $range,
                description: $desc,
                source: $src,
                reading: None,
            }, )*
        ];
    };
}

const TABLE1: &str = "Feng, Yang, Wang, Table 1";

parameters! {
    plunger_r: 1001, "plunger.r", Real, "m", Some("mm"), 5.0e-3, Range::Positive(0.1),
        "Outer radius of the plunger: hydraulic area pi r^2 (Eq. (1)) and leakage circumference 2 pi r (Eq. (6))",
        TABLE1;
    chamber_v0: 1002, "chamber.V0", Real, "m3", Some("mm3"), 392.7e-9, Range::Positive(1.0e-3),
        "High-pressure chamber volume at plunger.s = 0, V_c0 of Eq. (18)",
        TABLE1;
    spring_k: 1003, "spring.k", Real, "N/m", Some("N/mm"), 1000.0, Range::NonNegative(1.0e7),
        "Stiffness of the plunger (retainer) spring, K_p of Eq. (1)",
        TABLE1;
    spring_f0: 1004, "spring.F0", Real, "N", None, 20.0, Range::NonNegative(1.0e4),
        "Plunger spring force at plunger.s = 0 (preload), K_p X_p0 of Eq. (1)",
        TABLE1;
    plunger_r_inner: 1006, "plunger.rInner", Real, "m", Some("mm"), 4.0e-3, Range::Positive(0.1),
        "Inner radius of the hollow plunger: radius of its oil-filled bore (plunger.boreDepth); no hydraulic area",
        TABLE1;
    plunger_bore_depth: 1007, "plunger.boreDepth", Real, "m", Some("mm"), 0.0, Range::NonNegative(0.5),
        "Depth of the hollow plunger's bore that is open to the chamber and full of oil: adds pi rInner^2 boreDepth to the oil volume of Eqs. (18)-(20) (compliance and entrained air), not to the area",
        "0: Table 1's 392.7 mm3 read as the whole oil volume (literal reading; docs/validation.md)";
    ambient_p: 1005, "ambient.p", Real, "Pa", Some("MPa"), 101_325.0, Range::Positive(1.0e6),
        "Absolute pressure outside the tensioner, P_a of Eqs. (1) and (7)",
        "ISO 2533 standard atmosphere at sea level";
    leakage_h: 1010, "leakage.h", Real, "m", Some("mm"), 35.0e-6, Range::Positive(1.0e-3),
        "Radial clearance between plunger and housing, h of Eq. (6)",
        TABLE1;
    leakage_l: 1011, "leakage.L", Real, "m", Some("mm"), 30.0e-3, Range::Positive(1.0),
        "Length of the leakage gap, L of Eq. (6)",
        TABLE1;
    leakage_eccentricity: 1012, "leakage.eccentricity", Real, "1", None, 0.0, Range::Closed(0.0, 1.0),
        "Eccentricity ratio e/h of the plunger in its bore (0 concentric, 1 touching), Eq. (6)",
        "Assumed concentric: the paper does not state e (docs/parameters.md)";
    cv_r_ball: 1020, "checkValve.rBall", Real, "m", Some("mm"), 2.0e-3, Range::Positive(0.05),
        "Check-ball radius, r_s of Eq. (5)",
        TABLE1;
    cv_d_seat: 1021, "checkValve.dSeat", Real, "m", Some("mm"), 2.5e-3, Range::Positive(0.1),
        "Diameter of the sharp-edged valve seat; sets the cone half-angle of Eq. (5) and the pressure area A_B of Eq. (2)",
        TABLE1;
    cv_x_max: 1022, "checkValve.xMax", Real, "m", Some("mm"), 0.5e-3, Range::Positive(0.05),
        "Maximum ball lift (stop of the ball cage)",
        TABLE1;
    cv_m_ball: 1023, "checkValve.mBall", Real, "kg", Some("g"), 0.2e-3, Range::Positive(1.0),
        "Check-ball mass, m_B of Eq. (2)",
        TABLE1;
    cv_k: 1024, "checkValve.k", Real, "N/m", Some("N/mm"), 200.0, Range::NonNegative(1.0e6),
        "Check-valve spring stiffness, K_s of Eq. (2)",
        "Assumed light ball-retainer spring; not stated in the paper (docs/parameters.md)";
    cv_f0: 1025, "checkValve.F0", Real, "N", None, 0.05, Range::NonNegative(100.0),
        "Check-valve spring force with the ball on its seat (preload), F_s of Eq. (2)",
        "Assumed light ball-retainer spring; not stated in the paper (docs/parameters.md)";
    cv_c: 1026, "checkValve.c", Real, "N.s/m", None, 1.0e-3, Range::NonNegative(1.0e3),
        "Viscous damping of the ball motion, C_s of Eq. (2)",
        "Assumed: light viscous damping of a 4 mm ball in oil (docs/parameters.md)";
    cv_cd: 1027, "checkValve.Cd", Real, "1", None, 0.7, Range::Positive(1.0),
        "Discharge coefficient of the ball-seat orifice, C_d of Eq. (3)",
        "Typical of ball and poppet seat valves (0.6-0.8); Simscape default 0.7 (docs/parameters.md)";
    cv_dp_transition: 1028, "checkValve.dpTransition", Real, "Pa", Some("MPa"), 7.0e4, Range::Positive(1.0e6),
        "Pressure difference below which the orifice flow of Eq. (3) turns laminar (linear in the pressure difference)",
        "Critical flow number 1000 at half lift and 100 degC (docs/parameters.md)";
    cv_restitution: 1029, "checkValve.restitution", Real, "1", None, 0.0, Range::Closed(0.0, 0.95),
        "Coefficient of restitution of the ball at its seat and stop (0: the oil film absorbs the impact)",
        "Assumed: oil-damped steel ball impact (docs/parameters.md)";
    cv_reverse_flow: 1030, "checkValve.reverseFlow", Boolean, "", None, 1.0, Range::Flag,
        "Let oil flow back to the supply while the ball is off its seat (true), or block it as Eq. (4) does (false)",
        "A real ball passes reverse flow until it seats (design notes; docs/physics.md)";
    cv_roughness: 1031, "checkValve.roughness", Real, "m", Some("um"), 0.2e-6, Range::Positive(1.0e-4),
        "Oil film left between ball and seat when they touch (combined surface roughness): the smallest gap of the squeeze film",
        "Assumed: a grade G10-G28 ball (ISO 3290-1, Ra 0.02-0.05 um) on a reamed or coined seat (Ra about 0.2 um); docs/parameters.md";
    cv_squeeze_film: 1032, "checkValve.squeezeFilm", Boolean, "", None, 1.0, Range::Flag,
        "Damp the ball by the squeeze film between ball and seat (true), or only by checkValve.c as Eq. (2) does (false)",
        "Reynolds squeeze film of a sphere on its seat line (Hamrock, Fundamentals of Fluid Film Lubrication); docs/physics.md";
    oil_nu40: 1040, "oil.nu40", Real, "m2/s", Some("mm2/s"), 62.0e-6, Range::Positive(1.0e-2),
        "Kinematic viscosity of the oil at 40 degC (first point of the ASTM D341 Walther line)",
        "Typical SAE 5W-30 engine oil data sheets, 55-72 mm2/s (docs/parameters.md)";
    oil_nu100: 1041, "oil.nu100", Real, "m2/s", Some("mm2/s"), 10.5e-6, Range::Positive(1.0e-2),
        "Kinematic viscosity of the oil at 100 degC (second point of the ASTM D341 Walther line)",
        "SAE 5W-30 engine oil: inside SAE J300 (2015) SAE 30 band 9.3-12.5 mm2/s (docs/parameters.md)";
    oil_rho15: 1042, "oil.rho15", Real, "kg/m3", None, 850.0, Range::Positive(2000.0),
        "Oil density at 15 degC",
        "Typical engine-oil data sheets, 840-870 kg/m3 (docs/parameters.md)";
    oil_thermal_expansion: 1043, "oil.thermalExpansion", Real, "1/K", None, 7.4e-4, Range::NonNegative(1.0e-2),
        "Volumetric thermal expansion coefficient of the oil: rho(T) = rho15 / (1 + alpha (T - 288.15 K))",
        "API MPMS 11.1 / ASTM D1250 lubricating-oil group: 0.6278/rho15 (docs/parameters.md)";
    oil_e0: 1044, "oil.E0", Real, "Pa", Some("MPa"), 1.2e9, Range::Positive(1.0e11),
        "Bulk modulus of the air-free oil at oil.airReferencePressure and 100 degC, E_oil0 of Eq. (13)",
        "Isentropic modulus of mineral oil at 100 degC, 1.1-1.4 GPa (Merritt 1967, Totten 2000 trends; docs/parameters.md)";
    oil_e_thermal_coefficient: 1049, "oil.EThermalCoefficient", Real, "1/K", None, 0.0, Range::NonNegative(0.1),
        "Temperature coefficient beta of the oil bulk modulus: E_oil0(T) = oil.E0 exp(-beta (T - 373.15 K))",
        "0: oil.E0 at every temperature (the paper gives no law; pure-oil moduli fall 5-7e-3 per K, docs/parameters.md)";
    oil_e_pressure_coefficient: 1045, "oil.EPressureCoefficient", Real, "1", None, 11.0, Range::NonNegative(100.0),
        "Pressure coefficient of the oil bulk modulus dE_oil/dp, c of Eqs. (13) and (15)",
        "Tangent-modulus slope of mineral oils, Hayward (1970) via Gholizadeh et al. (2011) (docs/parameters.md)";
    oil_air_content: 1046, "oil.airContent", Real, "1", None, 0.001, Range::Fraction,
        "Volume fraction of entrained (undissolved) air at oil.airReferencePressure, r_air0 of Eq. (15)",
        "Feng, Yang, Wang, Section 3.2: 0.1 %";
    oil_air_reference_pressure: 1047, "oil.airReferencePressure", Real, "Pa", Some("MPa"), 101_325.0, Range::Positive(1.0e8),
        "Absolute pressure at which oil.airContent is given, P_0 of Eq. (14)",
        "Assumed atmospheric: air content is measured on oil samples at ambient pressure (docs/parameters.md)";
    oil_polytropic_exponent: 1048, "oil.polytropicExponent", Real, "1", None, 1.0, Range::Closed(1.0, 1.67),
        "Polytropic exponent of the air bubbles: 1 isothermal (Eq. (10)), 1.4 isentropic (Eqs. (11)-(12))",
        "Isothermal: sub-0.1 mm bubbles exchange heat within a cycle at 50-400 Hz (Prosperetti 1977; docs/parameters.md); the paper offers both, Eqs. (10) and (12)";
    oil_air_solubility: 1050, "oil.airSolubility", Real, "1", None, 0.0, Range::NonNegative(1.0),
        "Bunsen coefficient of air in the oil (gas volume at 0 degC, 1 atm per oil volume and atm, Henry's law): dissolved air that comes out below oil.airSaturationPressure",
        "0: no dissolved air is released, as in the paper's Eqs. (14)-(17); mineral oils hold 0.08-0.10 (Backe 1974; docs/parameters.md section 4)";
    oil_air_saturation_pressure: 1051, "oil.airSaturationPressure", Real, "Pa", Some("MPa"), 101_325.0, Range::Positive(1.0e8),
        "Absolute pressure at which the supplied oil's dissolved air is in equilibrium; below it the oil releases air",
        "Oil saturated with air in a sump at atmospheric pressure (docs/parameters.md section 4)";
    oil_air_release_time: 1052, "oil.airReleaseTime", Real, "s", Some("ms"), 0.1, Range::Positive(1.0e3),
        "Time constant of the release of dissolved air towards equilibrium below oil.airSaturationPressure (used when oil.airSolubility > 0)",
        "Assumed 0.1 s, inside the 0.01-1 s of release in hydraulic oils (Zhou, Vacca, Manhartsgruber 2013, trend; docs/validation.md)";
    oil_air_absorption_time: 1053, "oil.airAbsorptionTime", Real, "s", Some("ms"), 1.0, Range::Positive(1.0e4),
        "Time constant with which released air dissolves again above oil.airSaturationPressure (used when oil.airSolubility > 0)",
        "Assumed ten times the release time: absorption is slower than release (Zhou, Vacca, Manhartsgruber 2013; docs/parameters.md section 4)";
    relief_enabled: 1060, "relief.enabled", Boolean, "", None, 0.0, Range::Flag,
        "Pressure-relief valve from the chamber to ambient present (Section 2.5)",
        "Off: the paper's tensioner has none";
    relief_p_crack: 1061, "relief.pCrack", Real, "Pa", Some("MPa"), 10.0e6, Range::Positive(1.0e9),
        "Absolute chamber pressure at which the relief valve starts to open",
        "Assumed example value; used only with relief.enabled";
    relief_conductance: 1062, "relief.conductance", Real, "m3/(s.Pa)", None, 1.0e-11, Range::NonNegative(1.0e-6),
        "Flow gain of the open relief valve above its cracking pressure",
        "Assumed example value (10 mm3/s per 0.001 MPa); used only with relief.enabled";
    plunger_force_driven: 1080, "plunger.forceDriven", Boolean, "", None, 0.0, Range::Flag,
        "Let the FMU move the plunger (true): it integrates Eq. (1) for the stroke with the mass plunger.m under the host's force plunger.FExt and returns the stroke as plunger.stroke; false: the host prescribes plunger.s and plunger.v and reads the force plunger.F. Structural: set before fmi2ExitInitializationMode",
        "Off: the FMU's original, displacement-driven interface (docs/coupling.md, \"Force-driven\")";
    plunger_m: 1081, "plunger.m", Real, "kg", Some("g"), 0.01, Range::Positive(1.0e3),
        "Mass moved with the plunger when plunger.forceDriven is true: m_p of Eq. (1) plus the host's inertia reduced to the plunger axis (arm, guide shoe) that the FMU should carry",
        "The plunger alone: a steel tube of Table 1's radii (5 and 4 mm) as long as the 30 mm leakage gap, 6.7 g, with its closed end, about 10 g (docs/parameters.md)";
    step_jacobian_enabled: 1070, "stepJacobian.enabled", Boolean, "", None, 0.0, Range::Flag,
        "Compute the step-Jacobian outputs (plunger.dF_ds, plunger.dF_dv, chamber.dp_ds, chamber.dp_dv, plunger.dFMean_ds, plunger.dFMean_dv) at each fmi2DoStep; they read 0 while false. Not physics: the FMU's switch for hosts that couple implicitly (it about doubles a communication step's cost)",
        "Off: a host that couples explicitly pays nothing for them (docs/solver.md)";
}

/// Value references of the inputs.
pub mod vr {
    /// `plunger.s`.
    pub const PLUNGER_S: u32 = 1;
    /// `plunger.v`.
    pub const PLUNGER_V: u32 = 2;
    /// `supply.p`.
    pub const SUPPLY_P: u32 = 3;
    /// `oil.T`.
    pub const OIL_T: u32 = 4;
    /// `plunger.FExt`.
    pub const PLUNGER_FEXT: u32 = 5;
    /// `plunger.dFExt_ds`.
    pub const PLUNGER_DFEXT_DS: u32 = 6;
    /// `plunger.dFExt_dv`.
    pub const PLUNGER_DFEXT_DV: u32 = 7;
    /// `plunger.F`.
    pub const PLUNGER_F: u32 = 101;
    /// `chamber.p`.
    pub const CHAMBER_P: u32 = 102;
    /// `leakage.Q`.
    pub const LEAKAGE_Q: u32 = 103;
    /// `checkValve.Q`.
    pub const CHECK_VALVE_Q: u32 = 104;
    /// `checkValve.x`.
    pub const CHECK_VALVE_X: u32 = 105;
    /// `checkValve.v`.
    pub const CHECK_VALVE_V: u32 = 106;
    /// `relief.Q`.
    pub const RELIEF_Q: u32 = 107;
    /// `chamber.V`.
    pub const CHAMBER_V: u32 = 108;
    /// `oil.bulkModulus`.
    pub const OIL_BULK_MODULUS: u32 = 109;
    /// `oil.mu`.
    pub const OIL_MU: u32 = 110;
    /// `oil.rho`.
    pub const OIL_RHO: u32 = 111;
    /// `oil.freeAir`.
    pub const OIL_FREE_AIR: u32 = 112;
    /// `plunger.dF_ds`.
    pub const PLUNGER_DF_DS: u32 = 120;
    /// `plunger.dF_dv`.
    pub const PLUNGER_DF_DV: u32 = 121;
    /// `chamber.dp_ds`.
    pub const CHAMBER_DP_DS: u32 = 122;
    /// `chamber.dp_dv`.
    pub const CHAMBER_DP_DV: u32 = 123;
    /// `plunger.FMean`.
    pub const PLUNGER_FMEAN: u32 = 124;
    /// `plunger.dFMean_ds`.
    pub const PLUNGER_DFMEAN_DS: u32 = 125;
    /// `plunger.dFMean_dv`.
    pub const PLUNGER_DFMEAN_DV: u32 = 126;
    /// `plunger.stroke`.
    pub const PLUNGER_STROKE: u32 = 127;
    /// `plunger.velocity`.
    pub const PLUNGER_VELOCITY: u32 = 128;
    /// `plunger.FMax`.
    pub const PLUNGER_FMAX: u32 = 129;
    /// `chamber.logp`, the first continuous state.
    pub const CHAMBER_LOGP: u32 = 201;
    /// `checkValve.ball.x`.
    pub const BALL_X: u32 = 202;
    /// `checkValve.ball.v`.
    pub const BALL_V: u32 = 203;
    /// `chamber.freeAir`.
    pub const CHAMBER_FREE_AIR: u32 = 204;
    /// `der(chamber.logp)`, the first state derivative.
    pub const DER_CHAMBER_LOGP: u32 = 211;
    /// `der(checkValve.ball.x)`.
    pub const DER_BALL_X: u32 = 212;
    /// `der(checkValve.ball.v)`.
    pub const DER_BALL_V: u32 = 213;
    /// `der(chamber.freeAir)`.
    pub const DER_CHAMBER_FREE_AIR: u32 = 214;
    /// `checkValve.seatIndicator` (Model Exchange's event indicator 0).
    pub const SEAT_INDICATOR: u32 = 221;
    /// `checkValve.stopIndicator` (Model Exchange's event indicator 1).
    pub const STOP_INDICATOR: u32 = 222;
    /// FMI 3.0's independent variable `time` (FMI 2.0 declares none; not in the table's
    /// lists, since it is neither a parameter, an input, an output nor a model quantity).
    pub const TIME: u32 = 0;
}

// One argument per column of the table row: a struct literal would only repeat the names.
#[allow(clippy::too_many_arguments)]
const fn input(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    display_unit: Option<&'static str>,
    start: f64,
    range: Range,
    description: &'static str,
    source: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        causality: Causality::Input,
        variability: Variability::Continuous,
        ty: VarType::Real,
        unit,
        display_unit,
        start: Some(start),
        range,
        description,
        source,
        reading: None,
    }
}

const fn output(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    display_unit: Option<&'static str>,
    reading: Reading,
    description: &'static str,
) -> Variable {
    computed(
        Causality::Output,
        name,
        vr,
        unit,
        display_unit,
        reading,
        description,
    )
}

/// A row the model computes (an output or a Model Exchange local): no start value, any
/// finite value.
const fn computed(
    causality: Causality,
    name: &'static str,
    vr: u32,
    unit: &'static str,
    display_unit: Option<&'static str>,
    reading: Reading,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        causality,
        variability: Variability::Continuous,
        ty: VarType::Real,
        unit,
        display_unit,
        start: None,
        range: Range::Any,
        description,
        source: "",
        reading: Some(reading),
    }
}

/// The input rows of the variable table.
pub const INPUTS: &[Variable] = &[
    input("plunger.s", vr::PLUNGER_S, "m", Some("mm"), 0.0, Range::Closed(-0.1, 0.1),
        "Plunger stroke into the housing from the installed position (compression positive), -X_p of Eq. (18)",
        "Installed position"),
    input("plunger.v", vr::PLUNGER_V, "m/s", None, 0.0, Range::Closed(-100.0, 100.0),
        "Plunger velocity d(plunger.s)/dt (compression positive)",
        "At rest"),
    // At least 1 kPa absolute: below it a liquid supply cannot exist (the oil's dissolved air
    // and light ends boil off; the model's cavitation limit, model::validity).
    input("supply.p", vr::SUPPLY_P, "Pa", Some("MPa"), 501_325.0, Range::Closed(1.0e3, 1.0e8),
        "Absolute oil supply pressure at the check-valve inlet, P_e of Eqs. (2)-(3); at least 1 kPa (a liquid supply)",
        "Feng, Yang, Wang, Section 3.2: 0.4 MPa, read as gauge (engine oil pressure is quoted gauge) plus 101325 Pa"),
    input("oil.T", vr::OIL_T, "K", Some("degC"), 373.15, Range::Closed(223.15, 473.15),
        "Oil temperature",
        "Feng, Yang, Wang, Section 3.2: 100 degC"),
    input("plunger.FExt", vr::PLUNGER_FEXT, "N", None, 0.0, Range::Closed(-1.0e6, 1.0e6),
        "Force-driven only (plunger.forceDriven): the host's force on the plunger along plunger.s (pushing it into the housing positive), F of Eq. (1) with gravity F_g; over a communication step it follows plunger.FExt + dFExt/dt tau + plunger.dFExt_ds (s - s_k) + plunger.dFExt_dv (v - v_k), with dFExt/dt from fmi2SetRealInputDerivatives (0 if not set). Ignored while plunger.forceDriven is false",
        "No load"),
    input("plunger.dFExt_ds", vr::PLUNGER_DFEXT_DS, "N/m", Some("N/mm"), 0.0, Range::Closed(-1.0e10, 1.0e10),
        "Force-driven only: d plunger.FExt / d plunger.s of the host at the step's start (its linearisation: minus the stiffness the host puts on the plunger, e.g. -2e5 N/m for a taut chain span of that stiffness), so that the FMU's implicit step sees the host's spring; 0 holds plunger.FExt over the step (explicit coupling)",
        "Held force"),
    input("plunger.dFExt_dv", vr::PLUNGER_DFEXT_DV, "N.s/m", None, 0.0, Range::Closed(-1.0e8, 1.0e8),
        "Force-driven only: d plunger.FExt / d plunger.v of the host at the step's start (minus the damping the host puts on the plunger)",
        "Held force"),
];

/// The output rows of the variable table.
pub const OUTPUTS: &[Variable] = &[
    output("plunger.F", vr::PLUNGER_F, "N", None, Reading::Now(Quantity::Force),
        "Force of the tensioner on the guide along the plunger axis, outward positive: spring plus (P_c - P_a) pi r^2, Eq. (1)"),
    output("chamber.p", vr::CHAMBER_P, "Pa", Some("MPa"), Reading::Now(Quantity::Pressure),
        "Absolute pressure in the high-pressure chamber, P_c of Eq. (20)"),
    output("leakage.Q", vr::LEAKAGE_Q, "m3/s", Some("mm3/s"), Reading::Now(Quantity::LeakageFlow),
        "Leakage flow out of the chamber through the plunger clearance, Eq. (7)"),
    output("checkValve.Q", vr::CHECK_VALVE_Q, "m3/s", Some("mm3/s"), Reading::Now(Quantity::CheckValveFlow),
        "Flow through the check valve into the chamber (negative: reverse flow before the ball seats), Eq. (3)"),
    output("checkValve.x", vr::CHECK_VALVE_X, "m", Some("mm"), Reading::Now(Quantity::BallLift),
        "Check-ball lift off its seat, X_B of Eq. (2)"),
    output("checkValve.v", vr::CHECK_VALVE_V, "m/s", None, Reading::Now(Quantity::BallVelocity),
        "Check-ball velocity (opening positive)"),
    output("relief.Q", vr::RELIEF_Q, "m3/s", Some("mm3/s"), Reading::Now(Quantity::ReliefFlow),
        "Flow through the relief valve (0 when relief.enabled is false)"),
    output("chamber.V", vr::CHAMBER_V, "m3", Some("mm3"), Reading::Now(Quantity::Volume),
        "Oil volume of the high-pressure chamber including the plunger bore's, V_c of Eq. (18)"),
    output("oil.bulkModulus", vr::OIL_BULK_MODULUS, "Pa", Some("MPa"), Reading::Now(Quantity::BulkModulus),
        "Effective bulk modulus of the oil-air mixture in the chamber, E_Res of Eq. (9)"),
    output("oil.mu", vr::OIL_MU, "Pa.s", Some("mPa.s"), Reading::Now(Quantity::Viscosity),
        "Dynamic viscosity of the oil at oil.T (ASTM D341 Walther line)"),
    output("oil.rho", vr::OIL_RHO, "kg/m3", None, Reading::Now(Quantity::Density),
        "Oil density at oil.T"),
    output("oil.freeAir", vr::OIL_FREE_AIR, "1", None, Reading::Now(Quantity::FreeAir),
        "Free-air volume fraction of the chamber's oil at oil.airReferencePressure: oil.airContent plus released dissolved air"),
    output("plunger.dF_ds", vr::PLUNGER_DF_DS, "N/m", Some("N/mm"), Reading::LastStep,
        "Step Jacobian K = d plunger.F(t+h) / d plunger.s(t) of the last communication step from t to t+h, the inputs held as the FMU holds them (stroke plunger.s + plunger.v tau, with the velocity's derivative if set; supply.p and oil.T held): spring.k plus the chamber pressure's response, from the integrator's sensitivities. Before the first step spring.k (a step of zero length); 0 while stepJacobian.enabled is false. Not FMI's instantaneous directional derivative, whose d plunger.F/d plunger.s is spring.k alone (the pressure is a state)"),
    output("plunger.dF_dv", vr::PLUNGER_DF_DV, "N.s/m", Some("N.s/mm"), Reading::LastStep,
        "Step Jacobian C = d plunger.F(t+h) / d plunger.v(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds: spring.k h plus the chamber pressure's response. Before the first step, and while stepJacobian.enabled is false, 0"),
    output("chamber.dp_ds", vr::CHAMBER_DP_DS, "Pa/m", Some("MPa/mm"), Reading::LastStep,
        "Step Jacobian d chamber.p(t+h) / d plunger.s(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds. Before the first step, and while stepJacobian.enabled is false, 0"),
    output("chamber.dp_dv", vr::CHAMBER_DP_DV, "Pa.s/m", Some("MPa.s/mm"), Reading::LastStep,
        "Step Jacobian d chamber.p(t+h) / d plunger.v(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds. Before the first step, and while stepJacobian.enabled is false, 0"),
    output("plunger.FMean", vr::PLUNGER_FMEAN, "N", None, Reading::LastStep,
        "Mean of plunger.F over the last communication step from t to t+h, (1/h) int F dt, the inputs held as the FMU holds them (stroke plunger.s + plunger.v tau, with the velocity's derivative if set): h plunger.FMean is the impulse the tensioner gave the guide over the step, and with the stroke on that path the work it took is h plunger.FMean plunger.v. Always computed. Before the first step plunger.F at the current time (a step of zero length)"),
    output("plunger.dFMean_ds", vr::PLUNGER_DFMEAN_DS, "N/m", Some("N/mm"), Reading::LastStep,
        "d plunger.FMean / d plunger.s(t) of the last communication step, the inputs held as for plunger.FMean: spring.k plus the mean pressure's response, from the integrator's sensitivities. Before the first step spring.k (a step of zero length); 0 while stepJacobian.enabled is false"),
    output("plunger.dFMean_dv", vr::PLUNGER_DFMEAN_DV, "N.s/m", Some("N.s/mm"), Reading::LastStep,
        "d plunger.FMean / d plunger.v(t) of the last communication step, the inputs held as for plunger.FMean: spring.k h/2 plus the mean pressure's response. Before the first step, and while stepJacobian.enabled is false, 0"),
    output("plunger.stroke", vr::PLUNGER_STROKE, "m", Some("mm"), Reading::Now(Quantity::Stroke),
        "Plunger stroke the FMU computes with (compression positive): with plunger.forceDriven its own state, integrated from Eq. (1); otherwise plunger.s (at a step's end the held motion's end)"),
    output("plunger.velocity", vr::PLUNGER_VELOCITY, "m/s", None, Reading::Now(Quantity::Velocity),
        "Plunger velocity the FMU computes with: with plunger.forceDriven its own state; otherwise plunger.v"),
    output("plunger.FMax", vr::PLUNGER_FMAX, "N", None, Reading::LastStep,
        "Largest plunger.F over the last communication step, at the integrator's own steps (which resolve the impacts of the plunger on its oil column a host's step may fall between). Before the first step plunger.F"),
];

const fn local(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    reading: Reading,
    description: &'static str,
) -> Variable {
    computed(Causality::Local, name, vr, unit, None, reading, description)
}

/// Model Exchange's continuous states, `model::tensioner::State` in its order, then their
/// derivatives in the same order (docs/model-exchange.md). A Co-Simulation instance reads
/// them from its integrator's state (not while it moves the plunger itself).
pub const LOCALS: &[Variable] = &[
    local("chamber.logp", vr::CHAMBER_LOGP, "1", Reading::State(0),
        "Model Exchange state: ln(chamber.p / 1e5 Pa), the chamber pressure on a log scale (it stays positive whatever the host's integrator tries)"),
    local("checkValve.ball.x", vr::BALL_X, "m", Reading::State(1),
        "Model Exchange state: check-ball lift X_B of Eq. (2) (held at 0 on the seat, at checkValve.xMax on the stop)"),
    local("checkValve.ball.v", vr::BALL_V, "m/s", Reading::State(2),
        "Model Exchange state: check-ball velocity dX_B/dt (held at 0 on the seat and on the stop)"),
    local("chamber.freeAir", vr::CHAMBER_FREE_AIR, "1", Reading::State(3),
        "Model Exchange state: free-air volume fraction of the chamber's oil at oil.airReferencePressure (oil.freeAir)"),
    local("der(chamber.logp)", vr::DER_CHAMBER_LOGP, "1/s", Reading::Derivative(0),
        "d chamber.logp / dt = (E_Res / p) dV/dt / V of Eq. (20)"),
    local("der(checkValve.ball.x)", vr::DER_BALL_X, "m/s", Reading::Derivative(1),
        "d checkValve.ball.x / dt"),
    local("der(checkValve.ball.v)", vr::DER_BALL_V, "m/s2", Reading::Derivative(2),
        "d checkValve.ball.v / dt: the ball's force balance of Eq. (2) over its mass"),
    local("der(chamber.freeAir)", vr::DER_CHAMBER_FREE_AIR, "1/s", Reading::Derivative(3),
        "d chamber.freeAir / dt: release and absorption of dissolved air, and refill with supply oil"),
    // No unit: an indicator is a length in flight and a force at a contact; its sign is what
    // counts (src/fmi2/model_exchange.rs).
    local("checkValve.seatIndicator", vr::SEAT_INDICATOR, "", Reading::Indicator(0),
        "Model Exchange event indicator 0, the seat's surface: in flight the ball's lift in m (an impact when it reaches 0), on the seat minus the opening force in N (lift-off when it turns negative), on the stop checkValve.xMax"),
    local("checkValve.stopIndicator", vr::STOP_INDICATOR, "", Reading::Indicator(1),
        "Model Exchange event indicator 1, the stop's surface: in flight checkValve.xMax minus the lift in m (an impact at 0), on the stop the force holding the ball there in N (release when negative), on the seat checkValve.xMax"),
];

/// The outputs that describe the last communication step rather than the current time: the
/// step Jacobian, with the derivatives of the step's mean force. Setting an input does not
/// change them. (`plunger.FMean` describes the last step too, but before the first step it is
/// `plunger.F`, which depends on `plunger.s` directly: it is not in this list.)
pub const STEP_JACOBIAN: [u32; 6] = [
    vr::PLUNGER_DF_DS,
    vr::PLUNGER_DF_DV,
    vr::CHAMBER_DP_DS,
    vr::CHAMBER_DP_DV,
    vr::PLUNGER_DFMEAN_DS,
    vr::PLUNGER_DFMEAN_DV,
];

/// The inputs a parameter set may carry and a rig holds constant: the operating point.
pub const OPERATING: [u32; 2] = [vr::SUPPLY_P, vr::OIL_T];

/// The rows of [`OPERATING`].
pub fn operating_inputs() -> impl Iterator<Item = &'static Variable> {
    OPERATING
        .iter()
        .map(|&r| by_vr(r).expect("the operating inputs are in the table"))
}

/// Every variable, in the order of `modelDescription.xml`: inputs, outputs, parameters,
/// Model Exchange's states and derivatives (last, so that their rows renumber nothing).
pub fn all() -> impl Iterator<Item = &'static Variable> {
    INPUTS
        .iter()
        .chain(OUTPUTS.iter())
        .chain(PARAMETERS.iter())
        .chain(LOCALS.iter())
}

/// The variable with value reference `vr`.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    all().find(|v| v.vr == vr)
}

/// The output row with value reference `vr`.
pub fn output_by_vr(vr: u32) -> Option<&'static Variable> {
    OUTPUTS.iter().find(|v| v.vr == vr)
}

/// The variable called `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    all().find(|v| v.name == name)
}

/// A parameter value that is not admissible, with the variable's name and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// FMI name of the offending variable (or of the first of two inconsistent ones).
    pub name: String,
    /// What is wrong, in words.
    pub reason: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.name, self.reason)
    }
}

impl std::error::Error for ParamError {}

impl Params {
    /// Sets the parameter `vr` after checking its range; names the variable on error.
    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), ParamError> {
        let var = PARAMETERS
            .iter()
            .find(|v| v.vr == vr)
            .ok_or_else(|| ParamError {
                name: format!("value reference {}", vr),
                reason: "is not a parameter".into(),
            })?;
        var.range.check(value).map_err(|reason| ParamError {
            name: var.name.into(),
            reason,
        })?;
        *self.slot(vr).expect("every PARAMETERS row has a slot") = value;
        Ok(())
    }

    /// Sets the parameter called `name` (FMI name) after checking its range.
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let var = PARAMETERS
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| ParamError {
                name: name.into(),
                reason: "is not a parameter of this model".into(),
            })?;
        self.set(var.vr, value)
    }

    /// Checks every range and the relations between parameters that single ranges miss.
    pub fn validate(&self) -> Result<(), ParamError> {
        for var in PARAMETERS {
            let value = self.get(var.vr).expect("every PARAMETERS row has a value");
            var.range.check(value).map_err(|reason| ParamError {
                name: var.name.into(),
                reason,
            })?;
        }
        let err = |name: &str, reason: String| {
            Err(ParamError {
                name: name.into(),
                reason,
            })
        };
        if self.cv_d_seat >= 2.0 * self.cv_r_ball {
            return err(
                "checkValve.dSeat",
                format!(
                    "seat diameter {} m must be smaller than the ball diameter {} m",
                    self.cv_d_seat,
                    2.0 * self.cv_r_ball
                ),
            );
        }
        if self.plunger_r_inner >= self.plunger_r {
            return err(
                "plunger.rInner",
                format!(
                    "inner radius {} m must be smaller than the outer radius {} m",
                    self.plunger_r_inner, self.plunger_r
                ),
            );
        }
        if self.oil_nu40 <= self.oil_nu100 {
            return err(
                "oil.nu40",
                format!(
                    "viscosity at 40 degC ({} m2/s) must exceed the one at 100 degC ({} m2/s)",
                    self.oil_nu40, self.oil_nu100
                ),
            );
        }
        Ok(())
    }

    /// Boolean view of a flag parameter.
    pub fn flag(value: f64) -> bool {
        value != 0.0
    }
}

/// FMI model identifier: the binaries are `HydraulicTensioner.so` / `.dll`.
pub const MODEL_IDENTIFIER: &str = "HydraulicTensioner";

/// FMI instantiation token (GUID). Change it whenever a value reference, a causality or a
/// unit in this table changes, so that importers holding an old description are refused;
/// `tests/variable_table.rs` pins it to the table's structure and fails when one changes
/// without the other.
pub const GUID: &str = "{6b1f6f5e-3c0e-4d2a-9a57-5e2c7a1d0009}";

#[cfg(test)]
mod tests {
    use super::Range;

    #[test]
    fn a_positive_range_refuses_zero_subnormals_and_the_excess() {
        let r = Range::Positive(1e-3);
        assert!(r.check(f64::MIN_POSITIVE).is_ok());
        assert!(r.check(1e-3).is_ok());
        let subnormal = r.check(5e-324).unwrap_err();
        assert!(subnormal.contains("subnormal"), "{}", subnormal);
        assert!(r.check(0.0).unwrap_err().contains("outside (0, 0.001]"));
        assert!(r.check(2e-3).is_err());
        assert!(r
            .check(f64::NAN)
            .unwrap_err()
            .contains("not a finite number"));
    }
}
