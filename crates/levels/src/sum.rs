//! Energy sum of noise components' received spectra (SUM; the deck module
//! and the table reading are in `modules/sum.rs`): each component's
//! mean-square pressure per band, interpolated linearly in ⟨p²⟩ between its
//! reception times, added on the union of the components' times.

use std::collections::BTreeMap;

/// Floor written for a band with no energy, dB (as PRO's).
pub const SPL_FLOOR_DB: f64 = -100.0;

/// ⟨p²⟩ (Pa²) by band number.
pub type Spectrum = BTreeMap<i32, f64>;

/// One component's spectra at one observer, by time.
pub type History = Vec<(f64, Spectrum)>;

/// Received spectra by component and observer.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ComponentSpectra {
    pub observers: Vec<String>,
    pub components: Vec<String>,
    /// `[component][observer]`, times ascending (empty when a component
    /// does not reach an observer).
    pub histories: Vec<Vec<History>>,
}

/// ⟨p²⟩ per band of a history at time t: exact at its times, linear in
/// ⟨p²⟩ between them, `None` outside its record.
pub fn spectrum_at(h: &History, t: f64) -> Option<BTreeMap<i32, f64>> {
    let (first, last) = (h.first()?.0, h.last()?.0);
    if t < first || t > last {
        return None;
    }
    // The history's times are distinct and increasing (keyed by time).
    let (i, w) = anopp_core::grid::bracket_by(h, |(ti, _)| *ti, t);
    if let Some((_, s)) = h[i..(i + 2).min(h.len())].iter().find(|(ti, _)| *ti == t) {
        return Some(s.clone());
    }
    let ((_, s0), (_, s1)) = (&h[i], &h[i + 1]);
    let mut out = BTreeMap::new();
    for n in s0.keys().chain(s1.keys()) {
        let a = s0.get(n).copied().unwrap_or(0.0);
        let b = s1.get(n).copied().unwrap_or(0.0);
        out.insert(*n, a + w * (b - a));
    }
    Some(out)
}

/// The total at one observer on the union of the components' times, and
/// per component the number of grid times outside its record.
pub fn total_history(per_component: &[&History]) -> (History, Vec<usize>) {
    let mut grid: Vec<f64> = per_component
        .iter()
        .flat_map(|h| h.iter().map(|(t, _)| *t))
        .collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let mut outside = vec![0; per_component.len()];
    let total = grid
        .iter()
        .map(|&t| {
            let mut sum: BTreeMap<i32, f64> = BTreeMap::new();
            for (k, h) in per_component.iter().enumerate() {
                match spectrum_at(h, t) {
                    Some(s) => {
                        for (n, v) in s {
                            *sum.entry(n).or_insert(0.0) += v;
                        }
                    }
                    None => outside[k] += usize::from(!h.is_empty()),
                }
            }
            (t, sum)
        })
        .collect();
    (total, outside)
}
