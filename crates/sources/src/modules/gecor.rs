//! GECOR as a deck module: combustion (core) noise by the GE method (manual
//! 8.2; physics in [`crate::combustion`]).
//!
//! Input `core_parameters` (see [`crate::modules`] for times and ambient):
//! `entrance_mass_flow_{star|kg_s}` (ṁ_i, re ρ∞c∞A_e),
//! `entrance_total_pressure_{star|pa}` (re p∞),
//! `entrance_total_temperature_{star|k}`, `exit_total_temperature_{star|k}`
//! (combustor entrance and exit, re T∞): CNP's output, or a combustor state
//! LOADed by `time_s`; for the GE transmission loss
//! `turbine_temperature_drop_{star|k}` (design turbine total-temperature
//! drop ΔT_des, re T∞) or the parameter `turbine_temperature_drop`; for the
//! P&W loss `turbine_impedance_ratio` or the parameter of that name.
//!
//! Output `source_noise` as SGLJET's. The code GECOR is the one issue 13
//! names for ANOPP's module (not confirmed by any public ANOPP listing
//! found).

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::{Dim, Error, Result, Table};

use super::{
    check_source_input, engine_source_params, read_state, Axes, Quantity, Reference, SpectraOut,
    SOURCE_NOISE_OUT, SOURCE_VARIABLES,
};
use crate::combustion::{combustion_msp_star, CombustorState, Directivity, TransmissionLoss};

/// The GECOR deck module.
pub struct Gecor;

const PARAMS: &[ParamSpec] = &engine_source_params::<12>(&[
    ParamSpec::new(
        "transmission_loss",
        ParamKind::Choice(&["ge", "pw"]),
        ParamDefault::Text("ge"),
        "turbine transmission loss: GE g_TT = ΔT_des*⁻⁴ (manual 8.2 eq 3), or P&W 0.8ζ/(1+ζ)² (Hultgren 2012; not in the 1982 manual)",
    ),
    ParamSpec::new(
        "turbine_temperature_drop",
        ParamKind::Real(Dim::Temperature),
        ParamDefault::Optional,
        "design turbine total-temperature drop ΔT_des (K) when core_parameters has no turbine_temperature_drop column (GE loss)",
    )
    .range(1.0, 3000.0, Severity::Error),
    ParamSpec::new(
        "turbine_impedance_ratio",
        ParamKind::Real(Dim::None),
        ParamDefault::Optional,
        "ζ = (ρc at turbine exit)/(ρc at turbine entrance) when core_parameters has no turbine_impedance_ratio column (P&W loss)",
    )
    .range(1e-6, 1e6, Severity::Error),
    ParamSpec::new(
        "directivity",
        ParamKind::Choice(&["anopp", "published"]),
        ParamDefault::Text("anopp"),
        "combustion directivity Table II with log10 D(170°) = −0.76, as NASA ANOPP computed (default, evidence in the crate docs), or as published (−0.80)",
    ),
]);

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "core_parameters",
        "core_parameters",
        "combustor state by time_s: entrance_mass_flow_{star|kg_s}, entrance_total_pressure_{star|pa}, entrance_total_temperature_{star|k}, exit_total_temperature_{star|k} [, turbine_temperature_drop_{star|k}, turbine_impedance_ratio; aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3 without source_variables] (CNP's output)",
    ),
];

/// The quantities run reads (by these entries) from the `core_parameters` table with
/// `StateAtTimes::stars` (checked at `anopp check` on a LOADed table).
const CORE_QUANTITIES: [Quantity; 4] = [
    ("entrance_mass_flow", Dim::MassFlow, Reference::MassFlow),
    (
        "entrance_total_pressure",
        Dim::Pressure,
        Reference::Pressure,
    ),
    (
        "entrance_total_temperature",
        Dim::Temperature,
        Reference::Temperature,
    ),
    (
        "exit_total_temperature",
        Dim::Temperature,
        Reference::Temperature,
    ),
];

impl Module for Gecor {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "GECOR",
            title: "Combustion Noise Module (GE)",
            section: "8.2",
            summary: "Broadband combustor noise by the GE method (manual 8.2): Π* = 8.85e-7 ṁ_i* \
             ((T_t,j* − T_t,i*)/T_t,i*)² p_t,i*² g_TT (eq 3) with the GE turbine transmission loss \
             g_TT = ΔT_des*⁻⁴ (or the P&W loss as an option); ⟨p²⟩* = Π*/(4π r_s*²) D(θ) S(f/f_p) \
             (1 − M∞cos θ)⁻⁴, f_p = 400 Hz/(1 − M∞cos θ) (eqs 1, 4; Tables II, III, linear, held at \
             the ends); times the number of engines and (ρ∞c∞²)². Departure: log10 D(170°) = −0.76 \
             instead of the tabulated −0.80 by default, as NASA ANOPP's STCA core spectra show (0.385 \
             dB above the table there in every band, at M∞ = 0 too). Validated against those spectra \
             (tests/sources_jet_core.rs).",
            params: PARAMS,
            inputs: INPUTS,
            outputs: SOURCE_NOISE_OUT,
        }
    }
    fn check(&self, params: &Params) -> Result<Vec<String>> {
        Axes::check(params)
    }
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        check_source_input(role, t, "core_parameters", &CORE_QUANTITIES)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let ax = Axes::read(p)?;
        let which = if p.text("directivity")? == "published" {
            Directivity::Published
        } else {
            Directivity::Anopp
        };
        let ge = p.text("transmission_loss")? == "ge";
        let (core, amb, st) = read_state(ctx, "core_parameters")?;
        let [m, pt, ti, tj] = st.stars(&amb, &ax, &CORE_QUANTITIES)?;
        let loss_arg: Vec<f64> = if ge {
            if st.has("turbine_temperature_drop", Dim::Temperature) {
                st.star(&amb, "turbine_temperature_drop", Dim::Temperature, |i| {
                    amb.temperature[i]
                })?
            } else if let Some(d) = p.opt_real("turbine_temperature_drop")? {
                amb.temperature.iter().map(|t| d / t).collect()
            } else {
                return Err(Error::input(format!(
                    "GECOR: the GE transmission loss needs the design turbine temperature drop: a turbine_temperature_drop_k or _star column in {}, or the parameter `turbine_temperature_drop`",
                    core.origin
                )));
            }
        } else if core.has("turbine_impedance_ratio") {
            st.star(&amb, "turbine_impedance_ratio", Dim::None, |_| 1.0)?
        } else if let Some(z) = p.opt_real("turbine_impedance_ratio")? {
            vec![z; amb.len()]
        } else {
            return Err(Error::input(format!(
                "GECOR: the P&W transmission loss needs ζ: a turbine_impedance_ratio column in {}, or the parameter `turbine_impedance_ratio`",
                core.origin
            )));
        };
        let radius_star = ax.radius_star();
        let mut spectra = SpectraOut::new(&ax, &amb);
        let mut outside = 0usize;
        for i in 0..amb.len() {
            let s = CombustorState {
                mass_flow_star: m[i],
                total_pressure_star: pt[i],
                entrance_temperature_star: ti[i],
                exit_temperature_star: tj[i],
                loss: if ge {
                    TransmissionLoss::Ge {
                        design_temperature_drop_star: loss_arg[i],
                    }
                } else {
                    TransmissionLoss::Pw {
                        impedance_ratio: loss_arg[i],
                    }
                },
                aircraft_mach: amb.mach[i],
            };
            s.check()
                .map_err(|e| Error::input(format!("GECOR at {}: {}", amb.at(i), e.0)))?;
            for (k, &th) in ax.thetas_deg.iter().enumerate() {
                let v = combustion_msp_star(&s, th, &ax.freqs_hz, radius_star, which, &mut outside);
                spectra.set(i, k, &v);
            }
            spectra.end_time(i);
        }
        if let Some(w) = st.warning(&amb) {
            ctx.warn(w);
        }
        if outside > 0 {
            ctx.warn(format!(
                "{outside} spectrum lookups with f/f_p outside Table III (log10 −1.1 … 1.6), held at the table edge"
            ));
        }
        let table = spectra.table("GECOR")?;
        ctx.output("source_noise", table)
    }
}
