//! Footprint output: contour polylines as CSV and GeoJSON, and an SVG map
//! of the field with its contours and the ground track.
//!
//! Everything is written by hand in a fixed order with fixed number
//! formats, so equal inputs give byte-equal text. Numbers in CSV and
//! GeoJSON use [`format_number`] (shortest round-trip form, the same as
//! every anopp table); SVG pixels use [`coord`] (two decimals).
//!
//! Coordinates are in the **flight-axis frame**: `x` along the runway /
//! ground track, `y` lateral, metres, as in the observer grid. They are not
//! geographic (not WGS 84 longitude/latitude), although GeoJSON readers
//! will assume so unless told.

use std::fmt::Write as _;

use anopp_core::csvio::format_number;
use anopp_core::{Column, Dim, Table};

use crate::axis::{coord, decimals_for, fixed, nice_range, nice_step, ticks, Axis};
use crate::contour::{Contour, GridField};
use crate::render::escape;

/// The `contours` output table of EXP and FPT, filled one contour at a
/// time: the rows of [`contours_csv`] (`metric, level, polyline, point, x,
/// y`) as columns.
#[derive(Default)]
pub struct ContourPoints {
    metric: Vec<String>,
    level: Vec<f64>,
    polyline: Vec<f64>,
    point: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl ContourPoints {
    /// Add every point of every polyline of `c`.
    pub fn push(&mut self, metric: &str, c: &Contour) {
        for (k, line) in c.polylines.iter().enumerate() {
            for (j, (x, y)) in line.iter().enumerate() {
                self.metric.push(metric.to_string());
                self.level.push(c.level);
                self.polyline.push(k as f64);
                self.point.push(j as f64);
                self.x.push(*x);
                self.y.push(*y);
            }
        }
    }

    pub fn table(self) -> Table {
        Table::new("")
            .with(Column::text("metric", self.metric))
            .with(Column::real("level", Dim::None, self.level))
            .with(Column::real("polyline", Dim::None, self.polyline))
            .with(Column::real("point", Dim::None, self.point))
            .with(Column::real("x", Dim::Length, self.x))
            .with(Column::real("y", Dim::Length, self.y))
    }
}

/// One row per contour point: `metric, level, polyline, point, x_m, y_m`
/// (polyline and point are 0-based indices within the level; a closed
/// polyline repeats its first point as its last). Levels in the order
/// given; a level without lines has no rows (its area is in
/// [`contour_areas_csv`] and the GeoJSON).
pub fn contours_csv(contours: &[Contour], metric: &str) -> String {
    let m = csv_field(metric);
    let mut o = String::from("metric,level,polyline,point,x_m,y_m\n");
    for c in contours {
        let level = format_number(c.level);
        for (i, line) in c.polylines.iter().enumerate() {
            for (j, &(x, y)) in line.iter().enumerate() {
                let _ = writeln!(
                    o,
                    "{m},{level},{i},{j},{},{}",
                    format_number(x),
                    format_number(y)
                );
            }
        }
    }
    o
}

/// One row per level: `metric, level, area_m2, polylines, closed_polylines`.
pub fn contour_areas_csv(contours: &[Contour], metric: &str) -> String {
    let m = csv_field(metric);
    let mut o = String::from("metric,level,area_m2,polylines,closed_polylines\n");
    for c in contours {
        let closed = (0..c.polylines.len()).filter(|&i| c.is_closed(i)).count();
        let _ = writeln!(
            o,
            "{m},{},{},{},{closed}",
            format_number(c.level),
            format_number(c.area),
            c.polylines.len()
        );
    }
    o
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A JSON string literal.
fn json_string(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            '\r' => o.push_str("\\r"),
            '\t' => o.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// A finite JSON number (non-finite values, which `contours` never makes,
/// are written as `null`).
fn json_number(x: f64) -> String {
    if x.is_finite() {
        format_number(x)
    } else {
        "null".to_string()
    }
}

/// A GeoJSON `FeatureCollection` with one `Feature` per level (in the
/// order given): geometry `LineString` for a level with exactly one
/// polyline, `MultiLineString` otherwise (empty coordinates for a level
/// without lines), properties `{"metric", "level", "area_m2", "closed"}`
/// (`closed`: one boolean per polyline). The collection carries a foreign
/// member `"frame"` saying the coordinates are the flight-axis frame in
/// metres, not geographic. One feature per line, fixed key order.
pub fn contours_geojson(contours: &[Contour], metric: &str) -> String {
    let mut o = String::new();
    o.push_str("{\"type\":\"FeatureCollection\",\n");
    let _ = writeln!(
        o,
        "\"name\":{},",
        json_string(&format!("{metric} contours"))
    );
    o.push_str(
        "\"frame\":\"flight-axis frame: x along the runway/ground track, y lateral, metres; \
         not geographic (not WGS 84 longitude/latitude)\",\n",
    );
    o.push_str("\"features\":[\n");
    for (k, c) in contours.iter().enumerate() {
        let lines: Vec<String> = c
            .polylines
            .iter()
            .map(|line| {
                let pts: Vec<String> = line
                    .iter()
                    .map(|&(x, y)| format!("[{},{}]", json_number(x), json_number(y)))
                    .collect();
                format!("[{}]", pts.join(","))
            })
            .collect();
        let geometry = if lines.len() == 1 {
            format!("{{\"type\":\"LineString\",\"coordinates\":{}}}", lines[0])
        } else {
            format!(
                "{{\"type\":\"MultiLineString\",\"coordinates\":[{}]}}",
                lines.join(",")
            )
        };
        let closed: Vec<&str> = (0..c.polylines.len())
            .map(|i| if c.is_closed(i) { "true" } else { "false" })
            .collect();
        let _ = write!(
            o,
            "{{\"type\":\"Feature\",\"properties\":{{\"metric\":{},\"level\":{},\"area_m2\":{},\"closed\":[{}]}},\"geometry\":{geometry}}}",
            json_string(metric),
            json_number(c.level),
            json_number(c.area),
            closed.join(",")
        );
        o.push_str(if k + 1 < contours.len() { ",\n" } else { "\n" });
    }
    o.push_str("]}\n");
    o
}

/// Total SVG width, pixels.
pub const MAP_WIDTH: f64 = 900.0;
/// Left edge and top edge of the map area, pixels.
pub const MAP_LEFT: f64 = 70.0;
pub const MAP_TOP: f64 = 56.0;
/// Largest map area; the map keeps equal scales in x and y and fills the
/// width or the height, whichever limits.
pub const MAP_MAX_WIDTH: f64 = 620.0;
pub const MAP_MAX_HEIGHT: f64 = 520.0;
/// Left edge of the legend.
pub const LEGEND_LEFT: f64 = 720.0;

const C_CONTOUR: &str = "#000000";
const C_TRACK: &str = "#1f4e9c";
/// Colour ramp (light yellow → dark red), low values light.
const RAMP: [(u8, u8, u8); 9] = [
    (0xff, 0xff, 0xcc),
    (0xff, 0xed, 0xa0),
    (0xfe, 0xd9, 0x76),
    (0xfe, 0xb2, 0x4c),
    (0xfd, 0x8d, 0x3c),
    (0xfc, 0x4e, 0x2a),
    (0xe3, 0x1a, 0x1c),
    (0xbd, 0x00, 0x26),
    (0x80, 0x00, 0x26),
];

/// The ramp colour at `f` in [0, 1] (linear between the stops), `#rrggbb`.
pub fn ramp_colour(f: f64) -> String {
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = f * (RAMP.len() - 1) as f64;
    let i = (s.floor() as usize).min(RAMP.len() - 2);
    let u = s - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + u * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (RAMP[i], RAMP[i + 1]);
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// The axes of the map for a field: x and y in metres onto pixels, equal
/// scale, covering exactly the grid's extent.
pub fn map_axes(field: &GridField) -> (Axis, Axis) {
    let (x0, x1) = extent(&field.xs);
    let (y0, y1) = extent(&field.ys);
    let s = (MAP_MAX_WIDTH / (x1 - x0)).min(MAP_MAX_HEIGHT / (y1 - y0));
    let s = if s.is_finite() && s > 0.0 { s } else { 1.0 };
    let (pw, ph) = (s * (x1 - x0), s * (y1 - y0));
    (
        Axis::linear((x0, x1), (MAP_LEFT, MAP_LEFT + pw)),
        Axis::linear((y0, y1), (MAP_TOP + ph, MAP_TOP)),
    )
}

fn extent(v: &[f64]) -> (f64, f64) {
    match (v.first(), v.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    }
}

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

fn points_attr(pts: &[(f64, f64)], xa: &Axis, ya: &Axis) -> String {
    let v: Vec<String> = pts
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|&(x, y)| format!("{},{}", coord(xa.map(x)), coord(ya.map(y))))
        .collect();
    v.join(" ")
}

fn text(o: &mut String, x: f64, y: f64, anchor: &str, extra: &str, content: &str) {
    let _ = writeln!(
        o,
        r#"<text x="{}" y="{}" text-anchor="{anchor}"{extra}>{}</text>"#,
        coord(x),
        coord(y),
        escape(content)
    );
}

/// What a footprint map shows besides the field and its contours.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MapMarks {
    /// Unit of the field's values, shown in the colour legend ("EPNdB").
    pub unit: String,
    /// Per contour (same order): whether it is open (runs off the grid or
    /// encloses observers whose 10-dB-down window is incomplete), so that
    /// its area is not that of a closed contour. Empty: none is marked.
    pub open: Vec<bool>,
    /// Observers whose 10-dB-down window is incomplete, (x, y) in metres.
    pub incomplete: Vec<(f64, f64)>,
}

/// Stroke width and dash pattern of contour `k`: successive levels differ
/// on the map and in the legend alike.
fn contour_style(k: usize) -> (f64, &'static str) {
    const WIDTHS: [f64; 3] = [1.0, 2.0, 1.4];
    const DASHES: [&str; 3] = ["", "", " stroke-dasharray=\"6 3\""];
    let i = k % 3;
    (WIDTHS[i] + 0.6 * (k / 3) as f64, DASHES[i])
}

/// An SVG map: the field as a colour map (classes of a "nice" step over the
/// value range, each grid point colouring the rectangle half-way to its
/// neighbours), the contour lines (`<g id="contour-{k}">`, one polyline per
/// chain, labelled with the level at a point of the longest chain, successive
/// levels at golden-ratio fractions along it so labels do not stack), the
/// ground track (`id="ground-track"`, dashed, clipped to the map), axes in
/// km with equal scales, and a legend (colour classes, contour levels with
/// their areas in km², ground track). An invalid field gives an SVG saying
/// why instead of a colour map.
pub fn footprint_svg(
    field: &GridField,
    contours: &[Contour],
    ground_track: &[(f64, f64)],
    title: &str,
) -> String {
    footprint_svg_marked(field, contours, ground_track, title, &MapMarks::default())
}

/// [`footprint_svg`] with the field's unit in the colour legend, open
/// contours marked "(open)" in the legend, and observers with an
/// incomplete 10-dB-down window as small crosses (`id="incomplete-windows"`).
pub fn footprint_svg_marked(
    field: &GridField,
    contours: &[Contour],
    ground_track: &[(f64, f64)],
    title: &str,
    marks: &MapMarks,
) -> String {
    let (xa, ya) = map_axes(field);
    let (right, bottom) = (xa.px_hi, ya.px_lo);
    // Colour classes.
    let valid = field.validate();
    let (vmin, vmax) = field.value_range();
    let (c0, c1, cstep) = nice_range(vmin, vmax, 1.0, 12);
    let nclass = (((c1 - c0) / cstep).round() as usize).max(1);
    let class_of = |v: f64| -> usize {
        let k = ((v - c0) / cstep).floor();
        if k < 0.0 {
            0
        } else {
            (k as usize).min(nclass - 1)
        }
    };
    let colour_of = |k: usize| ramp_colour((k as f64 + 0.5) / nclass as f64);
    // Legend: heading, classes, gap, heading, levels, gap, track (see below).
    let classes_shown = if valid.is_ok() { nclass } else { 0 };
    let legend_h = MAP_TOP
        + 4.0
        + 18.0
        + 16.0 * classes_shown as f64
        + 28.0
        + 16.0 * contours.len() as f64
        + 40.0
        + if marks.incomplete.is_empty() {
            0.0
        } else {
            16.0
        }
        + if marks.open.iter().any(|o| *o) {
            16.0
        } else {
            0.0
        };
    let height = (bottom + 56.0).max(legend_h).ceil();
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#,
        w = coord(MAP_WIDTH),
        h = coord(height)
    );
    let _ = writeln!(o, "<title>{}</title>", escape(title));
    let _ = writeln!(
        o,
        r#"<rect x="0" y="0" width="{}" height="{}" fill="white"/>"#,
        coord(MAP_WIDTH),
        coord(height)
    );
    let _ = writeln!(
        o,
        r#"<defs><clipPath id="map-clip"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath></defs>"#,
        coord(MAP_LEFT),
        coord(MAP_TOP),
        coord(right - MAP_LEFT),
        coord(bottom - MAP_TOP)
    );
    text(
        &mut o,
        0.5 * MAP_WIDTH,
        24.0,
        "middle",
        r#" id="title" font-size="16" font-weight="bold""#,
        title,
    );

    // Colour map.
    o.push_str("<g id=\"colour-map\" shape-rendering=\"crispEdges\">\n");
    if let Err(e) = &valid {
        text(
            &mut o,
            0.5 * (MAP_LEFT + right),
            0.5 * (MAP_TOP + bottom),
            "middle",
            r#" id="invalid-field""#,
            &e.message,
        );
    } else {
        let (nx, ny) = (field.xs.len(), field.ys.len());
        let half = |v: &[f64], i: usize| -> (f64, f64) {
            let lo = if i == 0 {
                v[0]
            } else {
                0.5 * (v[i - 1] + v[i])
            };
            let hi = if i + 1 == v.len() {
                v[i]
            } else {
                0.5 * (v[i] + v[i + 1])
            };
            (lo, hi)
        };
        for iy in 0..ny {
            let (ylo, yhi) = half(&field.ys, iy);
            let (ptop, pbot) = (round2(ya.map(yhi)), round2(ya.map(ylo)));
            let mut ix = 0;
            while ix < nx {
                let k = class_of(field.at(ix, iy));
                let mut jx = ix;
                while jx + 1 < nx && class_of(field.at(jx + 1, iy)) == k {
                    jx += 1;
                }
                let (xlo, _) = half(&field.xs, ix);
                let (_, xhi) = half(&field.xs, jx);
                let (pl, pr) = (round2(xa.map(xlo)), round2(xa.map(xhi)));
                let _ = writeln!(
                    o,
                    r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}"/>"#,
                    coord(pl),
                    coord(ptop),
                    coord(pr - pl),
                    coord(pbot - ptop),
                    colour_of(k)
                );
                ix = jx + 1;
            }
        }
    }
    o.push_str("</g>\n");

    // Grid lines and ticks in km.
    let km = |m: f64| m / 1000.0;
    let xstep = nice_step(km(xa.hi - xa.lo), 8);
    let ystep = nice_step(
        km(ya.hi - ya.lo),
        ((bottom - MAP_TOP) / 60.0).max(2.0) as usize,
    );
    o.push_str("<g id=\"axes\">\n");
    let xd = decimals_for(xstep);
    for t in ticks(km(xa.lo), km(xa.hi), xstep) {
        let x = xa.map(t * 1000.0);
        let _ = writeln!(
            o,
            r##"<line class="tick" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="#000000"/>"##,
            coord(bottom),
            coord(bottom + 4.0),
            x = coord(x)
        );
        text(
            &mut o,
            x,
            bottom + 17.0,
            "middle",
            r#" class="tick-label""#,
            &fixed(t, xd),
        );
    }
    let yd = decimals_for(ystep);
    for t in ticks(km(ya.lo), km(ya.hi), ystep) {
        let y = ya.map(t * 1000.0);
        let _ = writeln!(
            o,
            r##"<line class="tick" x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="#000000"/>"##,
            coord(MAP_LEFT - 4.0),
            coord(MAP_LEFT),
            y = coord(y)
        );
        text(
            &mut o,
            MAP_LEFT - 6.0,
            y + 4.0,
            "end",
            r#" class="tick-label""#,
            &fixed(t, yd),
        );
    }
    text(
        &mut o,
        0.5 * (MAP_LEFT + right),
        bottom + 36.0,
        "middle",
        "",
        "x along the track (km)",
    );
    let _ = writeln!(
        o,
        r#"<text x="20" y="{y}" text-anchor="middle" transform="rotate(-90 20 {y})">y lateral (km)</text>"#,
        y = coord(0.5 * (MAP_TOP + bottom))
    );
    o.push_str("</g>\n");

    // Contours, then their labels on top.
    o.push_str("<g id=\"contours\" clip-path=\"url(#map-clip)\">\n");
    for (k, c) in contours.iter().enumerate() {
        let _ = writeln!(
            o,
            r#"<g id="contour-{k}" class="contour" data-level="{}">"#,
            json_number(c.level)
        );
        let (width, dash) = contour_style(k);
        for line in &c.polylines {
            let _ = writeln!(
                o,
                r#"<polyline class="contour-line" fill="none" stroke="{C_CONTOUR}" stroke-width="{width}"{dash} points="{}"/>"#,
                points_attr(line, &xa, &ya)
            );
        }
        o.push_str("</g>\n");
    }
    o.push_str("</g>\n");
    o.push_str("<g id=\"contour-labels\">\n");
    for (k, c) in contours.iter().enumerate() {
        let longest = c
            .polylines
            .iter()
            .enumerate()
            .map(|(i, l)| (i, polyline_length(l)))
            .fold(None::<(usize, f64)>, |best, (i, len)| match best {
                Some((_, b)) if b >= len => best,
                _ => Some((i, len)),
            });
        if let Some((i, _)) = longest {
            // Spread the labels of successive levels along their chains
            // (golden-ratio steps) so that nested contours' labels do not
            // stack up.
            let line = &c.polylines[i];
            let frac = (0.25 + 0.381_966_011_250_105_1 * k as f64).fract();
            let (x, y) = line[((frac * line.len() as f64) as usize).min(line.len() - 1)];
            text(
                &mut o,
                xa.map(x),
                ya.map(y) + 4.0,
                "middle",
                &format!(
                    r#" id="contour-label-{k}" class="contour-label" font-size="11" font-weight="bold" stroke="white" stroke-width="3" paint-order="stroke""#
                ),
                &format_number(c.level),
            );
        }
    }
    o.push_str("</g>\n");

    // Ground track.
    let track: Vec<(f64, f64)> = ground_track
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    if track.len() >= 2 {
        let _ = writeln!(
            o,
            r#"<polyline id="ground-track" clip-path="url(#map-clip)" fill="none" stroke="{C_TRACK}" stroke-width="2" stroke-dasharray="8 4" points="{}"/>"#,
            points_attr(&track, &xa, &ya)
        );
    } else if let Some(&(x, y)) = track.first() {
        let _ = writeln!(
            o,
            r#"<circle id="ground-track" cx="{}" cy="{}" r="3" fill="{C_TRACK}"/>"#,
            coord(xa.map(x)),
            coord(ya.map(y))
        );
    }

    // Observers whose 10-dB-down window is cut off by the path.
    if !marks.incomplete.is_empty() {
        o.push_str("<g id=\"incomplete-windows\" clip-path=\"url(#map-clip)\" stroke=\"#404040\" stroke-width=\"0.8\">\n");
        for &(x, y) in &marks.incomplete {
            let (px, py) = (xa.map(x), ya.map(y));
            let _ = writeln!(
                o,
                r#"<path d="M{} {}l4 4m0 -4l-4 4"/>"#,
                coord(px - 2.0),
                coord(py - 2.0)
            );
        }
        o.push_str("</g>\n");
    }

    // Frame.
    let _ = writeln!(
        o,
        r#"<rect id="map-frame" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        coord(MAP_LEFT),
        coord(MAP_TOP),
        coord(right - MAP_LEFT),
        coord(bottom - MAP_TOP)
    );

    // Legend.
    o.push_str("<g id=\"legend\">\n");
    let lx = LEGEND_LEFT;
    let mut ly = MAP_TOP + 4.0;
    text(
        &mut o,
        lx,
        ly + 4.0,
        "start",
        r#" id="field-heading" font-weight="bold""#,
        &if marks.unit.is_empty() {
            "Field".to_string()
        } else {
            format!("Field ({})", marks.unit)
        },
    );
    ly += 18.0;
    if valid.is_ok() {
        let d = decimals_for(cstep);
        for k in (0..nclass).rev() {
            let lo = c0 + k as f64 * cstep;
            let _ = writeln!(
                o,
                r##"<rect class="legend-class" x="{}" y="{}" width="18" height="14" fill="{}" stroke="#999999"/>"##,
                coord(lx),
                coord(ly - 7.0),
                colour_of(k)
            );
            text(
                &mut o,
                lx + 24.0,
                ly + 4.0,
                "start",
                "",
                &format!("{} \u{2013} {}", fixed(lo, d), fixed(lo + cstep, d)),
            );
            ly += 16.0;
        }
    }
    ly += 10.0;
    text(
        &mut o,
        lx,
        ly + 4.0,
        "start",
        r#" font-weight="bold""#,
        "Contours (area)",
    );
    ly += 18.0;
    for (k, c) in contours.iter().enumerate() {
        let (width, dash) = contour_style(k);
        let _ = writeln!(
            o,
            r#"<line class="legend-contour-line" x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{C_CONTOUR}" stroke-width="{width}"{dash}/>"#,
            coord(lx),
            coord(lx + 18.0),
            y = coord(ly)
        );
        let open = marks.open.get(k).copied().unwrap_or(false);
        text(
            &mut o,
            lx + 24.0,
            ly + 4.0,
            "start",
            r#" class="legend-contour""#,
            &format!(
                "{}: {} km\u{b2}{}",
                format_number(c.level),
                area_km2(c.area),
                if open { " (open)" } else { "" }
            ),
        );
        ly += 16.0;
    }
    if marks.open.iter().any(|o| *o) {
        text(
            &mut o,
            lx,
            ly + 4.0,
            "start",
            r#" id="legend-open" font-size="10""#,
            "(open): cut off by grid or path",
        );
        ly += 16.0;
    }
    ly += 10.0;
    let _ = writeln!(
        o,
        r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{C_TRACK}" stroke-width="2" stroke-dasharray="8 4"/>"#,
        coord(lx),
        coord(lx + 18.0),
        y = coord(ly)
    );
    text(&mut o, lx + 24.0, ly + 4.0, "start", "", "ground track");
    if !marks.incomplete.is_empty() {
        ly += 16.0;
        let _ = writeln!(
            o,
            r##"<path d="M{} {}l6 6m0 -6l-6 6" stroke="#404040" stroke-width="1"/>"##,
            coord(lx + 6.0),
            coord(ly - 3.0)
        );
        text(
            &mut o,
            lx + 24.0,
            ly + 4.0,
            "start",
            r#" id="legend-incomplete""#,
            &format!("incomplete 10-dB-down window ({})", marks.incomplete.len()),
        );
    }
    o.push_str("</g>\n");
    o.push_str("</svg>\n");
    o
}

/// An area in km² with three significant decimals at most.
fn area_km2(m2: f64) -> String {
    let a = m2 / 1e6;
    if a >= 100.0 {
        fixed(a, 1)
    } else if a >= 1.0 {
        fixed(a, 2)
    } else {
        fixed(a, 3)
    }
}

fn polyline_length(l: &[(f64, f64)]) -> f64 {
    l.windows(2)
        .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_ends_and_escapes() {
        assert_eq!(ramp_colour(0.0), "#ffffcc");
        assert_eq!(ramp_colour(1.0), "#800026");
        assert_eq!(json_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
        assert_eq!(csv_field("EPNL, dB"), "\"EPNL, dB\"");
        assert_eq!(area_km2(12_345_678.0), "12.35");
    }
}
