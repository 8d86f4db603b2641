//! One evaluation of the paper's 15 s at 1 ms on one core, wheel inputs
//! precomputed: the cost every optimiser step pays per design.

use std::path::Path;

use divan::Bencher;
use suspension_lab::model::{Simulator, Suspension, Vehicle, LANES};
use suspension_lab::road::{file, WheelInputs};

fn main() {
    divan::main();
}

fn inputs() -> Vec<[f64; 4]> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let profile = file::read(&dir.join("iso_c_left_bump.csv")).unwrap();
    let v = Vehicle::default();
    WheelInputs::new("r", &profile, v.speed, v.wheelbase(), 0.001, 15_000, &dir)
        .unwrap()
        .u
}

fn designs(n: usize) -> Vec<Suspension> {
    (0..n)
        .map(|i| {
            let f = i as f64 / n as f64;
            Suspension::front_rear(
                20_000.0 + 40_000.0 * f,
                60_000.0 - 40_000.0 * f,
                1_000.0 + 4_000.0 * f,
                3_000.0,
            )
        })
        .collect()
}

/// A full batch of designs, one per SIMD lane: divide by the lane count for the
/// cost of one design (`counter` reports designs per second).
#[divan::bench]
fn batch_of_lanes(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, false);
    let d = designs(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// One design alone (the other lanes idle): the latency of a single evaluation.
#[divan::bench]
fn single_design(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, false);
    let d = designs(1);
    bencher.bench(|| sim.evaluate(divan::black_box(&d)));
}

/// A batch with the ISO 2631 Wk filter advanced in the loop as well.
#[divan::bench]
fn batch_with_wk_filter(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, true);
    let d = designs(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// Building the discrete system of one design (matrix exponential of 22×22).
#[divan::bench]
fn discretise_one_design() -> suspension_lab::model::discrete::Discrete {
    suspension_lab::model::discrete::Discrete::new(
        &Vehicle::default(),
        &Suspension::baseline(),
        0.001,
    )
}
