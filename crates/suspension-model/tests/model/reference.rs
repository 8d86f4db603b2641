//! The model against an independent exact simulation of the paper's equations
//! (continuous-time state space, first-order hold, trapezoidal integrals):
//! the repository's `tests/data/iso_c_left_bump.*`, copied from the project's
//! shared reference (the tool's command-line tests and benches read them too).

use std::path::Path;

use serde_json::Value;
use suspension_model::road::{file, WheelInputs};
use suspension_model::{Simulator, Suspension, Vehicle};

#[test]
fn metrics_agree_with_the_independent_simulation() {
    // The crate's folder as cargo gives it when the test runs (a binary
    // reused from a build cache may have been compiled in another clone).
    let crate_dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf());
    let dir = crate_dir.join("../../tests/data");
    let profile = file::read(&dir.join("iso_c_left_bump.csv")).unwrap();
    let vehicle = Vehicle::default();
    let inputs = WheelInputs::new(
        "iso_c_left_bump",
        &profile,
        vehicle.speed,
        vehicle.wheelbase(),
        0.001,
        15_000,
        &dir,
    )
    .unwrap();
    let expected: Vec<Value> = serde_json::from_str(
        &std::fs::read_to_string(dir.join("iso_c_left_bump.expected.json")).unwrap(),
    )
    .unwrap();
    let designs: Vec<Suspension> = expected
        .iter()
        .map(|e| {
            let g = |k: &str| e[k].as_f64().unwrap();
            Suspension::front_rear(
                g("front_stiffness"),
                g("rear_stiffness"),
                g("front_damping"),
                g("rear_damping"),
            )
        })
        .collect();
    let sim = Simulator::new(vehicle, 0.001, &inputs.u, false);
    let got = sim.evaluate(&designs);
    let mut worst: f64 = 0.0;
    for (e, m) in expected.iter().zip(&got) {
        for (key, value) in [
            ("J1", m.j1),
            ("J2", m.j2),
            ("J3", m.j3),
            ("max_suspension_travel", m.max_suspension_travel),
            ("max_roll", m.max_roll),
            ("max_pitch", m.max_pitch),
        ] {
            let want = e[key].as_f64().unwrap();
            let rel = (value / want - 1.0).abs();
            worst = worst.max(rel);
            assert!(
                rel < 5e-4,
                "{} {key}: {value} vs reference {want} ({:.3} %)",
                e["design"],
                100.0 * rel
            );
        }
    }
    eprintln!(
        "largest relative difference from the reference: {:.2e} %",
        100.0 * worst
    );
}
