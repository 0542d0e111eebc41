//! FLI (manual 2.3) against closed forms and force/energy balances computed
//! here, never against this code's own output.

use std::collections::BTreeMap;

use anopp_core::{Column, Dim, ErrorKind, Location, Table, UnitSystem, Value};
use atmosphere::{atmosphere, isa_levels, AtmosphereInput};
use trajectory::*;

const G: f64 = 9.80665;
const RHO: f64 = 1.225;
const C: f64 = 340.294;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn amb() -> UniformAmbient {
    UniformAmbient::sea_level(1.0)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// Constant aero coefficients (no ground effect, one flap).
fn const_aero(cl: f64, cd: f64) -> FliAeroTable {
    FliAeroTable::without_ground_effect(vec![-10.0, 20.0], vec![0.0], vec![cl, cl], vec![cd, cd])
        .unwrap()
}

/// Constant engine: ṁ_a*, ṁ_f*, t_e* over π 0 … 100, M 0 … 1.
fn const_engine(ma: f64, mf: f64, te: f64) -> FliEngineTable {
    FliEngineTable::new(
        vec![0.0, 100.0],
        vec![0.0, 1.0],
        vec![ma; 4],
        vec![mf; 4],
        vec![te; 4],
    )
    .unwrap()
}

fn tables(aero: FliAeroTable, engine: FliEngineTable, alpha_deg: f64) -> FliTables {
    FliTables {
        aero,
        gear_drag: None,
        engine,
        controls: FliControls::constant(alpha_deg, 0.0, 100.0).unwrap(),
    }
}

/// Thrust of eqs (4)/(5) for N engines, computed here.
fn thrust(p: &FliInputs, ma: f64, mf: f64, te: f64) -> f64 {
    p.n_engines as f64 * RHO * C * C * p.engine_area_m2 * (ma + mf) * te
}

// ------------------------------------------------------------ closed forms

#[test]
fn level_unaccelerated_flight_stays_level() {
    // L = W with C_L = 0.5; T = D with C_D = 0.03; α = 0, ε = 0, no fuel.
    let m = 50000.0;
    let (cl, cd) = (0.5, 0.03);
    let p0 = FliInputs {
        wing_area_m2: 100.0,
        n_engines: 2,
        initial_mass_kg: m,
        reference_mass_kg: m,
        initial_altitude_m: 500.0,
        initial_x_m: -3000.0,
        final_time_s: 60.0,
        final_x_m: 1e6,
        ..Default::default()
    };
    let v = (2.0 * m * G / (RHO * p0.wing_area_m2 * cl)).sqrt();
    let drag = 0.5 * RHO * v * v * p0.wing_area_m2 * cd;
    let te = drag / thrust(&p0, 1.0, 0.0, 1.0);
    let p = FliInputs {
        initial_speed_m_s: v,
        final_speed_m_s: v, // equal to V_1: not a limit
        ..p0
    };
    let r = flight_dynamics(
        &p,
        &tables(const_aero(cl, cd), const_engine(1.0, 0.0, te), 0.0),
        &amb(),
    )
    .unwrap();
    assert_eq!(r.end, FliEnd::Time);
    assert_eq!(r.path.points.len(), 121);
    for pt in &r.path.points {
        let t = pt.time_s;
        assert!(close(pt.speed_m_s, v, 1e-10), "V at {t}: {}", pt.speed_m_s);
        assert!((pt.altitude_m - 500.0).abs() < 1e-8);
        assert!((pt.z_m + 500.0).abs() < 1e-8);
        assert!(close(pt.x_m, -3000.0 + v * t, 1e-10));
        assert!(pt.flight_path_angle_rad.abs() < 1e-12);
        assert!(close(pt.mach, v / C, 1e-12));
    }
    for h in &r.history {
        assert_eq!(h.mass_kg, m);
        assert!(!h.on_ground);
    }
    // uniform air, constant V and controls: rows only at the start and end
    assert_eq!(r.path.source.len(), 2);
    assert_eq!(r.path.source[1].time_s, 60.0);
}

#[test]
fn ground_roll_constant_thrust_no_drag_accelerates_as_f_over_m() {
    for tau in [0.0, 0.02] {
        let m = 20000.0;
        let p0 = FliInputs {
            initial_mass_kg: m,
            reference_mass_kg: m,
            rolling_friction: tau,
            final_speed_m_s: 60.0,
            final_time_s: 200.0,
            dt_s: 1.0,
            ..Default::default()
        };
        let te = 1.0;
        let f = thrust(&p0, 0.2, 0.0, te);
        let a = f / m - tau * G; // C_L = 0: F_g = W
        let r = flight_dynamics(
            &p0,
            &tables(const_aero(0.0, 0.0), const_engine(0.2, 0.0, te), 0.0),
            &amb(),
        )
        .unwrap();
        assert_eq!(r.end, FliEnd::Speed);
        assert!(r.lift_off_time_s.is_none());
        for pt in &r.path.points {
            let t = pt.time_s;
            assert!(close(pt.speed_m_s, a * t, 1e-10), "tau {tau} t {t}");
            assert!(close(pt.x_m, 0.5 * a * t * t, 1e-10));
            assert_eq!(pt.altitude_m, 0.0);
        }
        let last = r.path.points.last().unwrap();
        assert!(
            close(last.time_s, 60.0 / a, 1e-9),
            "{} vs {}",
            last.time_s,
            60.0 / a
        );
        assert!(close(last.speed_m_s, 60.0, 1e-9));
        // ΔV = 30 m/s: a row at 30 m/s
        let s = &r.path.source;
        assert_eq!(s.len(), 3, "{s:?}");
        assert!(close(s[1].mach * C, 30.0, 1e-9));
        assert!(close(s[1].time_s, 30.0 / a, 1e-9));
        for h in &r.history {
            assert!(close(h.forces.ground_force_n, m * G, 1e-12));
        }
    }
}

#[test]
fn fuel_burn_follows_eq_14_and_rocket_speed() {
    // On the runway, no lift/drag/friction, constant T and fuel flow:
    // m = m_1 − ṁt, V = (T/ṁ) ln(m_1/m), x = (T/ṁ)[t − (m/ṁ) ln(m_1/m)].
    let m1 = 10000.0;
    let mf = 0.04; // ṁ ≈ 26 kg/s: a quarter of the mass in 100 s
    let p = FliInputs {
        initial_mass_kg: m1,
        n_engines: 2,
        rolling_friction: 0.0,
        final_speed_m_s: 1000.0,
        final_time_s: 100.0,
        final_x_m: 1e7,
        dt_s: 2.0,
        ..Default::default()
    };
    let mdot = 2.0 * RHO * C * p.engine_area_m2 * mf; // eq (8)
    let f = thrust(&p, 0.5, mf, 0.5);
    let r = flight_dynamics(
        &p,
        &tables(const_aero(0.0, 0.0), const_engine(0.5, mf, 0.5), 0.0),
        &amb(),
    )
    .unwrap();
    assert_eq!(r.end, FliEnd::Time);
    for (pt, h) in r.path.points.iter().zip(&r.history) {
        let t = pt.time_s;
        let m = m1 - mdot * t;
        assert!(close(h.mass_kg, m, 1e-12), "mass at {t}");
        assert!(close(h.forces.fuel_flow_kg_s, mdot, 1e-12));
        let l = (m1 / m).ln();
        assert!(close(pt.speed_m_s, f / mdot * l, 1e-8), "V at {t}");
        assert!(
            close(pt.x_m, f / mdot * (t - m / mdot * l), 1e-8),
            "x at {t}: {} vs {}",
            pt.x_m,
            f / mdot * (t - m / mdot * l)
        );
    }
    let lost = m1 - r.history.last().unwrap().mass_kg;
    assert!(close(lost, mdot * 100.0, 1e-10));
}

#[test]
fn trimmed_steady_climb_stays_steady() {
    // α = 3°, θ = 4°: L + T sin α = W cos θ, T cos α − D = W sin θ.
    let (m, v, alpha, gamma) = (60000.0, 90.0, 3.0 * DEG, 4.0 * DEG);
    let cd = 0.04;
    let p0 = FliInputs {
        wing_area_m2: 120.0,
        n_engines: 2,
        initial_mass_kg: m,
        reference_mass_kg: m,
        initial_altitude_m: 300.0,
        initial_speed_m_s: v,
        initial_flight_path_angle_deg: 4.0,
        final_speed_m_s: v,
        final_time_s: 50.0,
        final_x_m: 1e6,
        ..Default::default()
    };
    let q = 0.5 * RHO * v * v * p0.wing_area_m2;
    let w = m * G;
    let t_req = (q * cd + w * gamma.sin()) / alpha.cos();
    let cl = (w * gamma.cos() - t_req * alpha.sin()) / q;
    let te = t_req / thrust(&p0, 1.0, 0.0, 1.0);
    let r = flight_dynamics(
        &p0,
        &tables(const_aero(cl, cd), const_engine(1.0, 0.0, te), 3.0),
        &amb(),
    )
    .unwrap();
    for pt in &r.path.points {
        let t = pt.time_s;
        assert!(close(pt.speed_m_s, v, 1e-10));
        assert!((pt.flight_path_angle_rad - gamma).abs() < 1e-11);
        assert!(close(pt.altitude_m, 300.0 + v * gamma.sin() * t, 1e-10));
        assert!(close(pt.x_m, v * gamma.cos() * t, 1e-10));
        assert!((pt.body_theta_rad - (alpha + gamma)).abs() < 1e-11); // eq (24)
        assert!((pt.wind_theta_rad + alpha).abs() < 1e-15); // eq (25)
    }
}

#[test]
fn energy_balance_of_a_phugoid() {
    // Airborne, constant T, α; C_L too large for trim → phugoid. No fuel.
    // d(½mV² + mgh)/dt = (T cos(α+ε) − D) V, integrated here by Simpson.
    let m = 40000.0;
    let (cl, cd) = (0.6, 0.035);
    let p = FliInputs {
        wing_area_m2: 100.0,
        initial_mass_kg: m,
        reference_mass_kg: m,
        initial_altitude_m: 1000.0,
        initial_speed_m_s: 100.0,
        engine_inclination_deg: 2.0,
        final_speed_m_s: 100.0,
        final_time_s: 60.0,
        final_x_m: 1e6,
        dt_s: 0.05,
        tolerance: 1e-9,
        ..Default::default()
    };
    let te = 0.8;
    let f = thrust(&p, 1.0, 0.0, te);
    let r = flight_dynamics(
        &p,
        &tables(const_aero(cl, cd), const_engine(1.0, 0.0, te), 1.0),
        &amb(),
    )
    .unwrap();
    let pts = &r.path.points;
    assert_eq!(pts.len(), 1201);
    let h_range = pts
        .iter()
        .map(|p| p.altitude_m)
        .fold(f64::NEG_INFINITY, f64::max)
        - pts
            .iter()
            .map(|p| p.altitude_m)
            .fold(f64::INFINITY, f64::min);
    assert!(h_range > 50.0, "expected a phugoid, height range {h_range}");
    let power = |pt: &FlightPoint| {
        let d = 0.5 * RHO * pt.speed_m_s.powi(2) * p.wing_area_m2 * cd;
        (f * (3.0 * DEG).cos() - d) * pt.speed_m_s
    };
    let mut work = 0.0;
    for k in (0..pts.len() - 1).step_by(2) {
        work += 0.05 / 3.0 * (power(&pts[k]) + 4.0 * power(&pts[k + 1]) + power(&pts[k + 2]));
    }
    let e = |pt: &FlightPoint| 0.5 * m * pt.speed_m_s.powi(2) + m * G * pt.altitude_m;
    let de = e(&pts[pts.len() - 1]) - e(&pts[0]);
    let scale = pts.iter().map(|q| power(q).abs()).sum::<f64>() * 0.05;
    assert!(
        (de - work).abs() <= 1e-6 * scale,
        "ΔE {de}, work {work}, scale {scale}"
    );
}

#[test]
fn glide_conserves_energy_and_touches_down() {
    // No thrust, no drag: ½mV² + mgh is constant in the air (lift does no
    // work); the glide reaches the runway, touches down and rolls.
    let m = 30000.0;
    let p = FliInputs {
        initial_mass_kg: m,
        reference_mass_kg: m,
        initial_altitude_m: 20.0,
        initial_speed_m_s: 70.0,
        initial_flight_path_angle_deg: -3.0,
        final_speed_m_s: 70.0,
        final_time_s: 30.0,
        dt_s: 0.1,
        ..Default::default()
    };
    let q = 0.5 * RHO * 70.0f64.powi(2) * p.wing_area_m2;
    let cl = 0.5 * m * G * (3.0 * DEG).cos() / q;
    let r = flight_dynamics(
        &p,
        &tables(const_aero(cl, 0.0), const_engine(0.0, 0.0, 0.0), 0.0),
        &amb(),
    )
    .unwrap();
    let e = |pt: &FlightPoint| 0.5 * pt.speed_m_s.powi(2) + G * pt.altitude_m;
    let e0 = e(&r.path.points[0]);
    let mut touched = false;
    for (pt, h) in r.path.points.iter().zip(&r.history) {
        if h.on_ground {
            touched = true;
            assert_eq!(pt.altitude_m, 0.0);
            assert_eq!(pt.flight_path_angle_rad, 0.0);
        } else {
            assert!(!touched, "left the runway again at {}", pt.time_s);
            assert!(close(e(pt), e0, 1e-9), "energy at {}", pt.time_s);
        }
    }
    assert!(touched);
}

// ----------------------------------------------- a full takeoff, step control

/// Illustrative takeoff aircraft: lift curve with flaps and ground effect,
/// gear drag, engine falling off with Mach, fuel flow.
fn takeoff_tables() -> FliTables {
    let alpha: Vec<f64> = vec![-5.0, 0.0, 5.0, 10.0, 15.0];
    let flap = vec![0.0, 20.0];
    let hb = vec![0.0, 0.5, 1.0];
    let (mut cl, mut cd) = (vec![], vec![]);
    for &a in &alpha {
        for &fl in &flap {
            for &g in &hb {
                let ge: f64 = 1.0 + 0.15 * (1.0 - g);
                let c = (0.1 * a + 0.02 * fl) * ge;
                cl.push(c);
                cd.push(0.025 + 0.001 * fl + 0.045 * c * c / ge);
            }
        }
    }
    let power = vec![50.0, 100.0];
    let mach = vec![0.0, 0.5];
    FliTables {
        aero: FliAeroTable::new(alpha, flap, hb, cl, cd).unwrap(),
        gear_drag: Some(GearDragTable(
            Table1::new(vec![0.0, 2.0], vec![0.015, 0.02]).unwrap(),
        )),
        engine: FliEngineTable::new(
            power,
            mach,
            vec![1.0, 1.1, 2.0, 2.2],
            vec![0.002, 0.002, 0.004, 0.0045],
            vec![0.2, 0.16, 0.35, 0.3],
        )
        .unwrap(),
        controls: FliControls::new(
            vec![0.0, 18.0, 22.0, 30.0, 45.0, 55.0, 60.0],
            vec![0.0, 0.0, 9.0, 5.0, 4.0, 6.0, 6.0],
            vec![20.0, 20.0, 20.0, 20.0, 20.0, 0.0, 0.0],
            vec![100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 85.0],
        )
        .unwrap(),
    }
}

fn takeoff_inputs() -> FliInputs {
    FliInputs {
        wing_area_m2: 120.0,
        engine_area_m2: 1.5,
        span_m: 34.0,
        reference_mass_kg: 60000.0,
        initial_mass_kg: 60000.0,
        n_engines: 2,
        rolling_friction: 0.02,
        final_time_s: 80.0,
        final_speed_m_s: 200.0,
        final_x_m: 1e5,
        final_altitude_m: 3000.0,
        gear_retraction_time_s: Some(30.0),
        delta_v_m_s: 10.0,
        dt_s: 0.5,
        ..Default::default()
    }
}

#[test]
fn takeoff_error_control_matches_fine_fixed_step() {
    let tab = takeoff_tables();
    let a = flight_dynamics(&takeoff_inputs(), &tab, &amb()).unwrap();
    let fine = FliInputs {
        tolerance: 1e-12,
        min_step_s: 2e-3,
        max_step_s: 2e-3,
        ..takeoff_inputs()
    };
    let b = flight_dynamics(&fine, &tab, &amb()).unwrap();
    let lo = a.lift_off_time_s.expect("lifts off");
    assert!(lo > 18.0 && lo < 25.0, "lift-off at {lo}");
    assert!((lo - b.lift_off_time_s.unwrap()).abs() < 1e-3);
    assert_eq!(a.path.points.len(), b.path.points.len());
    let mut worst: f64 = 0.0;
    for (pa, pb) in a.path.points.iter().zip(&b.path.points) {
        assert_eq!(pa.time_s, pb.time_s);
        worst = worst
            .max((pa.x_m - pb.x_m).abs() / (1.0 + pb.x_m.abs()))
            .max((pa.altitude_m - pb.altitude_m).abs() / (1.0 + pb.altitude_m))
            .max((pa.speed_m_s - pb.speed_m_s).abs() / pb.speed_m_s.max(1.0));
    }
    assert!(worst < 1e-5, "worst relative difference {worst}");
    let last = a.path.points.last().unwrap();
    assert!(last.altitude_m > 100.0, "climbs: {}", last.altitude_m);

    // source-time set: control times, gear retraction, ΔV steps
    let s = &a.path.source;
    for tc in [18.0, 22.0, 30.0, 45.0, 55.0, 60.0] {
        assert!(
            s.iter().any(|r| (r.time_s - tc).abs() < 1e-9),
            "no row at {tc}"
        );
    }
    let g30 = s.iter().find(|r| (r.time_s - 30.0).abs() < 1e-9).unwrap();
    assert_eq!(g30.gear_down, 0.0);
    assert!(s.iter().any(|r| r.time_s < 30.0 && r.gear_down == 1.0));
    for w in s.windows(2) {
        let dv = (w[1].mach - w[0].mach).abs() * C;
        assert!(
            dv <= 10.0 + 1e-6,
            "ΔV {dv} between rows at {} and {}",
            w[0].time_s,
            w[1].time_s
        );
    }
    // the flap schedule of the rows is that of the control table
    let r50 = s.iter().find(|r| (r.time_s - 55.0).abs() < 1e-9).unwrap();
    assert_eq!(r50.flap_deg, 0.0);
    let r60 = s.iter().find(|r| (r.time_s - 60.0).abs() < 1e-9).unwrap();
    assert_eq!(r60.power_setting, 85.0);
}

#[test]
fn takeoff_converges_as_tolerance_tightens() {
    let tab = takeoff_tables();
    let run = |tol: f64| {
        let p = FliInputs {
            tolerance: tol,
            min_step_s: 1e-6,
            ..takeoff_inputs()
        };
        let r = flight_dynamics(&p, &tab, &amb()).unwrap();
        *r.path.points.last().unwrap()
    };
    let reference = run(1e-11);
    let e4 = (run(1e-4).x_m - reference.x_m).abs();
    let e8 = (run(1e-8).x_m - reference.x_m).abs();
    assert!(e8 < 1e-5 * reference.x_m, "{e8} of {}", reference.x_m);
    assert!(e8 <= e4, "{e8} vs {e4}");
}

// ------------------------------------------------------------------ errors

#[test]
fn speed_to_zero_in_the_air_is_a_run_error() {
    // a near-vertical zoom without thrust or lift: the speed runs out
    let p = FliInputs {
        initial_altitude_m: 500.0,
        initial_speed_m_s: 30.0,
        initial_flight_path_angle_deg: 89.0,
        final_speed_m_s: 30.0,
        final_time_s: 200.0,
        ..Default::default()
    };
    let e = match flight_dynamics(
        &p,
        &tables(const_aero(0.0, 0.05), const_engine(1.0, 0.0, 0.0), 0.0),
        &amb(),
    ) {
        Ok(r) => panic!("flew to {:?}", r.path.points.last()),
        Err(e) => e,
    };
    assert!(matches!(e, TrajectoryError::Infeasible(_)), "{e}");
    assert!(e.to_string().contains("cannot be flown"), "{e}");
}

#[test]
fn invalid_inputs_name_the_field() {
    let tab = tables(const_aero(0.5, 0.03), const_engine(1.0, 0.0, 1.0), 0.0);
    let bad = [
        (
            FliInputs {
                final_time_s: -1.0,
                ..Default::default()
            },
            "final_time_s",
        ),
        (
            FliInputs {
                span_m: 0.0,
                ..Default::default()
            },
            "span_m",
        ),
        (
            FliInputs {
                initial_mass_kg: f64::NAN,
                ..Default::default()
            },
            "initial_mass_kg",
        ),
        (
            FliInputs {
                initial_altitude_m: 100.0,
                ..Default::default()
            },
            "initial_speed_m_s",
        ),
        (
            FliInputs {
                max_step_s: 1e-6,
                min_step_s: 1e-3,
                ..Default::default()
            },
            "max_step_s",
        ),
    ];
    for (p, name) in bad {
        match flight_dynamics(&p, &tab, &amb()) {
            Err(TrajectoryError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    // control α outside the aero table
    let mut t2 = tab.clone();
    t2.controls = FliControls::constant(25.0, 0.0, 100.0).unwrap();
    match flight_dynamics(&FliInputs::default(), &t2, &amb()) {
        Err(TrajectoryError::InvalidTable { name, reason }) => {
            assert_eq!(name, "controls");
            assert!(reason.contains("alpha_deg"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert!(FliEngineTable::new(vec![0.0], vec![0.0], vec![1.0], vec![-1.0], vec![1.0]).is_err());
    assert!(FliControls::new(vec![1.0, 1.0], vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]).is_err());
}

#[test]
fn aircraft_at_rest_stays_at_rest_without_enough_thrust() {
    // thrust below rolling friction: V stays 0, no NaN
    let p = FliInputs {
        rolling_friction: 0.5,
        final_time_s: 10.0,
        ..Default::default()
    };
    let r = flight_dynamics(
        &p,
        &tables(const_aero(0.0, 0.0), const_engine(0.01, 0.0, 0.1), 0.0),
        &amb(),
    )
    .unwrap();
    for pt in &r.path.points {
        assert_eq!(pt.speed_m_s, 0.0);
        assert_eq!(pt.x_m, 0.0);
    }
}

// ------------------------------------------------------------- deck module

fn loc(line: usize) -> Location {
    Location {
        file: "deck.toml".into(),
        line,
        column: 1,
    }
}

fn deck_store(alpha_ctl: f64) -> BTreeMap<String, Table> {
    let mut s = BTreeMap::new();
    s.insert(
        "atmosphere".to_string(),
        atmosphere(&AtmosphereInput {
            ground_altitude_m: 0.0,
            ground_pressure_pa: 101325.0,
            delta_h_m: 50.0,
            levels: isa_levels(0.0, 0.0, 6000.0, 70.0),
        })
        .unwrap()
        .to_table(),
    );
    s.insert(
        "controls".to_string(),
        Table::new("controls.csv")
            .with(Column::real("time", Dim::Time, vec![0.0, 20.0, 24.0]))
            .with(Column::real("alpha", Dim::Angle, vec![0.0, 0.0, alpha_ctl]))
            .with(Column::real("flap", Dim::Angle, vec![10.0, 10.0, 10.0]))
            .with(Column::real("power_setting", Dim::None, vec![100.0; 3])),
    );
    // long form, shuffled rows; no ground effect column
    let (mut a, mut f, mut cl, mut cd) = (vec![], vec![], vec![], vec![]);
    for &al in &[10.0, -5.0, 0.0, 5.0] {
        for &fl in &[0.0, 10.0] {
            a.push(al);
            f.push(fl);
            let c = 0.3 + 0.1 * al + 0.02 * fl;
            cl.push(c);
            cd.push(0.03 + 0.05 * c * c);
        }
    }
    s.insert(
        "lift_drag".to_string(),
        Table::new("lift_drag.csv")
            .with(Column::real("alpha", Dim::Angle, a))
            .with(Column::real("flap", Dim::Angle, f))
            .with(Column::real("cl", Dim::None, cl))
            .with(Column::real("cd", Dim::None, cd)),
    );
    s.insert(
        "engine_performance".to_string(),
        Table::new("engine.csv")
            .with(Column::real(
                "power_setting",
                Dim::None,
                vec![0.0, 0.0, 100.0, 100.0],
            ))
            .with(Column::real("mach", Dim::None, vec![0.0, 1.0, 0.0, 1.0]))
            .with(Column::real(
                "air_flow",
                Dim::None,
                vec![0.0, 0.0, 2.0, 2.0],
            ))
            .with(Column::real(
                "fuel_flow",
                Dim::None,
                vec![0.0, 0.0, 0.004, 0.004],
            ))
            .with(Column::real(
                "specific_thrust",
                Dim::None,
                vec![0.0, 0.0, 0.9, 0.7],
            )),
    );
    s
}

fn run_deck(
    given: &[(&str, Value)],
    store: &BTreeMap<String, Table>,
) -> anopp_core::Result<(Table, Table)> {
    let module = &Fli;
    let given: Vec<(String, Value, Location)> = given
        .iter()
        .enumerate()
        .map(|(i, (k, v))| (k.to_string(), v.clone(), loc(i + 2)))
        .collect();
    let run = anopp_core::module::run_standalone(module, &given, store, UnitSystem::Si)?;
    let mut out = run.outputs.into_iter();
    let (n1, fp) = out.next().unwrap();
    let (n2, sv) = out.next().unwrap();
    assert_eq!(
        (n1.as_str(), n2.as_str()),
        ("flight_path", "source_variables")
    );
    fp.validate().unwrap();
    sv.validate().unwrap();
    Ok((fp, sv))
}

fn deck_err(r: anopp_core::Result<(Table, Table)>) -> anopp_core::Error {
    match r {
        Ok((fp, _)) => panic!("expected an error, the run wrote {} points", fp.rows()),
        Err(e) => e,
    }
}

fn deck_params() -> Vec<(&'static str, Value)> {
    vec![
        ("wing_area", Value::Real(120.0)),
        ("engine_area", Value::Real(1.5)),
        ("span", Value::Real(34.0)),
        ("n_engines", Value::Int(2)),
        ("initial_mass", Value::Real(60000.0)),
        ("reference_mass", Value::Real(60000.0)),
        ("rolling_friction", Value::Real(0.02)),
        ("gear_retraction_time", Value::Real(30.0)),
        ("final_time", Value::Real(50.0)),
        ("final_speed", Value::Real(300.0)),
    ]
}

#[test]
fn deck_module_writes_the_two_tables() {
    let store = deck_store(9.0);
    let (fp, sv) = run_deck(&deck_params(), &store).unwrap();
    let cols = [
        "time_s",
        "x_m",
        "y_m",
        "z_m",
        "altitude_m",
        "body_psi_deg",
        "body_theta_deg",
        "body_phi_deg",
        "wind_psi_deg",
        "wind_theta_deg",
        "wind_phi_deg",
        "speed_m_s",
        "flight_path_angle_deg",
        "mach",
    ];
    for c in cols {
        assert!(fp.has(c), "{c}");
    }
    for c in [
        "time_s",
        "mach",
        "power_setting",
        "flap_deg",
        "gear_down",
        "density_kg_m3",
        "sound_speed_m_s",
        "viscosity_kg_m_s",
        "humidity_pct_mole",
    ] {
        assert!(sv.has(c), "{c}");
    }
    let t = fp.real("time_s").unwrap();
    assert_eq!(t.len(), 101);
    let h = fp.real("altitude_m").unwrap();
    let z = fp.real("z_m").unwrap();
    assert!(h.iter().zip(z).all(|(a, b)| *a == -*b));
    assert!(*h.last().unwrap() > 10.0, "climbs after rotation");
    // the ground roll (α = 0) rows: pitch = 0
    let th = fp.real("body_theta_deg").unwrap();
    assert_eq!(th[10], 0.0);
    let st = sv.real("time_s").unwrap();
    assert!(st.contains(&20.0) && st.contains(&24.0) && st.contains(&30.0));
    let ms = sv.real("mach").unwrap();
    let cs = sv.real("sound_speed_m_s").unwrap();
    for i in 1..ms.len() {
        assert!((ms[i] * cs[i] - ms[i - 1] * cs[i - 1]).abs() <= 30.0 + 1e-6);
    }
}

#[test]
fn deck_module_errors() {
    let store = deck_store(9.0);
    // range of a Table I parameter
    let mut g = deck_params();
    g.retain(|(k, _)| *k != "span");
    g.push(("span", Value::Real(-1.0)));
    let e = deck_err(run_deck(&g, &store));
    assert_eq!(e.kind, ErrorKind::Input);
    assert!(e.to_string().contains("span"), "{e}");
    // validation names the key
    let mut g = deck_params();
    g.retain(|(k, _)| *k != "final_time");
    g.push(("final_time", Value::Real(-5.0)));
    let e = deck_err(run_deck(&g, &store));
    assert_eq!(e.kind, ErrorKind::Input);
    assert!(e.to_string().contains("`final_time`"), "{e}");
    // control α outside the aero table
    let e = deck_err(run_deck(&deck_params(), &deck_store(25.0)));
    assert_eq!(e.kind, ErrorKind::Input);
    assert!(e.to_string().contains("controls"), "{e}");
    // an incomplete aero grid
    let mut s2 = deck_store(9.0);
    let ld = s2.get_mut("lift_drag").unwrap();
    for c in &mut ld.columns {
        if let anopp_core::table::ColumnData::Real(v) = &mut c.data {
            v.make_mut().pop();
        }
    }
    let e = deck_err(run_deck(&deck_params(), &s2));
    assert_eq!(e.kind, ErrorKind::Input);
    assert!(e.to_string().contains("incomplete"), "{e}");
    // controls that cannot be flown: a run error
    let mut s3 = deck_store(9.0);
    s3.insert(
        "engine_performance".to_string(),
        Table::new("engine.csv")
            .with(Column::real("power_setting", Dim::None, vec![0.0, 100.0]))
            .with(Column::real("mach", Dim::None, vec![0.0, 0.0]))
            .with(Column::real("air_flow", Dim::None, vec![1.0, 1.0]))
            .with(Column::real("fuel_flow", Dim::None, vec![0.0, 0.0]))
            .with(Column::real("specific_thrust", Dim::None, vec![0.0, 0.0])),
    );
    s3.insert(
        "controls".to_string(),
        Table::new("controls.csv")
            .with(Column::real("time", Dim::Time, vec![0.0]))
            .with(Column::real("alpha", Dim::Angle, vec![-5.0]))
            .with(Column::real("flap", Dim::Angle, vec![10.0]))
            .with(Column::real("power_setting", Dim::None, vec![100.0])),
    );
    let mut g = deck_params();
    g.push(("initial_altitude", Value::Real(500.0)));
    g.push(("initial_speed", Value::Real(30.0)));
    g.push(("initial_flight_path_angle", Value::Real(89.0)));
    let e = match run_deck(&g, &s3) {
        Ok((fp, _)) => panic!("flew {} points", fp.rows()),
        Err(e) => e,
    };
    assert_eq!(e.kind, ErrorKind::Run, "{e}");
}
