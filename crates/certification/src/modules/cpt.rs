//! CPT: the Annex 16 reference noise measurement points as an `observers`
//! table for GEO ([`crate::points`] for the definitions and sources).
//!
//! `points = "takeoff"` writes the flyover point (extended centreline,
//! `start_of_roll_x` + 6500 m) and the lateral search line: stations every
//! `lateral_step` from `start_of_roll_x + lateral_from` to
//! `start_of_roll_x + lateral_to` on y = +450 m (`lateral_side = "left"`,
//! GEO's +y), −450 m (`"right"`) or both. `points = "approach"` writes the
//! approach point, 2000 m before `threshold_x` on the extended centreline.
//! All at `height` (default 1.2 m).
//!
//! Output `observers`: `observer, x_m, y_m, height_m, point` (`point` is
//! `flyover`, `lateral` or `approach`). Names: `flyover`, `approach`,
//! `lateral_left_0001` … / `lateral_right_0001` … in increasing x (CER finds
//! the lateral maximum among the observers whose name starts with
//! `lateral`).

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::table::{Column, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use crate::points::{
    approach_x, FLYOVER_FROM_START_OF_ROLL_M, LATERAL_OFFSET_M, MICROPHONE_HEIGHT_M,
};

pub struct Cpt;

/// Most stations a lateral line may have (per side).
const MAX_STATIONS: usize = 2000;

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "points",
        ParamKind::Choice(&["takeoff", "approach"]),
        ParamDefault::Required,
        "which reference points: \"takeoff\" (flyover and the lateral line) or \"approach\"",
    ),
    ParamSpec::new(
        "start_of_roll_x",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(0.0),
        "x of the start of the takeoff roll in the flight path's axes (takeoff)",
    )
    .range(-1.0e5, 1.0e5, Severity::Error),
    ParamSpec::new(
        "threshold_x",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "x of the landing runway threshold (approach; needed there). The 3° reference path meets the ground 300 m beyond it",
    )
    .range(-1.0e5, 1.0e5, Severity::Error),
    ParamSpec::new(
        "lateral_from",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(0.0),
        "first lateral station, distance along the runway from the start of roll",
    )
    .range(-2.0e4, 2.0e4, Severity::Error),
    ParamSpec::new(
        "lateral_to",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(6500.0),
        "last lateral station, distance along the runway from the start of roll",
    )
    .range(-2.0e4, 2.0e4, Severity::Error),
    ParamSpec::new(
        "lateral_step",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(100.0),
        "spacing of the lateral stations (the maximum is resolved to half of it)",
    )
    .range(1.0, 2000.0, Severity::Error),
    ParamSpec::new(
        "lateral_side",
        ParamKind::Choice(&["left", "right", "both"]),
        ParamDefault::Text("left"),
        "side of the lateral line: left (+y in GEO's axes), right (−y) or both (a straight, symmetric path gives the same level on both)",
    ),
    ParamSpec::new(
        "height",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(MICROPHONE_HEIGHT_M),
        "microphone height above the ground (Annex 16: 1.2 m)",
    )
    .range(0.0, 20.0, Severity::Warn),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "observers",
    "observers",
    "observer, x_m, y_m, height_m, point",
)];

struct Row {
    name: String,
    x: f64,
    y: f64,
    point: &'static str,
}

fn stations(p: &Params) -> Result<Vec<f64>> {
    let (from, to, step) = (
        p.real("lateral_from")?,
        p.real("lateral_to")?,
        p.real("lateral_step")?,
    );
    if !(to > from) {
        return Err(Error::input(format!(
            "{}: must be beyond `lateral_from` ({} m), found {} m",
            p.where_("lateral_to"),
            from,
            to
        )));
    }
    // Stations from `from` in steps of `step`, the last at or before `to`
    // (to 1e-9 of a step, so 0 … 6500 by 100 includes 6500).
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    if n > MAX_STATIONS {
        return Err(Error::input(format!(
            "{}: {n} lateral stations per side; at most {MAX_STATIONS} (use a larger step)",
            p.where_("lateral_step")
        )));
    }
    Ok((0..n).map(|i| from + step * i as f64).collect())
}

impl Module for Cpt {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "CPT",
            title: "certification reference points (ICAO Annex 16 Vol. I)",
            section: "9.1",
            summary: "The reference noise measurement points of ICAO Annex 16 Vol. I Ch. 3 §3.3.1 as an `observers` table for GEO. points = \"takeoff\": the flyover point on the extended centreline 6500 m from the start of roll, and the lateral line 450 m from the centreline as stations every lateral_step from lateral_from to lateral_to (distances from the start of roll) on the left (+y), right or both sides; CER then takes the maximum along the line. points = \"approach\": the approach point on the extended centreline 2000 m before threshold_x (120 m below a 3° path meeting the ground 300 m beyond the threshold). Microphones at `height` (1.2 m). Sources: 14 CFR 36 §B36.3, old §C36.3 (harmonised with the Annex), annex16-check rows 5–8. Output: observer, x_m, y_m, height_m, point; names flyover, approach, lateral_left_0001…, lateral_right_0001… in increasing x.",
            params: PARAMS,
            inputs: &[],
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        match p.text("points")? {
            "approach" => {
                if p.opt_real("threshold_x")?.is_none() {
                    return Err(Error::input(format!(
                        "{}: points = \"approach\" needs `threshold_x` (x of the runway threshold)",
                        p.where_("points")
                    )));
                }
            }
            _ => {
                stations(p)?;
            }
        }
        Ok(Vec::new())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let mut rows = Vec::new();
        if p.text("points")? == "approach" {
            let th = p.opt_real("threshold_x")?.ok_or_else(|| {
                Error::input(format!("{}: needs `threshold_x`", p.where_("points")))
            })?;
            rows.push(Row {
                name: "approach".into(),
                x: approach_x(th),
                y: 0.0,
                point: "approach",
            });
        } else {
            let x0 = p.real("start_of_roll_x")?;
            rows.push(Row {
                name: "flyover".into(),
                x: x0 + FLYOVER_FROM_START_OF_ROLL_M,
                y: 0.0,
                point: "flyover",
            });
            let xs = stations(p)?;
            let sides: &[(&str, f64)] = match p.text("lateral_side")? {
                "left" => &[("left", 1.0)],
                "right" => &[("right", -1.0)],
                _ => &[("left", 1.0), ("right", -1.0)],
            };
            for (side, sign) in sides {
                for (i, x) in xs.iter().enumerate() {
                    rows.push(Row {
                        name: format!("lateral_{side}_{:04}", i + 1),
                        x: x0 + x,
                        y: sign * LATERAL_OFFSET_M,
                        point: "lateral",
                    });
                }
            }
        }
        let h = p.real("height")?;
        let t = Table::new(ctx.label.clone())
            .with(Column::text(
                "observer",
                rows.iter().map(|r| r.name.clone()).collect::<Vec<String>>(),
            ))
            .with(Column::real(
                "x",
                Dim::Length,
                rows.iter().map(|r| r.x).collect(),
            ))
            .with(Column::real(
                "y",
                Dim::Length,
                rows.iter().map(|r| r.y).collect(),
            ))
            .with(Column::real("height", Dim::Length, vec![h; rows.len()]))
            .with(Column::text(
                "point",
                rows.iter()
                    .map(|r| r.point.to_string())
                    .collect::<Vec<String>>(),
            ));
        ctx.output("observers", t)
    }
}
