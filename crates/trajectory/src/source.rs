//! Source Variables Table recorder shared by all methods.

use crate::{AmbientState, SourceState, SourceUpdate};

/// One candidate sample of the source variables.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample {
    pub time_s: f64,
    pub speed_m_s: f64,
    pub power: f64,
    pub flap_deg: f64,
    pub gear_down: bool,
    pub amb: AmbientState,
}

impl Sample {
    fn row(&self) -> SourceState {
        SourceState {
            time_s: self.time_s,
            mach: self.speed_m_s / self.amb.sound_speed_m_s,
            power_setting: self.power,
            flap_deg: self.flap_deg,
            gear_down: if self.gear_down { 1.0 } else { 0.0 },
            density_kg_m3: self.amb.density_kg_m3,
            sound_speed_m_s: self.amb.sound_speed_m_s,
            viscosity_kg_m_s: self.amb.viscosity_kg_m_s,
            humidity_pct_mole: self.amb.humidity_pct_mole,
        }
    }
}

pub(crate) struct Recorder {
    pub rows: Vec<SourceState>,
    crit: SourceUpdate,
    last_sample: Option<Sample>,
}

fn rel_changed(new: f64, old: f64, tol: f64) -> bool {
    (new - old).abs() > tol * old.abs()
}

impl Recorder {
    pub fn new(crit: SourceUpdate) -> Self {
        Recorder {
            rows: Vec::new(),
            crit,
            last_sample: None,
        }
    }

    /// Always write a row (start of a segment / stage, configuration event).
    pub fn force(&mut self, s: Sample) {
        if let Some(last) = self.rows.last() {
            if (last.time_s - s.time_s).abs() <= 1e-9 {
                self.rows.pop();
            }
        }
        self.rows.push(s.row());
        self.last_sample = Some(s);
    }

    /// Write a row if any update criterion is exceeded relative to the last row.
    pub fn offer(&mut self, s: Sample) {
        self.last_sample = Some(s);
        let r = s.row();
        let Some(last) = self.rows.last() else {
            self.rows.push(r);
            return;
        };
        let c = &self.crit;
        let changed = (r.mach - last.mach).abs() > c.delta_mach
            || (r.power_setting - last.power_setting).abs()
                > c.delta_power * last.power_setting.abs()
            || r.flap_deg != last.flap_deg
            || r.gear_down != last.gear_down
            || rel_changed(r.density_kg_m3, last.density_kg_m3, c.ambient_relative)
            || rel_changed(r.sound_speed_m_s, last.sound_speed_m_s, c.ambient_relative)
            || rel_changed(
                r.viscosity_kg_m_s,
                last.viscosity_kg_m_s,
                c.ambient_relative,
            )
            || (r.humidity_pct_mole - last.humidity_pct_mole).abs()
                > (c.ambient_relative * last.humidity_pct_mole.abs()).max(1e-6);
        if changed {
            self.rows.push(r);
        }
    }

    /// Close the table with a row at the final time (so the table spans the
    /// whole path).
    pub fn finish(mut self) -> Vec<SourceState> {
        if let Some(s) = self.last_sample {
            let need = self
                .rows
                .last()
                .map(|l| (l.time_s - s.time_s).abs() > 1e-9)
                .unwrap_or(true);
            if need {
                self.rows.push(s.row());
            }
        }
        self.rows
    }
}
