//! SHKJET as a deck module: circular jet shock-cell noise (manual 8.5;
//! physics and the resolution of the printed method's two open points in
//! [`crate::shock_cell`]). The code is anopp's (ANOPP's own module name
//! was not found in the public record).
//!
//! Input `jet_parameters` as SGLJET's (see [`crate::modules`]), plus the
//! fully expanded jet Mach number `mach` (JNP's column; M_j). Where
//! M_j ≤ 1 the levels are the table floor (no shock noise).
//!
//! Output `source_noise` as SGLJET's.

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::{Dim, Error, Result, Table};

use super::{
    check_source_input, engine_source_params, jet_inclination, read_state, Axes, Quantity,
    Reference, SpectraOut, JET_AREA, JET_TOTAL_TEMPERATURE, SOURCE_NOISE_OUT, SOURCE_VARIABLES,
};
use crate::shock_cell::{shock_msp_star, ShockJet, DEFAULT_SHOCK_CELLS};

/// The SHKJET deck module.
pub struct Shkjet;

const PARAMS: &[ParamSpec] = &engine_source_params::<10>(&[
    jet_inclination(
        "jet inclination δ to the engine inlet axis, degrees (−90 … 90), in the convective factor (1 − M∞ cos(θ − δ))⁻⁴ (eq 1)",
    ),
    ParamSpec::new(
        "shock_cells",
        ParamKind::Int,
        ParamDefault::Int(DEFAULT_SHOCK_CELLS as i64),
        "number of shock cells N_s of the interference sum W (eq 6); default 8 as in pyNA (ANOPP's default not seen)",
    )
    .range(1.0, 50.0, Severity::Error),
]);

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "jet_parameters",
        "jet_parameters",
        "fully expanded jet by time_s: mach (M_j), velocity_{star|m_s}, area_fe_{star|m2}, total_temperature_{star|k} [, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3 without source_variables] (JNP's output)",
    ),
];

/// The quantities run reads (by these entries) from the `jet_parameters` table with
/// `StateAtTimes::stars` (checked at `anopp check` on a LOADed table).
const JET_QUANTITIES: [Quantity; 4] = [
    ("mach", Dim::None, Reference::One),
    ("velocity", Dim::Velocity, Reference::SoundSpeed),
    JET_AREA,
    JET_TOTAL_TEMPERATURE,
];

impl Module for Shkjet {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "SHKJET",
            title: "Circular Jet Shock-Cell Noise Module",
            section: "8.5",
            summary: "Broadband shock-associated noise of an imperfectly expanded circular jet, only where the \
             fully expanded jet Mach number M_j > 1 (manual 8.5): ⟨p²⟩* = 1.92e-3 A*/(4π r_s*²) (1 + W) \
             (1 − M∞cos(θ − δ))⁻⁴ β^η H(σ) (eq 1), β = √(M_j² − 1), η by eq 5, σ = 7.80 β (1 − M∞cos θ) \
             √A* f* (eq 3), W the band-averaged interference of N_s shock cells (eqs 6-7, without the \
             printed equation's extra b, which would break the coherent bound 1 + W ≤ N_s), C of \
             Table II read as C (a correlation coefficient, ≤ 1), log10 H of Table III (−0.2 for T_t* < \
             1.1, extrapolated linearly beyond the table with a warning); times the number of engines \
             and (ρ∞c∞²)². Elsewhere the levels are the −200 dB floor.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: SOURCE_NOISE_OUT,
        }
    }
    fn check(&self, params: &Params) -> Result<Vec<String>> {
        Axes::check(params)
    }
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        check_source_input(role, t, "jet_parameters", &JET_QUANTITIES)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let ax = Axes::read(ctx.params)?;
        let delta = ctx.params.real("inclination")?;
        let cells = ctx.params.int("shock_cells")? as usize;
        let (_, amb, st) = read_state(ctx, "jet_parameters")?;
        let [mj, v, area, tt] = st.stars(&amb, &ax, &JET_QUANTITIES)?;
        let radius_star = ax.radius_star();
        let mut spectra = SpectraOut::new(&ax, &amb);
        let mut extrapolated = 0usize;
        let mut supersonic = 0usize;
        for i in 0..amb.len() {
            for (what, x) in [
                ("jet Mach number M_j", mj[i]),
                ("jet velocity V*", v[i]),
                ("jet area A*", area[i]),
                ("jet total temperature T_t*", tt[i]),
            ] {
                if !(x.is_finite() && x > 0.0) {
                    return Err(Error::input(format!(
                        "SHKJET at {}: {what} = {x}: must be finite and > 0",
                        amb.at(i)
                    )));
                }
            }
            let s = ShockJet {
                jet_mach: mj[i],
                velocity_star: v[i],
                area_star: area[i],
                total_temperature_star: tt[i],
                aircraft_mach: amb.mach[i],
                inclination_deg: delta,
                shock_cells: cells,
            };
            supersonic += usize::from(s.jet_mach > 1.0);
            let fstar = ax.freqs_star(amb.sound_speed[i]);
            for (k, &th) in ax.thetas_deg.iter().enumerate() {
                let p = shock_msp_star(&s, th, &fstar, radius_star, &mut extrapolated);
                spectra.set(i, k, &p);
            }
            spectra.end_time(i);
        }
        if let Some(w) = st.warning(&amb) {
            ctx.warn(w);
        }
        if supersonic == 0 {
            ctx.warn("M_j ≤ 1 at every source time: no shock-cell noise (levels at the floor)");
        }
        if extrapolated > 0 {
            ctx.warn(format!(
                "{extrapolated} lookups with log10 σ beyond Table III (−0.8 … 2.5), log10 H extrapolated linearly"
            ));
        }
        let table = spectra.table("SHKJET")?;
        ctx.output("source_noise", table)
    }
}
