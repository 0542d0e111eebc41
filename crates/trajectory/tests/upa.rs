//! UPA (user path) as a deck module: a user's table, LOADed from CSV the
//! way LOAD does it (units converted from the header suffixes), completed
//! into `flight_path` and `source_variables`; checked against closed forms
//! computed here (straight paths at constant speed or uniform
//! acceleration, ISA sound speed) and the update rule of the other modules.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anopp_core::csvio::{interpret_units, read_csv};

use anopp_core::{ErrorKind, Location, Table, UnitSystem, Value};
use atmosphere::{atmosphere, isa_levels, AtmosphereInput};
use trajectory::{path_tables, Trajectory, Upa};

const DEG: f64 = std::f64::consts::PI / 180.0;
const FT: f64 = 0.3048;

fn loc(line: usize) -> Location {
    Location {
        file: "deck.toml".into(),
        line,
        column: 1,
    }
}

/// ISA standard day from 0 to 6000 m (ATM's own computation).
fn isa() -> Table {
    atmosphere(&AtmosphereInput {
        ground_altitude_m: 0.0,
        ground_pressure_pa: 101325.0,
        delta_h_m: 50.0,
        levels: isa_levels(0.0, 0.0, 6000.0, 70.0),
    })
    .unwrap()
    .to_table()
}

/// ISA sound speed in closed form, m/s, at geopotential altitude z (troposphere).
fn isa_c(z: f64) -> f64 {
    (1.4 * 287.05287 * (288.15 - 0.0065 * z)).sqrt()
}

/// A CSV file in a fresh folder, read as LOAD reads it.
fn load_csv(name: &str, text: &str) -> Table {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("upa-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{name}.csv"));
    std::fs::write(&p, text).unwrap();
    let raw = read_csv(&p, 0).unwrap();
    let mut t = interpret_units(raw.clone());
    t.row_lines = raw.row_lines.clone();
    t.origin = p.display().to_string();
    t
}

struct Out {
    fp: Table,
    sv: Table,
    warnings: Vec<String>,
}

impl Out {
    fn col(&self, n: &str) -> Vec<f64> {
        self.fp.real(n).unwrap().to_vec()
    }
    fn scol(&self, n: &str) -> Vec<f64> {
        self.sv.real(n).unwrap().to_vec()
    }
}

/// Run UPA as the executive would, with `user_path` and `atmosphere` in the
/// data base.
fn run(given: &[(&str, Value)], path: Table) -> anopp_core::Result<Out> {
    let mut store = BTreeMap::new();
    store.insert("atmosphere".to_string(), isa());
    store.insert("user_path".to_string(), path);
    let given: Vec<(String, Value, Location)> = given
        .iter()
        .enumerate()
        .map(|(i, (k, v))| (k.to_string(), v.clone(), loc(i + 2)))
        .collect();
    let run = anopp_core::module::run_standalone(&Upa, &given, &store, UnitSystem::Si)?;
    let mut fp = None;
    let mut sv = None;
    for (name, t) in run.outputs {
        t.validate().unwrap();
        match name.as_str() {
            "flight_path" => fp = Some(t),
            "source_variables" => sv = Some(t),
            other => panic!("unexpected output {other}"),
        }
    }
    Ok(Out {
        fp: fp.unwrap(),
        sv: sv.unwrap(),
        warnings: run.warnings,
    })
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// A straight 3° climb at a constant 160 kt-ish 270 ft/s, given in feet at
/// unequal time steps, positions only: speed, climb angle, attitude from the
/// `alpha` parameter, and Mach = V/c(runway_altitude + h) in closed form.
#[test]
fn straight_climb_in_feet_speed_and_mach_closed_form() {
    let (v_ft, gam) = (270.0, 3.0 * DEG);
    let times = [0.0, 1.0, 2.5, 5.0, 10.0, 12.0, 20.0, 30.0, 45.0, 60.0];
    let mut csv = String::from("time_s,x_ft,altitude_ft\n");
    for &t in &times {
        let s = v_ft * t;
        csv.push_str(&format!(
            "{t},{},{}\n",
            -12000.0 + s * gam.cos(),
            1000.0 + s * gam.sin()
        ));
    }
    let path = load_csv("climb", &csv);
    let out = run(
        &[
            ("alpha", Value::Real(4.0)),
            ("runway_altitude", Value::Real(100.0)),
            ("power_setting", Value::Real(85.0)),
        ],
        path,
    )
    .unwrap();
    // exactly the columns SFO/JTO/JLD/FLI write
    let (fp0, sv0) = path_tables(&Trajectory::default());
    let names = |t: &Table| t.columns.iter().map(|c| c.name()).collect::<Vec<_>>();
    assert_eq!(names(&out.fp), names(&fp0));
    assert_eq!(names(&out.sv), names(&sv0));

    let v = v_ft * FT;
    let (t, x, h, z) = (
        out.col("time_s"),
        out.col("x_m"),
        out.col("altitude_m"),
        out.col("z_m"),
    );
    assert_eq!(t, times.to_vec());
    let (sp, g, m) = (
        out.col("speed_m_s"),
        out.col("flight_path_angle_deg"),
        out.col("mach"),
    );
    for i in 0..t.len() {
        let s = v * t[i];
        assert!(close(x[i], (-12000.0 * FT) + s * gam.cos(), 1e-9));
        assert!(close(h[i], 1000.0 * FT + s * gam.sin(), 1e-9));
        assert_eq!(z[i], -h[i]);
        // rates from second-order differences are exact for a straight
        // path at constant speed (to the CSV's printed digits)
        assert!(close(sp[i], v, 1e-9), "V at {}: {} vs {v}", t[i], sp[i]);
        assert!(close(g[i], 3.0, 1e-9), "γ at {}: {}", t[i], g[i]);
        assert!(close(out.col("body_theta_deg")[i], 7.0, 1e-9));
        assert_eq!(out.col("wind_theta_deg")[i], -4.0);
        assert_eq!(out.col("body_psi_deg")[i], 0.0);
        assert_eq!(out.col("body_phi_deg")[i], 0.0);
        // Mach against the closed-form ISA sound speed at 100 m + h
        // (ATM's table is linear between 50 m levels: ≤ 1e-6 relative)
        let c = isa_c(100.0 + h[i]);
        assert!(
            close(m[i], v / c, 1e-6),
            "M at {}: {} vs {}",
            t[i],
            m[i],
            v / c
        );
    }
    // source rows: first and last time, power from the parameter, and each
    // row in between triggered by ΔM or a 1 % ambient change
    let (st, sm, sp) = (
        out.scol("time_s"),
        out.scol("mach"),
        out.scol("power_setting"),
    );
    assert_eq!(st[0], 0.0);
    assert_eq!(*st.last().unwrap(), 60.0);
    assert!(sp.iter().all(|&p| p == 85.0));
    assert!(out.scol("gear_down").iter().all(|&g| g == 1.0));
    let (rho, hum) = (out.scol("density_kg_m3"), out.scol("humidity_pct_mole"));
    for k in 1..st.len() - 1 {
        let moved = (sm[k] - sm[k - 1]).abs() > 0.05
            || (rho[k] - rho[k - 1]).abs() > 0.01 * rho[k - 1]
            || (hum[k] - hum[k - 1]).abs() > 0.01 * hum[k - 1];
        assert!(moved, "row at {} without a trigger", st[k]);
    }
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
}

/// Uniform acceleration along a straight line at unequal steps: V = a t from
/// the positions exactly (second-order differences are exact for quadratics),
/// and the heading of a path flown towards −x and +y.
#[test]
fn uniform_acceleration_and_heading() {
    let (a, psi) = (2.0, 135.0 * DEG);
    let times = [0.0, 0.7, 1.5, 3.0, 3.5, 6.0, 9.0];
    let mut csv = String::from("time_s,x_m,y_m,z_m\n");
    for &t in &times {
        let s = 10.0 * t + 0.5 * a * t * t;
        csv.push_str(&format!("{t},{},{},-50\n", s * psi.cos(), s * psi.sin()));
    }
    let out = run(&[], load_csv("accel", &csv)).unwrap();
    let (t, v) = (out.col("time_s"), out.col("speed_m_s"));
    for i in 0..t.len() {
        assert!(
            close(v[i], 10.0 + a * t[i], 1e-9),
            "V at {}: {}",
            t[i],
            v[i]
        );
        assert!(close(out.col("body_psi_deg")[i], 135.0, 1e-9));
        assert!(out.col("flight_path_angle_deg")[i].abs() < 1e-9);
        assert_eq!(out.col("altitude_m")[i], 50.0);
    }
}

/// Given columns win over the derivations; a power ramp writes a row each
/// time the power has moved by more than delta_power, the gear change at
/// once; with delta_power = 0 every change is a row.
#[test]
fn given_columns_and_power_update_rule() {
    let mut csv = String::from(
        "time_s,x_m,altitude_m,speed_m_s,flight_path_angle_deg,power_setting,gear_down,flap_deg\n",
    );
    for k in 0..=40 {
        let t = k as f64;
        let power = 100.0 - 0.5 * t; // 0.5 per second, about 0.5-0.6 % per row
        let gear = if t < 10.0 { 1 } else { 0 };
        csv.push_str(&format!("{t},{},300,77,2.5,{power},{gear},15\n", 80.0 * t));
    }
    let out = run(&[], load_csv("cols", &csv)).unwrap();
    assert!(out.col("speed_m_s").iter().all(|&v| v == 77.0));
    assert!(out
        .col("flight_path_angle_deg")
        .iter()
        .all(|&g| close(g, 2.5, 1e-12)));
    let (st, sp, sg) = (
        out.scol("time_s"),
        out.scol("power_setting"),
        out.scol("gear_down"),
    );
    assert!(out.scol("flap_deg").iter().all(|&f| f == 15.0));
    // gear up at t = 10 exactly
    let up = sg.iter().position(|&g| g == 0.0).unwrap();
    assert_eq!(st[up], 10.0);
    // each interior row: the gear change or > 1 % power change since the
    // last row; and no input row skipped where the power had moved > 1 %
    for k in 1..st.len() - 1 {
        let moved = (sp[k] - sp[k - 1]).abs() > 0.01 * sp[k - 1];
        assert!(moved || k == up, "row at {}", st[k]);
    }
    for w in st.windows(2) {
        // between rows every input row's power is within 1 % of the first
        for ti in (w[0] as usize + 1)..(w[1] as usize) {
            let p_row = 100.0 - 0.5 * w[0];
            let p = 100.0 - 0.5 * ti as f64;
            assert!((p - p_row).abs() <= 0.01 * p_row + 1e-12, "t = {ti}");
        }
    }
    assert!(st.len() < 25, "{} rows for 41 input rows", st.len());
    let all = run(
        &[("delta_power", Value::Real(0.0))],
        load_csv("cols0", &csv),
    )
    .unwrap();
    assert_eq!(all.scol("time_s").len(), 41);
}

/// Bad tables are input errors naming the column or the file line.
#[test]
fn bad_user_paths_are_input_errors() {
    let cases = [
        ("time_s,altitude_m\n0,10\n1,10\n", "`x_m`"),
        ("time_s,x_m\n0,0\n1,10\n", "`altitude_m`"),
        ("time_s,x_m,altitude_m\n0,0,10\n0,10,10\n", "line 3"),
        (
            "time_s,x_m,altitude_m,gear_down\n0,0,10,1\n1,10,10,0.5\n",
            "line 3",
        ),
        (
            "time_s,x_m,altitude_m,z_m\n0,0,10,-10\n1,10,10,10\n",
            "disagree",
        ),
        (
            "time_s,x_m,altitude_m,speed_m_s\n0,0,10,-3\n1,10,10,3\n",
            "negative",
        ),
        ("time_s,x_m,altitude_m\n0,0,10\n", "one row"),
    ];
    for (i, (csv, says)) in cases.iter().enumerate() {
        let e = match run(&[], load_csv(&format!("bad{i}"), csv)) {
            Err(e) => e,
            Ok(_) => panic!("case {i} accepted"),
        };
        assert_eq!(e.kind, ErrorKind::Input, "{}", e.message);
        assert!(
            e.message.contains(says) && e.message.contains("input `path`"),
            "case {i}: {}",
            e.message
        );
    }
    // a parameter out of range names its key
    let ok = "time_s,x_m,altitude_m\n0,0,10\n1,10,10\n";
    let e = match run(&[("flap", Value::Real(95.0))], load_csv("badflap", ok)) {
        Err(e) => e,
        Ok(_) => panic!("flap 95 accepted"),
    };
    assert!(e.message.contains("`flap`"), "{}", e.message);
}
