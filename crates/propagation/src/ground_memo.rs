//! Ground-effect factors of a path point by the bits of everything they
//! depend on (ground, geometry, sound speed, subband frequencies), kept for
//! the process: the PRO runs of an aircraft's components share the points.
//! A hit is exactly the value the evaluation gives; the memo stops growing
//! at `MAX_POINTS`, which only costs recomputation.

use crate::ground::{GroundEffect, ReflectionGeometry, Surface};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

const MAX_POINTS: usize = 4096;
type Memo = Mutex<HashMap<Vec<u64>, Arc<Vec<f64>>>>;

fn memo() -> &'static Memo {
    static MEMO: OnceLock<Memo> = OnceLock::new();
    MEMO.get_or_init(|| Mutex::new(HashMap::new()))
}

/// Every field, destructured: a field added to either struct must be
/// added to the key (or this does not compile).
pub fn key(g: &GroundEffect, geo: &ReflectionGeometry, c: f64) -> Vec<u64> {
    let GroundEffect {
        surface,
        incoherence,
        subbands,
        air_density_kg_m3,
    } = *g;
    let ReflectionGeometry {
        r_direct_m,
        r_reflected_m,
        path_difference_m,
        incidence_angle_rad,
        cos_incidence,
    } = *geo;
    let (tag, sigma) = match surface {
        Surface::Hard => (0, 0),
        Surface::DelanyBazley {
            flow_resistance_kg_s_m3,
        } => (1, flow_resistance_kg_s_m3.to_bits()),
    };
    vec![
        tag,
        sigma,
        incoherence.to_bits(),
        subbands as u64,
        air_density_kg_m3.to_bits(),
        c.to_bits(),
        r_direct_m.to_bits(),
        r_reflected_m.to_bits(),
        path_difference_m.to_bits(),
        incidence_angle_rad.to_bits(),
        cos_incidence.to_bits(),
    ]
}

pub fn get(key: &Vec<u64>) -> Option<Arc<Vec<f64>>> {
    memo().lock().ok()?.get(key).cloned()
}

pub fn insert(key: Vec<u64>, factors: Vec<f64>) {
    if let Ok(mut m) = memo().lock() {
        if m.len() < MAX_POINTS {
            m.insert(key, Arc::new(factors));
        }
    }
}
