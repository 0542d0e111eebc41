//! Ground-effect factors of a path point by the bits of everything they
//! depend on (ground, geometry, sound speed, subband frequencies), and its
//! absorption factors (eq 14) by theirs (the path averages ᾱ, the path
//! length, the run's subband weights), kept for the process: the PRO runs
//! of an aircraft's components share the points.
//! A hit is exactly the value the evaluation gives; the memo stops growing
//! at `MAX_POINTS`, which only costs recomputation.
//!
//! Runs at the same time split the work: a run claims each of its points
//! not yet claimed ([`claim`]), computes those, then takes the others
//! ([`wait`]), waiting only for points another run is computing. A claim
//! is released when dropped unfulfilled (an error, a panic), and its
//! waiters then compute the point themselves: no run waits on a point no
//! one is computing. A claimant computes between claim and fulfilment
//! without waiting on anything, so waits always end.

use crate::ground::{
    cos_incidence, factor_from_reflection, hard_factor, require_non_negative, require_positive,
    spherical_reflection, GroundEffect, GroundError, ReflectionGeometry, Surface,
};
use num_complex::Complex64;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::hash::{BuildHasherDefault, Hash, Hasher};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, OnceLock};

const MAX_POINTS: usize = 4096;

enum Slot {
    /// Claimed, being computed.
    Pending,
    Ready(Arc<Vec<f64>>),
}

struct Memo {
    slots: Mutex<Slots>,
    /// Signalled when a pending slot is fulfilled or released.
    settled: Condvar,
}

fn memo() -> &'static Memo {
    static MEMO: OnceLock<Memo> = OnceLock::new();
    MEMO.get_or_init(|| Memo {
        slots: Mutex::new(Slots::default()),
        settled: Condvar::new(),
    })
}

/// The slots, or None when a panic poisoned them (the memo is then
/// bypassed: every run computes its own points).
fn slots() -> Option<MutexGuard<'static, Slots>> {
    memo().slots.lock().ok()
}

/// A point's key: the bits, and their hash computed once (a key is looked
/// up several times; SipHash per lookup cost more than the lookups).
#[derive(Clone, PartialEq, Eq)]
pub struct Key {
    hash: u64,
    bits: Vec<u64>,
}

impl Key {
    pub fn new(bits: Vec<u64>) -> Key {
        // FxHash's step per word, then MurmurHash3's finaliser.
        let mut h = bits.iter().fold(0u64, |h, x| {
            (h.rotate_left(5) ^ x).wrapping_mul(0x517c_c1b7_2722_0a95)
        });
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        Key { hash: h, bits }
    }
}

impl Hash for Key {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_u64(self.hash);
    }
}

/// The hasher of [`Key`]s: their hash as it is.
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(*b);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = x;
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

type Slots = HashMap<Key, Slot, BuildHasherDefault<KeyHasher>>;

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

/// What [`claim`] found.
pub enum Claim {
    /// Computed already.
    Ready(Arc<Vec<f64>>),
    /// This caller's to compute and [`Pending::fulfil`].
    Mine(Pending),
    /// Another caller is computing it ([`wait`] for it): the key back.
    Theirs(Key),
    /// The memo is full (or unusable): compute without it.
    Bypass,
}

/// A claimed point; released (removed, waiters woken) when dropped
/// unfulfilled.
pub struct Pending {
    key: Option<Key>,
}

impl Pending {
    pub fn fulfil(mut self, factors: Vec<f64>) -> Arc<Vec<f64>> {
        let v = Arc::new(factors);
        if let Some(key) = self.key.take() {
            let mut m = memo().slots.lock().unwrap_or_else(|e| e.into_inner());
            m.insert(key, Slot::Ready(v.clone()));
            drop(m);
            memo().settled.notify_all();
        }
        v
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if let Some(key) = self.key.take() {
            // A poisoned lock still releases the claim.
            let mut m = memo().slots.lock().unwrap_or_else(|e| e.into_inner());
            m.remove(&key);
            drop(m);
            memo().settled.notify_all();
        }
    }
}

/// Claim `key` unless it is computed or claimed already.
pub fn claim(key: Key) -> Claim {
    let Some(mut m) = slots() else {
        return Claim::Bypass;
    };
    match m.get(&key) {
        Some(Slot::Ready(v)) => Claim::Ready(v.clone()),
        Some(Slot::Pending) => Claim::Theirs(key),
        None if m.len() >= MAX_POINTS => Claim::Bypass,
        None => {
            m.insert(key.clone(), Slot::Pending);
            Claim::Mine(Pending { key: Some(key) })
        }
    }
}

/// The factors of `key`, waiting while another caller computes them; None
/// when no one has them (never claimed, or released unfulfilled).
pub fn wait(key: &Key) -> Option<Arc<Vec<f64>>> {
    let mut m = slots()?;
    loop {
        match m.get(key) {
            Some(Slot::Ready(v)) => return Some(v.clone()),
            Some(Slot::Pending) => m = memo().settled.wait(m).ok()?,
            None => return None,
        }
    }
}

/// Keep factors computed without a claim (while there is room and no one
/// has them).
pub fn insert(key: Key, factors: Arc<Vec<f64>>) {
    if let Some(mut m) = slots() {
        if m.len() < MAX_POINTS && !m.contains_key(&key) {
            m.insert(key, Slot::Ready(factors));
        }
    }
}

/// A point's factors after [`share`].
pub enum Shared {
    /// Computed here or found computed.
    Have(Arc<Vec<f64>>),
    /// Claimed by another run: [`wait`] for this key.
    Theirs(Key),
    /// Left to the caller (no geometry, an error, a full memo): computed
    /// and reported where the point is reached.
    Compute,
}

/// The observer state, ground and sound speed of a point (eqs 19–20: ρ and
/// c at the observer) and its geometry (eqs 15–18), as PRO takes them.
pub struct PointGround {
    pub ground: GroundEffect,
    pub sound_speed_m_s: f64,
    pub geometry: Result<ReflectionGeometry, crate::ground::GroundError>,
}

/// The memo key of a point: [`key`] and the number of the run's subband
/// frequencies ([`frequencies_id`]).
pub fn point_key(pg: &PointGround, geo: &ReflectionGeometry, frequencies_id: u64) -> Key {
    let mut k = key(&pg.ground, geo, pg.sound_speed_m_s);
    k.push(frequencies_id);
    Key::new(k)
}

/// The number of a run's subband frequencies for [`point_key`] (by their
/// bits, [`intern`]ed: a key holds the number, not the ~120 words).
pub fn frequencies_id(frequencies_hz: &[f64]) -> u64 {
    let mut words = vec![FREQUENCIES];
    words.extend(frequencies_hz.iter().map(|f| f.to_bits()));
    intern(words)
}

/// Claim and compute every key of `keys` no one has claimed, in order
/// (runs on the same geometry then take turns), and note the rest.
/// `compute(i)` evaluates the i-th (None: an error, left to the caller;
/// a key None: nothing to share).
pub fn share<F>(keys: Vec<Option<Key>>, mut compute: F) -> Vec<Shared>
where
    F: FnMut(usize) -> Option<Vec<f64>>,
{
    keys.into_iter()
        .enumerate()
        .map(|(i, k)| {
            let Some(k) = k else {
                return Shared::Compute;
            };
            match claim(k) {
                Claim::Ready(v) => Shared::Have(v),
                Claim::Theirs(k) => Shared::Theirs(k),
                Claim::Bypass => Shared::Compute,
                // An error releases the claim (dropped unfulfilled).
                Claim::Mine(p) => compute(i).map_or(Shared::Compute, |v| Shared::Have(p.fulfil(v))),
            }
        })
        .collect()
}

/// A point's shared factors (waiting for another run's); else None, with
/// the key to keep the caller's own under when another run gave up.
pub fn take(shared: Option<Shared>) -> (Option<Arc<Vec<f64>>>, Option<Key>) {
    match shared {
        Some(Shared::Have(v)) => (Some(v), None),
        Some(Shared::Theirs(k)) => (wait(&k), Some(k)),
        _ => (None, None),
    }
}

/// First word of absorption keys (ground keys start with their surface's
/// tag, 0 or 1).
const ABSORPTION: u64 = 2;
/// First word of interned subband frequencies (the other interned words,
/// absorption weights, start with a band index).
const FREQUENCIES: u64 = u64::MAX - 1;

/// A number for a run's words (the same words, the same number, for the
/// process): what a key needs of settings too long to repeat in each.
pub fn intern(words: Vec<u64>) -> u64 {
    static SEEN: Mutex<Vec<Vec<u64>>> = Mutex::new(Vec::new());
    let mut seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
    match seen.iter().position(|w| *w == words) {
        Some(i) => i as u64,
        None => {
            seen.push(words);
            seen.len() as u64 - 1
        }
    }
}

/// The key of a point's absorption factors (eq 14 per subband): the run's
/// interned subband weights, the path length r − r_s and the path
/// averages ᾱ by table band, everything the factors depend on.
pub fn absorption_key(weights_id: u64, path_m: f64, path_alpha: &[f64]) -> Key {
    let mut k = vec![
        ABSORPTION,
        weights_id,
        path_m.to_bits(),
        path_alpha.len() as u64,
    ];
    k.extend(path_alpha.iter().map(|a| a.to_bits()));
    Key::new(k)
}

/// Eq (18) at a run's fixed subband frequencies, for one ground and sound
/// speed: [`GroundEffect::subband_factor_for`] at each frequency, bit for
/// bit (the same operations in the same order), with what does not depend
/// on the point done once: η and the admittance (eqs 13–14, two `powf`
/// per frequency), 2πf/c and ε; and what does not depend on the
/// frequency (the point's checks, cos θ) once per point.
#[derive(Debug, Clone)]
pub struct SubbandFactors {
    ground: GroundEffect,
    sound_speed_m_s: f64,
    epsilon: f64,
    /// Per subband: 2πf/c, and ν or the error its evaluation gives.
    wavenumber: Vec<f64>,
    admittance: Vec<Result<Complex64, GroundError>>,
}

impl SubbandFactors {
    pub fn new(ground: &GroundEffect, frequencies_hz: &[f64], sound_speed_m_s: f64) -> Self {
        Self {
            ground: *ground,
            sound_speed_m_s,
            epsilon: ground.epsilon(),
            wavenumber: frequencies_hz
                .iter()
                .map(|f| 2.0 * PI * f / sound_speed_m_s)
                .collect(),
            admittance: frequencies_hz
                .iter()
                .map(|f| ground.admittance(*f))
                .collect(),
        }
    }

    /// Whether this evaluates for `ground` and `sound_speed_m_s` (by bits).
    pub fn is_for(&self, ground: &GroundEffect, sound_speed_m_s: f64) -> bool {
        self.ground == *ground && self.sound_speed_m_s.to_bits() == sound_speed_m_s.to_bits()
    }

    /// G of every subband at `geo` into `out`, or the first subband's
    /// error (its index and the error `subband_factor_for` gives there).
    pub fn factors(
        &self,
        geo: &ReflectionGeometry,
        out: &mut Vec<f64>,
    ) -> Result<(), (usize, GroundError)> {
        out.clear();
        let (r1, dr, c) = (geo.r_direct_m, geo.path_difference_m, self.sound_speed_m_s);
        // factor_with_epsilon's checks, in its order: these two before the
        // admittance, the rest after it.
        let before = require_positive("r_direct_m", r1)
            .and_then(|_| require_non_negative("path_difference_m", dr));
        let r2 = r1 + dr;
        let after = require_positive("r_reflected_m", r2)
            .and_then(|_| require_positive("sound_speed_m_s", c))
            .and_then(|_| cos_incidence(geo.incidence_angle_rad));
        let hard = self.ground.surface == Surface::Hard;
        for (j, (k, adm)) in self.wavenumber.iter().zip(&self.admittance).enumerate() {
            let fail = |e: GroundError| (j, e);
            before.clone().map_err(fail)?;
            let adm = adm.clone().map_err(fail)?;
            let cos_theta = after.clone().map_err(fail)?;
            let k_dr = k * dr;
            out.push(if hard {
                hard_factor(k_dr, self.ground.incoherence, self.epsilon)
            } else {
                let q = spherical_reflection(cos_theta, adm, k * r2);
                factor_from_reflection(q, k_dr, self.ground.incoherence, self.epsilon)
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Keys no path point has (the memo is the process's): a tag the real
    /// keys never start with.
    fn test_key(n: u64) -> Key {
        Key::new(vec![u64::MAX, n])
    }

    /// The run's evaluator gives `subband_factor_for`'s bits at every
    /// subband, and its first error with the subband it arose at.
    #[test]
    fn subband_factors_are_subband_factor_for() {
        let freqs: Vec<f64> = (0..40).map(|i| 40.0 * 1.17f64.powi(i)).collect();
        let c = 345.1;
        let geos = [
            crate::ground::reflection_geometry_from_elevation(3783.2, -0.0003, 1.2192).unwrap(),
            crate::ground::reflection_geometry_from_elevation(120.0, 0.4, 1.2).unwrap(),
            crate::ground::reflection_geometry(300.0, 10.0, 0.0).unwrap(),
            crate::ground::reflection_geometry(0.0, 1.2, 50.0).unwrap(),
        ];
        let soft = GroundEffect {
            air_density_kg_m3: 1.18,
            ..GroundEffect::default()
        };
        let mut out = Vec::new();
        for g in [soft, GroundEffect::hard()] {
            let ev = SubbandFactors::new(&g, &freqs, c);
            assert!(ev.is_for(&g, c) && !ev.is_for(&g, 345.0));
            for geo in &geos {
                ev.factors(geo, &mut out).unwrap();
                assert_eq!(out.len(), freqs.len());
                for (f, x) in freqs.iter().zip(&out) {
                    let want = g.subband_factor_for(*f, geo, c).unwrap();
                    assert_eq!(x.to_bits(), want.to_bits(), "{f} Hz");
                }
            }
        }
        // A geometry error is the first subband's, an admittance error
        // (here a frequency that is not positive) its own subband's.
        let mut bad = geos[0];
        bad.path_difference_m = -1.0;
        let ev = SubbandFactors::new(&soft, &freqs, c);
        let (j, e) = ev.factors(&bad, &mut out).unwrap_err();
        assert_eq!(
            (j, e),
            (0, soft.subband_factor_for(freqs[0], &bad, c).unwrap_err())
        );
        let ev = SubbandFactors::new(&soft, &[100.0, 0.0, 200.0], c);
        let (j, e) = ev.factors(&geos[1], &mut out).unwrap_err();
        assert_eq!(
            (j, e),
            (1, soft.subband_factor_for(0.0, &geos[1], c).unwrap_err())
        );
    }

    #[test]
    fn a_point_is_claimed_once_and_waiters_get_its_value() {
        let k = test_key(1);
        let Claim::Mine(p) = claim(k.clone()) else {
            panic!("a new key is the first caller's");
        };
        assert!(matches!(claim(k.clone()), Claim::Theirs(_)));
        let waiter = {
            let k = k.clone();
            std::thread::spawn(move || wait(&k))
        };
        std::thread::sleep(std::time::Duration::from_millis(20));
        p.fulfil(vec![1.5, 2.5]);
        assert_eq!(waiter.join().unwrap().as_deref(), Some(&vec![1.5, 2.5]));
        assert!(matches!(claim(k.clone()), Claim::Ready(v) if *v == vec![1.5, 2.5]));
        // insert keeps what is there.
        insert(k.clone(), Arc::new(vec![9.0]));
        assert_eq!(wait(&k).as_deref(), Some(&vec![1.5, 2.5]));
    }

    #[test]
    fn a_claim_dropped_or_panicking_releases_its_waiters() {
        let k = test_key(2);
        let Claim::Mine(p) = claim(k.clone()) else {
            panic!("a new key is the first caller's");
        };
        let waiter = {
            let k = k.clone();
            std::thread::spawn(move || wait(&k))
        };
        std::thread::sleep(std::time::Duration::from_millis(20));
        drop(p);
        assert_eq!(waiter.join().unwrap(), None);
        // The key is free again: a claimant that panics releases it too.
        let claimant = {
            let k = k.clone();
            std::thread::spawn(move || {
                let _p = match claim(k) {
                    Claim::Mine(p) => p,
                    _ => return,
                };
                std::thread::sleep(std::time::Duration::from_millis(20));
                panic!("claimant fails");
            })
        };
        std::thread::sleep(std::time::Duration::from_millis(5));
        let w = wait(&k);
        assert!(claimant.join().is_err());
        assert_eq!(w, None);
        assert!(matches!(claim(k), Claim::Mine(_)));
    }

    #[test]
    fn interned_words_and_absorption_keys() {
        let (a, b) = (vec![7, 1, 2], vec![7, 1, 3]);
        let (ia, ib) = (intern(a.clone()), intern(b));
        assert_ne!(ia, ib);
        assert_eq!(intern(a), ia);
        let k = absorption_key(ia, 100.0, &[1e-3, 2e-3]);
        assert!(k == absorption_key(ia, 100.0, &[1e-3, 2e-3]));
        assert!(k != absorption_key(ib, 100.0, &[1e-3, 2e-3]));
        assert!(k != absorption_key(ia, 100.0, &[1e-3, 2.000_000_000_000_001e-3]));
        assert!(k != absorption_key(ia, 100.0, &[1e-3]));
    }

    /// Two callers sharing their points compute each point once between
    /// them, and both end with every point's value.
    #[test]
    fn sharing_callers_split_the_points() {
        let points: Vec<PointGround> = (0..64)
            .map(|i| PointGround {
                ground: GroundEffect {
                    incoherence: 0.0123,
                    ..GroundEffect::default()
                },
                sound_speed_m_s: 340.0,
                geometry: crate::ground::reflection_geometry(10.0 + i as f64, 1.2, 100.0),
            })
            .collect();
        let freqs = [100.0, 200.0];
        let computed = std::sync::atomic::AtomicUsize::new(0);
        let run = || {
            let keys = points
                .iter()
                .map(|pg| {
                    Some(point_key(
                        pg,
                        pg.geometry.as_ref().unwrap(),
                        frequencies_id(&freqs),
                    ))
                })
                .collect();
            let shared = share(keys, |i| {
                computed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                std::thread::sleep(std::time::Duration::from_micros(200));
                Some(vec![points[i].geometry.as_ref().unwrap().r_direct_m])
            });
            shared
                .into_iter()
                .zip(&points)
                .map(|(s, pg)| match take(Some(s)) {
                    (Some(v), _) => v[0],
                    (None, _) => pg.geometry.as_ref().unwrap().r_direct_m,
                })
                .collect::<Vec<f64>>()
        };
        let (a, b) = std::thread::scope(|sc| {
            let a = sc.spawn(run);
            let b = sc.spawn(run);
            (a.join().unwrap(), b.join().unwrap())
        });
        let want: Vec<f64> = points
            .iter()
            .map(|p| p.geometry.as_ref().unwrap().r_direct_m)
            .collect();
        assert_eq!((a, b), (want.clone(), want));
        assert_eq!(computed.into_inner(), points.len());
    }
}
