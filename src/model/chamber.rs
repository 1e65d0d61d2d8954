//! Volume and pressure of the high-pressure chamber, Eqs. (18)-(20).
//!
//! With the stroke `s` positive into the housing, `V = V0 - A s` (Eq. (18) with `X_p = -s`)
//! and mass conservation of the mixture gives
//! `dp/dt = E_Res / V (Q_in - Q_out - dV/dt)`, `dV/dt = -A v`.
//! The paper's Eqs. (19)-(20) carry two sign slips (the volume rate and the leading minus of
//! Eq. (20)); compressing the chamber must raise the pressure, which fixes both
//! (docs/physics.md).

/// Oil volume (m3) at `s = 0`: the chamber `v0` of Table 1 plus the oil in the hollow
/// plunger's bore of radius `r_inner` and depth `bore_depth`, which moves with the plunger and
/// so adds volume (compliance, entrained air) but no hydraulic area.
pub fn oil_volume(v0: f64, r_inner: f64, bore_depth: f64) -> f64 {
    v0 + std::f64::consts::PI * r_inner * r_inner * bore_depth
}

/// Chamber volume (m3) at stroke `s`.
pub fn volume(v0: f64, area: f64, s: f64) -> f64 {
    v0 - area * s
}

/// `Err` if the plunger at stroke `s` would leave no chamber: `chamber.V0 - pi r^2 s` must stay
/// positive (the oil in the plunger's bore moves with it and does not count). The one check
/// of the stroke against the chamber, for the FMU's inputs and the rig's amplitude alike.
pub fn check_stroke(params: &crate::variables::Params, s: f64) -> Result<(), String> {
    let left = volume(params.chamber_v0, super::plunger::area(params.plunger_r), s);
    if left > 0.0 {
        return Ok(());
    }
    Err(format!(
        "plunger.s: {} m would leave a chamber volume of {:e} m3 (chamber.V0 = {:e} m3, plunger.r = {} m); it must stay positive, below {:e} m",
        s,
        left,
        params.chamber_v0,
        params.plunger_r,
        params.chamber_v0 / super::plunger::area(params.plunger_r)
    ))
}

/// Net volume flow (m3/s) that compresses the mixture: inflows minus outflows plus the volume
/// swept by the plunger, `Q_in - Q_out + A v`.
pub fn compression_flow(q_in: f64, q_out: f64, area: f64, v: f64) -> f64 {
    q_in - q_out + area * v
}

#[cfg(test)]
mod tests {
    #[test]
    fn compression_shrinks_volume_and_adds_flow() {
        let a = 78.54e-6;
        assert!((super::volume(392.7e-9, a, 1e-3) - (392.7e-9 - 78.54e-9)).abs() < 1e-18);
        assert!(super::compression_flow(0.0, 0.0, a, 0.1) > 0.0);
    }

    #[test]
    fn plunger_bore_adds_its_oil() {
        // 392.7 mm3 + pi (4 mm)^2 10 mm = 392.7 + 502.654 82 mm3.
        let v = super::oil_volume(392.7e-9, 4e-3, 10e-3);
        assert!((v / 895.354_825e-9 - 1.0).abs() < 1e-9, "{}", v);
        assert_eq!(super::oil_volume(392.7e-9, 4e-3, 0.0), 392.7e-9);
    }
}
