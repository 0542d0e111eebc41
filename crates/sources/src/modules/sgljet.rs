//! SGLJET as a deck module: single-stream circular jet mixing noise (manual
//! 8.4, SAE ARP 876; physics in [`crate::jet_mixing`]).
//!
//! Input `jet_parameters` (see [`crate::modules`] for times and ambient):
//! `velocity_{star|m_s}` (V_j, re c∞), `density_{star|kg_m3}` (ρ_j, re
//! ρ∞), `area_fe_{star|m2}` (fully expanded area, re A_e),
//! `total_temperature_{star|k}` (re T∞): JNP's output, or a jet state
//! LOADed by `time_s`. Optional input `source_variables`.
//!
//! Output `source_noise`: `source_time_s, band_hz, theta_deg, spl_db,
//! source_radius_m` (lossless 1/3-octave SPL at r_s, all engines), with
//! `msp_star` (ANOPP's ⟨p²⟩* of one engine) when `normalised = true`.
//! p² = N ⟨p²⟩* (ρ∞c∞²)².
//!
//! The code SGLJET is the one issue 13 names for ANOPP's module; a search
//! of the public record (code and pages corpora) found no ANOPP deck or
//! listing that confirms it.

use anopp_core::module::{Context, Module, ModuleInfo, ParamSpec, Params, TableSlot};
use anopp_core::{Dim, Error, Result, Table};

use super::{
    check_source_input, engine_source_params, jet_inclination, read_state, Axes, Quantity,
    Reference, SpectraOut, JET_AREA, JET_TOTAL_TEMPERATURE, SOURCE_NOISE_OUT, SOURCE_VARIABLES,
};
use crate::jet_mixing::{JetAtTime, JetState, OutsideTables};

/// The SGLJET deck module.
pub struct Sgljet;

const PARAMS: &[ParamSpec] = &engine_source_params::<9>(&[
    jet_inclination(
        "jet inclination δ to the engine inlet axis, degrees (−90 … 90), in the convective factor 1 − M∞ cos(θ − δ) (eq 8)",
    ),
]);

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "jet_parameters",
        "jet_parameters",
        "fully expanded jet by time_s: velocity_{star|m_s}, density_{star|kg_m3}, area_fe_{star|m2}, total_temperature_{star|k} [, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3 without source_variables] (JNP's output)",
    ),
];

/// The quantities run reads (by these entries) from the `jet_parameters` table with
/// `StateAtTimes::stars` (checked at `anopp check` on a LOADed table).
const JET_QUANTITIES: [Quantity; 4] = [
    ("velocity", Dim::Velocity, Reference::SoundSpeed),
    ("density", Dim::Density, Reference::Density),
    JET_AREA,
    JET_TOTAL_TEMPERATURE,
];

impl Module for Sgljet {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "SGLJET",
            title: "Single-Stream Circular Jet Noise Module",
            section: "8.4",
            summary: "Shock-free mixing noise of a single circular jet with flight effects by the SAE ARP 876 \
             method (manual 8.4): acoustic power Π* = 6.67e-5 ρ*^ω V*⁸ P(V*) (eq 3; Tables II, III), \
             directivity D(θ, V*) (Table IV), Strouhal number S = f*D_j*/(ξ(V* − M∞)) with ξ of Table V, \
             spectral function F(S, θ, T_t*, V*) (Table VI, quadrilinear), forward-velocity index m(θ) \
             (Table VII); ⟨p²⟩* = Π* A*/(4π r_s*²) D F (1 − M∞cos(θ − δ))⁻¹ ((V* − M∞)/V*)^m (eq 8), \
             times the number of engines and (ρ∞c∞²)². Tables from pyNA (MIT), which cites Part 2. \
             Outside a table the value is held at its edge and a warning counts the lookups (pyNA \
             extrapolates F linearly in T_t* instead: a departure). V* ≤ M∞ is an error. Validated \
             against NASA ANOPP's STCA jet spectra (tests/sources_jet_core.rs).",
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
        let (_, amb, st) = read_state(ctx, "jet_parameters")?;
        let [v, rho, area, tt] = st.stars(&amb, &ax, &JET_QUANTITIES)?;
        let radius_star = ax.radius_star();
        let mut spectra = SpectraOut::new(&ax, &amb);
        let mut out = OutsideTables::default();
        for i in 0..amb.len() {
            let s = JetState {
                velocity_star: v[i],
                density_star: rho[i],
                area_star: area[i],
                total_temperature_star: tt[i],
                aircraft_mach: amb.mach[i],
                inclination_deg: delta,
            };
            s.check()
                .map_err(|e| Error::input(format!("SGLJET at {}: {}", amb.at(i), e.0)))?;
            let fstar = ax.freqs_star(amb.sound_speed[i]);
            let mut at = JetAtTime::new(&s, &fstar, radius_star);
            for (k, &th) in ax.thetas_deg.iter().enumerate() {
                spectra.set(i, k, at.msp_star(th, &mut out));
            }
            spectra.end_time(i);
        }
        if let Some(w) = st.warning(&amb) {
            ctx.warn(w);
        }
        if out.any() {
            ctx.warn(format!(
                "lookups outside the 8.4 tables, values held at the table edge: {} with log10 V* outside −0.4 … 0.4 (Tables II–IV), {} with T_t* outside 1 … 3.5 and {} with log10 S outside −2 … 2.5 (Table VI), {} with V* above 2.5 (Table V)",
                out.velocity, out.temperature, out.strouhal, out.strouhal_correction
            ));
        }
        let table = spectra.table("SGLJET")?;
        ctx.output("source_noise", table)
    }
}
