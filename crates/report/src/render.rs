//! Hand-written SVG for one observer. Every number goes through a fixed
//! format ([`coord`] for pixels, [`fixed`] for labels) and elements are
//! written in a fixed order, so equal inputs give equal bytes.

use std::fmt::Write as _;

use anopp_core::bands::Band;
use anopp_core::csvio::format_number;

use crate::axis::{coord, decimals_for, fixed, min_max, nice_range, ticks, Axis};
use crate::data::{ObserverData, Spectrum};

/// Width of every SVG, pixels.
pub const WIDTH: f64 = 820.0;
/// Plot area of the time panel: x from `PLOT_LEFT` to `PLOT_RIGHT`, y from
/// `TIME_TOP` (highest level) to `TIME_BOTTOM` (lowest level).
pub const PLOT_LEFT: f64 = 70.0;
pub const PLOT_RIGHT: f64 = 790.0;
pub const TIME_TOP: f64 = 60.0;
pub const TIME_BOTTOM: f64 = 360.0;
/// Plot area of the spectrum panel (same x extent).
pub const SPEC_TOP: f64 = 500.0;
pub const SPEC_BOTTOM: f64 = 760.0;
/// SVG height without / with the spectrum panel.
pub const HEIGHT_TIME_ONLY: f64 = 440.0;
pub const HEIGHT_WITH_SPECTRUM: f64 = 820.0;

const C_PNLT: &str = "#1f4e9c";
const C_PNL: &str = "#7f7f7f";
const C_DBA: &str = "#2e8b57";
const C_MARK: &str = "#c0392b";
const C_WINDOW: &str = "#d6e6f5";
const C_BAR: &str = "#5b8cc8";
const C_TONE: &str = "#e67e22";
const C_GRID: &str = "#e4e4e4";
/// Colours of the components' PNLT histories, in component order.
const C_COMPONENTS: [&str; 6] = [
    "#8e44ad", "#d35400", "#e84393", "#b7950b", "#7b241c", "#00a8c6",
];
/// Extra height of the second legend row (components).
const COMPONENT_LEGEND: f64 = 20.0;

/// Escape text for SVG content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            // Control characters are not allowed in XML 1.0.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => out.push('?'),
            c => out.push(c),
        }
    }
    out
}

/// Axes of the time panel: time (x) and level (y). The time range covers
/// every sample, PNLTM and the 10-dB-down limits; the level range covers
/// every plotted series, PNLTM and PNLTM − 10, plus 3 dB of headroom. Both
/// are widened to whole tick steps (a single time is padded by 1 s first).
pub fn time_axes(d: &ObserverData) -> (Axis, Axis) {
    time_axes_with_steps(d).0
}

fn time_axes_with_steps(d: &ObserverData) -> ((Axis, Axis), (f64, f64)) {
    let s = &d.summary;
    let extra_t = [s.t_pnltm_s, s.t_10db_start_s, s.t_10db_end_s];
    let ts = d.history.time_s.iter().chain(extra_t.iter());
    let (tmin, tmax) = min_max(ts);
    let extra_l = [s.pnltm_tpndb, s.pnltm_tpndb - 10.0];
    let ls = d
        .history
        .pnlt_tpndb
        .iter()
        .chain(&d.history.pnl_pndb)
        .chain(&d.history.la_dba)
        .chain(extra_l.iter());
    let (lmin, lmax) = min_max(ls);
    let (t0, t1, tstep) = nice_range(tmin, tmax, 1.0, 10);
    // 3 dB of headroom above the highest level keeps PNLTM off the frame.
    let (l0, l1, lstep) = nice_range(lmin, lmax + 3.0, 5.0, 6);
    (
        (
            Axis::linear((t0, t1), (PLOT_LEFT, PLOT_RIGHT)),
            Axis::linear((l0, l1), (TIME_BOTTOM, TIME_TOP)),
        ),
        (tstep, lstep),
    )
}

/// Axes of the spectrum panel: band frequency (x, log, from the lower edge
/// of the lowest band to the upper edge of the highest) and SPL (y, linear,
/// strictly below the lowest level so every bar shows). `None` when there
/// is no spectrum panel or no spectrum for this observer.
pub fn spectrum_axes(d: &ObserverData) -> Option<(Axis, Axis)> {
    match &d.spectrum {
        Some(Some(sp)) => spectrum_axes_of(sp).map(|(a, _)| a),
        _ => None,
    }
}

fn spectrum_axes_of(sp: &Spectrum) -> Option<((Axis, Axis), f64)> {
    let first = sp.bands.first()?;
    let last = sp.bands.last()?;
    let (f0, _) = first.band.edges_hz();
    let (_, f1) = last.band.edges_hz();
    let (smin, smax) = min_max(sp.bands.iter().map(|b| &b.spl_db));
    let (mut l0, l1, step) = nice_range(smin, smax, 5.0, 6);
    if l0 >= smin {
        l0 -= step;
    }
    Some((
        (
            Axis::log10((f0, f1), (PLOT_LEFT, PLOT_RIGHT)),
            Axis::linear((l0, l1), (SPEC_BOTTOM, SPEC_TOP)),
        ),
        step,
    ))
}

/// A nominal band label: `31.5`, `63`, `1k`, `1.25k`, `12.5k`.
pub fn band_label(hz: f64) -> String {
    fn trim(s: String) -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
    if hz >= 1000.0 {
        format!("{}k", trim(format!("{:.2}", hz / 1000.0)))
    } else {
        trim(format!("{hz:.1}"))
    }
}

fn polyline(out: &mut String, id: &str, xs: &[f64], ys: &[f64], x: &Axis, y: &Axis, style: &str) {
    let pts: Vec<String> = xs
        .iter()
        .zip(ys)
        .map(|(a, b)| format!("{},{}", coord(x.map(*a)), coord(y.map(*b))))
        .collect();
    let _ = writeln!(
        out,
        r#"<polyline id="{id}" fill="none" {style} points="{}"/>"#,
        pts.join(" ")
    );
    if xs.len() == 1 {
        let _ = writeln!(
            out,
            r#"<circle class="{id}-point" cx="{}" cy="{}" r="3" fill="none" {style}/>"#,
            coord(x.map(xs[0])),
            coord(y.map(ys[0]))
        );
    }
}

/// The frame of a panel from `top` to `bottom`, across the plot's width.
fn frame(out: &mut String, top: f64, bottom: f64) {
    let _ = writeln!(
        out,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        coord(PLOT_LEFT),
        coord(top),
        coord(PLOT_RIGHT - PLOT_LEFT),
        coord(bottom - top)
    );
}

fn text(out: &mut String, x: f64, y: f64, anchor: &str, extra: &str, content: &str) {
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="{anchor}"{extra}>{}</text>"#,
        coord(x),
        coord(y),
        escape(content)
    );
}

/// The level axis's grid lines and tick labels, every `step` of `ya`.
fn level_grid(o: &mut String, ya: &Axis, step: f64) {
    let ld = decimals_for(step);
    for l in ticks(ya.lo, ya.hi, step) {
        let y = ya.map(l);
        let _ = writeln!(
            o,
            r#"<line class="grid" x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{C_GRID}"/>"#,
            coord(PLOT_LEFT),
            coord(PLOT_RIGHT),
            y = coord(y)
        );
        text(
            o,
            PLOT_LEFT - 6.0,
            y + 4.0,
            "end",
            r#" class="tick""#,
            &fixed(l, ld),
        );
    }
}

/// The SVG of one observer.
pub fn render_observer(d: &ObserverData) -> String {
    let height = if d.spectrum.is_some() {
        HEIGHT_WITH_SPECTRUM
    } else if d.components.is_empty() {
        HEIGHT_TIME_ONLY
    } else {
        HEIGHT_TIME_ONLY + COMPONENT_LEGEND
    };
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#,
        w = coord(WIDTH),
        h = coord(height)
    );
    let _ = writeln!(o, "<title>anopp: observer {}</title>", escape(&d.observer));
    let _ = writeln!(
        o,
        r#"<rect x="0" y="0" width="{}" height="{}" fill="white"/>"#,
        coord(WIDTH),
        coord(height)
    );
    time_panel(&mut o, d);
    if let Some(sp) = &d.spectrum {
        spectrum_panel(&mut o, d, sp.as_ref());
    }
    o.push_str("</svg>\n");
    o
}

fn time_panel(o: &mut String, d: &ObserverData) {
    let s = &d.summary;
    let h = &d.history;
    let ((xa, ya), (tstep, lstep)) = time_axes_with_steps(d);
    let mid = 0.5 * (PLOT_LEFT + PLOT_RIGHT);

    // Title and summary line.
    let mut title = format!(
        "Observer {} \u{2014} EPNL {} EPNdB",
        d.observer,
        fixed(s.epnl_epndb, 1)
    );
    if !d.component.is_empty() {
        title.push_str(&format!(" ({})", d.component));
    }
    if s.complete == Some(false) {
        title.push_str(" (10-dB-down window incomplete)");
    }
    text(
        o,
        mid,
        24.0,
        "middle",
        r#" id="title" font-size="16" font-weight="bold""#,
        &title,
    );
    let mut sub = format!(
        "PNLTM {} TPNdB at {} s; 10-dB-down window {} s to {} s",
        fixed(s.pnltm_tpndb, 1),
        fixed(s.t_pnltm_s, 2),
        fixed(s.t_10db_start_s, 2),
        fixed(s.t_10db_end_s, 2)
    );
    if let Some(dc) = s.duration_correction_db {
        let _ = write!(sub, "; D {} dB", fixed(dc, 1));
    }
    if let Some(v) = s.sel_dba {
        let _ = write!(sub, "; SEL {} dBA", fixed(v, 1));
    }
    if let Some(v) = s.lamax_dba {
        let _ = write!(sub, "; LAmax {} dBA", fixed(v, 1));
    }
    text(o, mid, 44.0, "middle", r#" id="subtitle""#, &sub);

    o.push_str("<g id=\"time-panel\">\n");
    // 10-dB-down window, shaded.
    let (w0, w1) = (
        xa.map(s.t_10db_start_s.min(s.t_10db_end_s)),
        xa.map(s.t_10db_start_s.max(s.t_10db_end_s)),
    );
    let _ = writeln!(
        o,
        r#"<rect id="ten-db-window" x="{}" y="{}" width="{}" height="{}" fill="{C_WINDOW}"/>"#,
        coord(w0),
        coord(TIME_TOP),
        coord(w1 - w0),
        coord(TIME_BOTTOM - TIME_TOP)
    );
    // Grid and ticks.
    let td = decimals_for(tstep);
    for t in ticks(xa.lo, xa.hi, tstep) {
        let x = xa.map(t);
        let _ = writeln!(
            o,
            r#"<line class="grid" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{C_GRID}"/>"#,
            coord(TIME_TOP),
            coord(TIME_BOTTOM),
            x = coord(x)
        );
        text(
            o,
            x,
            TIME_BOTTOM + 16.0,
            "middle",
            r#" class="tick""#,
            &fixed(t, td),
        );
    }
    level_grid(o, &ya, lstep);
    // Window limits with their values.
    for (id, t) in [
        ("ten-db-start", s.t_10db_start_s),
        ("ten-db-end", s.t_10db_end_s),
    ] {
        let x = xa.map(t);
        let _ = writeln!(
            o,
            r#"<line id="{id}" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{C_PNLT}" stroke-dasharray="4 3"/>"#,
            coord(TIME_TOP),
            coord(TIME_BOTTOM),
            x = coord(x)
        );
        let anchor = if id == "ten-db-start" { "end" } else { "start" };
        let dx = if id == "ten-db-start" { -3.0 } else { 3.0 };
        text(
            o,
            x + dx,
            TIME_TOP + 12.0,
            anchor,
            &format!(r#" id="{id}-label" font-size="11""#),
            &format!("{} s", fixed(t, 2)),
        );
    }
    // PNLTM − 10 across the window.
    let y10 = ya.map(s.pnltm_tpndb - 10.0);
    let _ = writeln!(
        o,
        r#"<line id="pnltm-minus-10" x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{C_PNLT}" stroke-dasharray="2 2"/>"#,
        coord(w0),
        coord(w1),
        y = coord(y10)
    );
    text(
        o,
        0.5 * (w0 + w1),
        y10 - 4.0,
        "middle",
        r#" font-size="11""#,
        &format!(
            "PNLTM \u{2212} 10 = {} TPNdB",
            fixed(s.pnltm_tpndb - 10.0, 1)
        ),
    );
    // Frame.
    frame(o, TIME_TOP, TIME_BOTTOM);
    // Series: dBA and PNL beneath PNLT.
    if !h.la_dba.is_empty() {
        polyline(
            o,
            "series-la",
            &h.time_s,
            &h.la_dba,
            &xa,
            &ya,
            &format!(r#"stroke="{C_DBA}" stroke-width="1.2""#),
        );
    }
    if !h.pnl_pndb.is_empty() {
        polyline(
            o,
            "series-pnl",
            &h.time_s,
            &h.pnl_pndb,
            &xa,
            &ya,
            &format!(r#"stroke="{C_PNL}" stroke-width="1.2" stroke-dasharray="5 3""#),
        );
    }
    // Components beneath the shown one's PNLT, held inside the frame.
    for (k, c) in d.components.iter().enumerate() {
        let held: Vec<f64> = c.pnlt_tpndb.iter().map(|l| l.clamp(ya.lo, ya.hi)).collect();
        polyline(
            o,
            &format!("series-component-{k}"),
            &c.time_s,
            &held,
            &xa,
            &ya,
            &format!(
                r#"stroke="{}" stroke-width="1.2""#,
                C_COMPONENTS[k % C_COMPONENTS.len()]
            ),
        );
    }
    polyline(
        o,
        "series-pnlt",
        &h.time_s,
        &h.pnlt_tpndb,
        &xa,
        &ya,
        &format!(r#"stroke="{C_PNLT}" stroke-width="2""#),
    );
    // PNLTM marker.
    let (mx, my) = (xa.map(s.t_pnltm_s), ya.map(s.pnltm_tpndb));
    let _ = writeln!(
        o,
        r#"<line id="pnltm-drop" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{C_MARK}" stroke-dasharray="3 3"/>"#,
        coord(my),
        coord(TIME_BOTTOM),
        x = coord(mx)
    );
    let _ = writeln!(
        o,
        r#"<circle id="pnltm-marker" cx="{}" cy="{}" r="4" fill="{C_MARK}"/>"#,
        coord(mx),
        coord(my)
    );
    let right = mx > PLOT_RIGHT - 200.0;
    text(
        o,
        if right { mx - 7.0 } else { mx + 7.0 },
        (my - 7.0).max(TIME_TOP + 26.0),
        if right { "end" } else { "start" },
        r##" id="pnltm-label" fill="#c0392b" font-weight="bold""##,
        &format!(
            "PNLTM {} TPNdB at {} s",
            fixed(s.pnltm_tpndb, 1),
            fixed(s.t_pnltm_s, 2)
        ),
    );
    // Axis titles.
    text(o, mid, TIME_BOTTOM + 34.0, "middle", "", "Time (s)");
    let _ = writeln!(
        o,
        r#"<text x="18" y="{y}" text-anchor="middle" transform="rotate(-90 18 {y})">Level (TPNdB, PNdB, dBA)</text>"#,
        y = coord(0.5 * (TIME_TOP + TIME_BOTTOM))
    );
    o.push_str("</g>\n");

    // Legend.
    o.push_str("<g id=\"legend\">\n");
    let ly = TIME_BOTTOM + 60.0;
    let mut lx = PLOT_LEFT;
    let mut items: Vec<(&str, &str, &str)> = vec![("PNLT", C_PNLT, "")];
    if !h.pnl_pndb.is_empty() {
        items.push(("PNL", C_PNL, r#" stroke-dasharray="5 3""#));
    }
    if !h.la_dba.is_empty() {
        items.push(("LA (dBA)", C_DBA, ""));
    }
    for (name, colour, dash) in items {
        let _ = writeln!(
            o,
            r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{colour}" stroke-width="2"{dash}/>"#,
            coord(lx),
            coord(lx + 24.0),
            y = coord(ly)
        );
        text(o, lx + 30.0, ly + 4.0, "start", "", name);
        lx += 110.0;
    }
    let _ = writeln!(
        o,
        r#"<rect x="{}" y="{}" width="24" height="10" fill="{C_WINDOW}"/>"#,
        coord(lx),
        coord(ly - 5.0)
    );
    text(o, lx + 30.0, ly + 4.0, "start", "", "10-dB-down window");
    // Second row: each component's PNLT with its EPNL.
    let ly = ly + COMPONENT_LEGEND;
    let mut lx = PLOT_LEFT;
    for (k, c) in d.components.iter().enumerate() {
        let _ = writeln!(
            o,
            r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{}" stroke-width="2"/>"#,
            coord(lx),
            coord(lx + 24.0),
            C_COMPONENTS[k % C_COMPONENTS.len()],
            y = coord(ly)
        );
        let label = format!("{} (EPNL {})", c.name, fixed(c.epnl_epndb, 1));
        text(
            o,
            lx + 30.0,
            ly + 4.0,
            "start",
            r#" class="component-legend""#,
            &label,
        );
        lx += 40.0 + 7.0 * label.chars().count() as f64;
    }
    o.push_str("</g>\n");
}

fn spectrum_panel(o: &mut String, d: &ObserverData, sp: Option<&Spectrum>) {
    let mid = 0.5 * (PLOT_LEFT + PLOT_RIGHT);
    o.push_str("<g id=\"spectrum-panel\">\n");
    let axes = sp.and_then(|sp| spectrum_axes_of(sp).map(|a| (sp, a)));
    let Some((sp, ((xa, ya), step))) = axes else {
        text(
            o,
            mid,
            SPEC_TOP - 16.0,
            "middle",
            r#" id="spectrum-title" font-weight="bold""#,
            "1/3-octave spectrum at PNLTM",
        );
        text(
            o,
            mid,
            0.5 * (SPEC_TOP + SPEC_BOTTOM),
            "middle",
            r#" id="no-spectrum""#,
            &format!("no received spectrum for observer {}", d.observer),
        );
        o.push_str("</g>\n");
        return;
    };
    let tm = d.summary.t_pnltm_s;
    let title = if sp.time_s == tm {
        format!(
            "1/3-octave spectrum at PNLTM (t = {} s)",
            fixed(sp.time_s, 2)
        )
    } else {
        format!(
            "1/3-octave spectrum at t = {} s (nearest to t(PNLTM) = {} s)",
            fixed(sp.time_s, 2),
            fixed(tm, 2)
        )
    };
    text(
        o,
        mid,
        SPEC_TOP - 16.0,
        "middle",
        r#" id="spectrum-title" font-weight="bold""#,
        &title,
    );
    // Level grid.
    level_grid(o, &ya, step);
    let tone = d.tone_band_hz.filter(|&f| f > 0.0);
    let tone_band = tone.and_then(Band::from_hz);
    // Bars, one per band, edge to edge with a 1 px gap.
    let label_all = sp.bands.len() <= 8;
    for b in &sp.bands {
        let (f0, f1) = b.band.edges_hz();
        let x0 = xa.map(f0) + 0.5;
        let x1 = xa.map(f1) - 0.5;
        let y = ya.map(b.spl_db);
        let is_tone = tone_band.is_some_and(|t| t.n == b.band.n);
        let (id, fill) = if is_tone {
            (r#" id="tone-band""#, C_TONE)
        } else {
            ("", C_BAR)
        };
        let _ = writeln!(
            o,
            r#"<rect class="band"{id} x="{}" y="{}" width="{}" height="{}" fill="{fill}"><title>{} Hz: {} dB</title></rect>"#,
            coord(x0),
            coord(y),
            coord((x1 - x0).max(0.0)),
            coord((SPEC_BOTTOM - y).max(0.0)),
            band_label(b.band.nominal_hz),
            fixed(b.spl_db, 1)
        );
        if label_all || b.band.n % 3 == 0 {
            let xc = xa.map(b.band.centre_hz);
            let _ = writeln!(
                o,
                r#"<line class="tick" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="black"/>"#,
                coord(SPEC_BOTTOM),
                coord(SPEC_BOTTOM + 4.0),
                x = coord(xc)
            );
            text(
                o,
                xc,
                SPEC_BOTTOM + 17.0,
                "middle",
                r#" class="band-label""#,
                &band_label(b.band.nominal_hz),
            );
        }
    }
    // Tone band marker.
    if let Some(f) = tone {
        let centre = tone_band.map_or(f, |b| b.centre_hz);
        let label = tone_band.map_or(f, |b| b.nominal_hz);
        if centre >= xa.lo && centre <= xa.hi {
            let x = xa.map(centre);
            let _ = writeln!(
                o,
                r#"<line id="tone-marker" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{C_TONE}" stroke-width="1.5" stroke-dasharray="4 2"/>"#,
                coord(SPEC_TOP),
                coord(SPEC_BOTTOM),
                x = coord(x)
            );
            let right = x > PLOT_RIGHT - 150.0;
            text(
                o,
                if right { x - 4.0 } else { x + 4.0 },
                SPEC_TOP + 14.0,
                if right { "end" } else { "start" },
                r##" id="tone-label" fill="#e67e22" font-weight="bold""##,
                &format!("tone band {} Hz", format_number(label)),
            );
        } else {
            text(
                o,
                PLOT_RIGHT - 4.0,
                SPEC_TOP + 14.0,
                "end",
                r##" id="tone-label" fill="#e67e22""##,
                &format!(
                    "tone band {} Hz (outside the bands shown)",
                    format_number(label)
                ),
            );
        }
    }
    // Frame and titles.
    frame(o, SPEC_TOP, SPEC_BOTTOM);
    text(
        o,
        mid,
        SPEC_BOTTOM + 36.0,
        "middle",
        "",
        "1/3-octave band, nominal centre frequency (Hz)",
    );
    let _ = writeln!(
        o,
        r#"<text x="18" y="{y}" text-anchor="middle" transform="rotate(-90 18 {y})">SPL (dB)</text>"#,
        y = coord(0.5 * (SPEC_TOP + SPEC_BOTTOM))
    );
    o.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels() {
        assert_eq!(band_label(31.5), "31.5");
        assert_eq!(band_label(63.0), "63");
        assert_eq!(band_label(1000.0), "1k");
        assert_eq!(band_label(1250.0), "1.25k");
        assert_eq!(band_label(12500.0), "12.5k");
        assert_eq!(escape("a<b&\"c'"), "a&lt;b&amp;&quot;c&#39;");
    }
}
