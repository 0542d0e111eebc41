//! Fourth-order Runge-Kutta with step-doubling error control (JTO eqs
//! (21)–(23)).

pub(crate) const N: usize = 5;
pub(crate) type State = [f64; N];

pub(crate) fn rk4<F: FnMut(f64, &State) -> State>(f: &mut F, t: f64, y: &State, h: f64) -> State {
    let add = |a: &State, b: &State, s: f64| -> State {
        let mut r = *a;
        for i in 0..N {
            r[i] += s * b[i];
        }
        r
    };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    let mut r = *y;
    for i in 0..N {
        r[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    r
}

/// Result of one controlled step.
pub(crate) struct Step {
    pub h: f64,
    pub y: State,
    pub h_next: f64,
}

/// One step of at most `h_try`, halving (never below `h_min`) until the
/// step-doubling estimate of the local error, |y_(2×h/2) − y_h| / 15 per
/// component, is within `tol · max(1, |y|)`. At `h_min` the step is accepted
/// whatever the estimate. The more accurate two-half-step result is returned.
fn controlled_step<F: FnMut(f64, &State) -> State>(
    f: &mut F,
    t: f64,
    y: &State,
    h_try: f64,
    h_min: f64,
    h_max: f64,
    tol: f64,
) -> Step {
    let mut h = h_try;
    loop {
        let y1 = rk4(f, t, y, h);
        let ym = rk4(f, t, y, 0.5 * h);
        let y2 = rk4(f, t + 0.5 * h, &ym, 0.5 * h);
        let mut err: f64 = 0.0;
        for i in 0..N {
            let e = (y2[i] - y1[i]).abs() / 15.0 / y[i].abs().max(1.0);
            err = err.max(if e.is_finite() { e } else { f64::INFINITY });
        }
        if err <= tol || h <= h_min * (1.0 + 1e-12) {
            let grow = if err == 0.0 {
                2.0
            } else {
                (0.9 * (tol / err).powf(0.2)).clamp(0.2, 2.0)
            };
            return Step {
                h,
                y: y2,
                h_next: (h * grow).clamp(h_min, h_max),
            };
        }
        let shrink = (0.9 * (tol / err).powf(0.25)).clamp(0.1, 0.5);
        h = (h * shrink).max(h_min);
    }
}

/// The first error the rate function of a step met (rates must return a
/// state, so JTO's and FLI's keep it here and give zero rates), returned
/// once the step is done.
#[derive(Default)]
pub(crate) struct RateError(std::cell::RefCell<Option<crate::TrajectoryError>>);

impl RateError {
    /// Keep `e` unless an earlier error is kept.
    pub fn set(&self, e: crate::TrajectoryError) {
        let mut c = self.0.borrow_mut();
        if c.is_none() {
            *c = Some(e);
        }
    }
    /// The kept error, if any, as an `Err` (and no longer kept).
    pub fn check(&self) -> Result<(), crate::TrajectoryError> {
        self.0.borrow_mut().take().map_or(Ok(()), Err)
    }
}

/// Step-size limits and tolerance of an integration (JTO's and FLI's
/// `min_step_s`, `max_step_s`, `tolerance`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepControl {
    pub min_step_s: f64,
    pub max_step_s: f64,
    pub tolerance: f64,
}

/// One step of the integration loop of JTO and FLI: `controlled_step` from
/// a try of `h_try` (never below the minimum step, or `h_try` if that is
/// smaller), and the step to try next after it (the previous step being
/// `h_step`).
pub(crate) fn advance<F: FnMut(f64, &State) -> State>(
    f: &mut F,
    t: f64,
    y: &State,
    h_try: f64,
    h_step: f64,
    c: StepControl,
) -> (Step, f64) {
    let st = controlled_step(
        f,
        t,
        y,
        h_try,
        c.min_step_s.min(h_try),
        c.max_step_s,
        c.tolerance,
    );
    let next = next_step(&st, h_try, h_step, c.max_step_s);
    (st, next)
}

/// The step to try next after `controlled_step` accepted `st` from a try of
/// `h_try` (the previous step being `h_step`): the controller's suggestion,
/// but not below the previous step when the try was only clipped by a
/// limit (event, output time), and never above `max_step`.
fn next_step(st: &Step, h_try: f64, h_step: f64, max_step: f64) -> f64 {
    if (st.h - h_try).abs() <= 1e-15 * h_try.max(1.0) {
        st.h_next
            .max(if h_try < h_step { h_step } else { 0.0 })
            .min(max_step)
    } else {
        st.h_next
    }
}

/// The step length in [0, `h`] at which an event first holds (`reached`
/// true), located by 60 bisections of the RK4 step of `f` from (t, y):
/// the upper end of the last bracket, so the event holds there.
pub(crate) fn locate_event<F, E>(
    f: &mut F,
    t: f64,
    y: &State,
    h: f64,
    mut reached: impl FnMut(f64, &State) -> Result<bool, E>,
) -> Result<f64, E>
where
    F: FnMut(f64, &State) -> State,
{
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let ym = rk4(f, t, y, mid);
        if reached(t + mid, &ym)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}
