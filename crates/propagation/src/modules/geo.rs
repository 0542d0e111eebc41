//! GEO as a deck module (manual 2.2): observers, source systems and the
//! window settings from the deck, the flight path and atmosphere from the
//! data base, `crate::geo::observer_geometry` per observer and system.
//!
//! # Inputs
//! - `flight_path` table: `time_s, x_m, y_m` and `z_m` (Earth-fixed flight
//!   axes, z down) or `altitude_m` (height above the runway, = −z); body
//!   Euler angles `body_psi_deg, body_theta_deg, body_phi_deg` and wind-axis
//!   angles relative to the body `wind_psi_deg, wind_theta_deg,
//!   wind_phi_deg`, each 0 when absent. A path that gives `alpha_deg` and
//!   `flight_path_angle_deg` instead (as trajectory files usually do) gets
//!   body pitch θ_b = γ + α and wind pitch relative to the body −α.
//! - `atmosphere` table: mean sound speed for eq (20), ground altitude.
//! - observers: `observers = [{ name = "lateral", x = 3756.66, y = 450.0,
//!   height = 1.2192 }, …]` in the deck's units (x along the runway, y to the
//!   left as eq (2) implies, height above ground), or an `observers` table
//!   (`observer, x_m, y_m, height_m`).
//! - source coordinate systems: `body` and `wind` always; more with
//!   `sources = [{ name = "engine", psi = 0.0, theta = 3.0, phi = 0.0,
//!   dx = 0.0, dy = 0.0, dz = -4.0 }]` (Euler angles in degrees relative to
//!   the body, position offset in body axes from the aircraft reference point).
//!
//! # Output `geometry`
//! `observer, source, time_s` (reception), `emission_time_s, distance_m,
//! polar_deg, azimuth_deg, elevation_deg, source_height_m,
//! observer_height_m`, by observer (deck order), source system (body, wind,
//! user order) and time.

use anopp_core::flight_path::FlightPath;
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema::{self, real_column};
use anopp_core::table::{Column, LabelsBuilder, Table};
use anopp_core::units::Dim;
use anopp_core::value::Value;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

use crate::geo::{observer_geometry, GeometryOptions, GeometryPoint, Observer, SourceSystem};

pub struct Geo;

/// The reception-grid and window parameters, shared with the footprint module.
pub const WINDOW_PARAMS: [ParamSpec; 5] = [
    ParamSpec::new(
        "delta_t",
        ParamKind::Real(Dim::Time),
        ParamDefault::Real(0.5),
        "reception time increment Δt",
    )
    .range(0.1, 2.0, Severity::Warn)
    .limits(1e-3, 60.0),
    ParamSpec::new(
        "delta_db",
        ParamKind::Real(Dim::Decibel),
        ParamDefault::Real(20.0),
        "window: ΔdB below the closest approach (spherical spreading)",
    )
    .range(10.0, 30.0, Severity::Warn),
    ParamSpec::new(
        "t_initial",
        ParamKind::Real(Dim::Time),
        ParamDefault::Real(0.0),
        "initial flight time t_1",
    )
    .range(0.0, 1e5, Severity::Error),
    ParamSpec::new(
        "t_final",
        ParamKind::Real(Dim::Time),
        ParamDefault::Real(1e5),
        "final flight time t_n",
    )
    .range(0.0, 1e5, Severity::Error),
    ParamSpec::new(
        "time_anchor",
        ParamKind::Choice(&["closest-approach", "zero"]),
        ParamDefault::Text("closest-approach"),
        "reception grid through the closest approach's reception time, or through t = 0",
    ),
];

/// GEO's extra source systems, shared with the footprint module.
pub const SOURCES_PARAM: ParamSpec = ParamSpec::new(
    "sources",
    ParamKind::Any,
    ParamDefault::Optional,
    "extra source systems: [{ name, psi, theta, phi (deg, relative to body), dx, dy, dz (body axes) }]",
);

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "observers",
        ParamKind::Any,
        ParamDefault::Optional,
        "observers: [{ name, x, y, height }] in deck length units (or an `observers` input table)",
    ),
    SOURCES_PARAM,
    WINDOW_PARAMS[0],
    WINDOW_PARAMS[1],
    WINDOW_PARAMS[2],
    WINDOW_PARAMS[3],
    WINDOW_PARAMS[4],
];

const INPUTS: &[TableSlot] = &[
    TableSlot::required(
        "flight_path",
        "flight_path",
        "time_s, x_m, y_m, z_m or altitude_m, body_psi_deg, body_theta_deg, body_phi_deg, wind_psi_deg, wind_theta_deg, wind_phi_deg (each 0 when absent; or alpha_deg + flight_path_angle_deg for the pitch angles)",
    ),
    TableSlot::required(
        "atmosphere",
        "atmosphere",
        "ATM output (mean sound speed, ground altitude)",
    ),
    TableSlot::optional(
        "observers",
        "observers",
        "observer, x_m, y_m, height_m (instead of the `observers` key)",
    ),
];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "geometry",
    "geometry",
    "observer, source, time_s, emission_time_s, distance_m, polar_deg, azimuth_deg, elevation_deg, source_height_m, observer_height_m",
)];

fn num(
    v: &Value,
    key: &str,
    p: &Params,
    at: &anopp_core::Location,
    dim: Dim,
    default: Option<f64>,
) -> Result<f64> {
    match v.get(key) {
        Some((x, l)) => x
            .as_f64()
            .filter(|x| x.is_finite())
            .map(|x| dim.to_si(x, p.units))
            .ok_or_else(|| {
                Error::input(format!(
                    "{l}: `{key}` must be a number, found {}",
                    x.type_name()
                ))
            }),
        None => default.ok_or_else(|| Error::input(format!("{at}: needs `{key}`"))),
    }
}

fn check_keys(v: &Value, allowed: &[&str], at: &anopp_core::Location, what: &str) -> Result<()> {
    match v {
        Value::Table(entries) => {
            for (k, _, l) in entries {
                if !allowed.contains(&k.as_str()) {
                    let hint = anopp_core::value::closest(k, allowed.iter().copied())
                        .map(|c| format!("; did you mean `{c}`?"))
                        .unwrap_or_default();
                    return Err(Error::input(format!(
                        "{l}: unknown key `{k}` in {what}{hint}"
                    )));
                }
            }
            Ok(())
        }
        other => Err(Error::input(format!(
            "{at}: {what} must be a table {{ … }}, found {}",
            other.type_name()
        ))),
    }
}

pub fn observers_from_params(p: &Params, table: Option<&Table>) -> Result<Vec<Observer>> {
    let mut out = Vec::new();
    match (p.raw("observers")?, table) {
        (Some(_), Some(_)) => {
            return Err(Error::input(format!(
                "{}: give observers as a key or a table, not both",
                p.where_("observers")
            )))
        }
        (Some(Value::Array(items)), None) => {
            for (v, l) in items {
                check_keys(v, &["name", "x", "y", "height"], l, "an observer")?;
                let name = match v.get("name") {
                    Some((Value::Str(s), _)) => s.clone(),
                    Some((_, l)) => {
                        return Err(Error::input(format!(
                            "{l}: observer `name` must be a string"
                        )))
                    }
                    None => format!("observer_{}", out.len() + 1),
                };
                out.push(Observer {
                    name,
                    x_m: num(v, "x", p, l, Dim::Length, None)?,
                    y_m: num(v, "y", p, l, Dim::Length, Some(0.0))?,
                    height_m: num(v, "height", p, l, Dim::Length, Some(0.0))?,
                });
            }
        }
        (Some(other), None) => {
            return Err(Error::input(format!(
                "{}: expected an array of {{ name, x, y, height }}, found {}",
                p.where_("observers"),
                other.type_name()
            )))
        }
        (None, Some(t)) => {
            let names = t.text(schema::OBSERVER)?;
            let (x, y, h) = (
                t.real(schema::X_M)?,
                t.real(schema::Y_M)?,
                t.real(schema::HEIGHT_M)?,
            );
            for i in 0..t.rows() {
                out.push(Observer {
                    name: names[i].clone(),
                    x_m: x[i],
                    y_m: y[i],
                    height_m: h[i],
                });
            }
        }
        (None, None) => {
            return Err(Error::input(format!(
                "{}: GEO needs observers (key `observers` or an `observers` table)",
                p.module
            )))
        }
    }
    if out.is_empty() {
        return Err(Error::input(format!(
            "{}: no observers",
            p.where_("observers")
        )));
    }
    for (i, o) in out.iter().enumerate() {
        if out[..i].iter().any(|q| q.name == o.name) {
            return Err(Error::input(format!(
                "{}: observer name `{}` is used twice",
                p.where_("observers"),
                o.name
            )));
        }
        if o.height_m < 0.0 {
            return Err(Error::input(format!(
                "{}: observer `{}` is below the ground",
                p.where_("observers"),
                o.name
            )));
        }
    }
    Ok(out)
}

pub fn systems_from_params(p: &Params) -> Result<Vec<SourceSystem>> {
    let mut out = vec![
        SourceSystem {
            name: "body".into(),
            euler_rad: Some([0.0; 3]),
            offset_m: [0.0; 3],
        },
        SourceSystem {
            name: "wind".into(),
            euler_rad: None,
            offset_m: [0.0; 3],
        },
    ];
    match p.raw("sources")? {
        None => {}
        Some(Value::Array(items)) => {
            for (v, l) in items {
                check_keys(
                    v,
                    &["name", "psi", "theta", "phi", "dx", "dy", "dz"],
                    l,
                    "a source system",
                )?;
                let name = match v.get("name") {
                    Some((Value::Str(s), _)) => s.clone(),
                    _ => {
                        return Err(Error::input(format!(
                            "{l}: a source system needs `name = \"...\"`"
                        )))
                    }
                };
                if out.iter().any(|s| s.name == name) {
                    return Err(Error::input(format!(
                        "{l}: source system `{name}` is defined twice"
                    )));
                }
                let a = |k: &str| num(v, k, p, l, Dim::Angle, Some(0.0)).map(f64::to_radians);
                let d = |k: &str| num(v, k, p, l, Dim::Length, Some(0.0));
                out.push(SourceSystem {
                    name,
                    euler_rad: Some([a("psi")?, a("theta")?, a("phi")?]),
                    offset_m: [d("dx")?, d("dy")?, d("dz")?],
                });
            }
        }
        Some(other) => {
            return Err(Error::input(format!(
                "{}: expected an array of source systems, found {}",
                p.where_("sources"),
                other.type_name()
            )))
        }
    }
    Ok(out)
}

/// Grid and window settings from parameters (see [`WINDOW_PARAMS`]).
pub fn geometry_options(p: &Params) -> Result<GeometryOptions> {
    Ok(GeometryOptions {
        delta_t_s: p.real("delta_t")?,
        delta_db: p.real("delta_db")?,
        t_initial_s: p.real("t_initial")?,
        t_final_s: p.real("t_final")?,
        anchor_at_closest_approach: p.text("time_anchor")? == "closest-approach",
    })
}

impl Module for Geo {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "GEO",
            title: "Geometry Module",
            section: "2.2",
            summary: "Source-to-observer distance, polar and azimuthal directivity angles in each source coordinate \
             system (body, wind, and user systems with Euler angles and a position offset), and elevation \
             angle, on an even reception-time grid with the emission time of each point solved from \
             t_o = t_e + r/c̄ (eq 20, NOTES 2.2), over the window where spherical spreading keeps the level \
             within ΔdB of the closest approach (eqs 6-14).",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        if p.raw("observers")?.is_some() {
            observers_from_params(p, None)?;
        }
        systems_from_params(p)?;
        let o = geometry_options(p)?;
        if o.t_final_s <= o.t_initial_s {
            return Err(Error::input(format!(
                "{}: t_final must exceed t_initial",
                p.where_("t_final")
            )));
        }
        Ok(Vec::new())
    }
    /// LOADed inputs read as run reads them.
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        match role {
            "flight_path" => FlightPath::from_table(t).map(|_| ()),
            "atmosphere" => Atmosphere::from_table(t).map(|_| ()),
            "observers" => observers_from_params(p, Some(t)).map(|_| ()),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let path = FlightPath::from_table(ctx.input("flight_path")?)?;
        let atm = Atmosphere::from_table(ctx.input("atmosphere")?)?;
        let observers = observers_from_params(p, ctx.try_input("observers")?)?;
        let systems = systems_from_params(p)?;
        let opts = geometry_options(p)?;
        use rayon::prelude::*;
        let per_observer: Vec<Result<Vec<(usize, usize, GeometryPoint)>>> = observers
            .par_iter()
            .enumerate()
            .map(|(oi, o)| {
                let mut rows = Vec::new();
                for (si, s) in systems.iter().enumerate() {
                    for g in observer_geometry(&path, &atm, o, s, &opts)? {
                        rows.push((oi, si, g));
                    }
                }
                Ok(rows)
            })
            .collect();
        let mut cols: [Vec<f64>; 9] = Default::default();
        let (mut on, mut sn) = (LabelsBuilder::default(), LabelsBuilder::default());
        for rows in per_observer {
            for (oi, si, g) in rows? {
                on.push(&observers[oi].name);
                sn.push(&systems[si].name);
                for (c, v) in cols.iter_mut().zip([
                    g.reception_time_s,
                    g.emission_time_s,
                    g.distance_m,
                    g.polar_deg,
                    g.azimuth_deg,
                    g.elevation_deg,
                    g.source_height_m,
                    observers[oi].height_m,
                    0.0,
                ]) {
                    c.push(v);
                }
            }
        }
        let [t, te, r, th, ph, el, hs, ho, _] = cols;
        let table = Table::new("")
            .with(Column::text(schema::OBSERVER, on.finish()))
            .with(Column::text(schema::SOURCE, sn.finish()))
            .with(real_column(schema::TIME_S, Dim::Time, t))
            .with(real_column(schema::EMISSION_TIME_S, Dim::Time, te))
            .with(real_column(schema::DISTANCE_M, Dim::Length, r))
            .with(real_column(schema::POLAR_DEG, Dim::Angle, th))
            .with(real_column(schema::AZIMUTH_DEG, Dim::Angle, ph))
            .with(real_column(schema::ELEVATION_DEG, Dim::Angle, el))
            .with(real_column(schema::SOURCE_HEIGHT_M, Dim::Length, hs))
            .with(real_column(schema::OBSERVER_HEIGHT_M, Dim::Length, ho));
        ctx.output("geometry", table)
    }
}
