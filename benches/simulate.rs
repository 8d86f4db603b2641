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

/// Front/rear designs like the paper's: left–right symmetric, so they take the
/// decoupled path.
fn symmetric(n: usize) -> Vec<Suspension> {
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

/// Per-wheel designs with every wheel different: the dense 14-state path.
fn asymmetric(n: usize) -> Vec<Suspension> {
    symmetric(n)
        .into_iter()
        .map(|mut s| {
            s.stiffness[1] *= 1.1;
            s.damping[3] *= 0.9;
            s
        })
        .collect()
}

/// Front/rear designs spread over the paper's bounds (a low-discrepancy
/// sequence), as a generation's population is.
fn spread(n: usize) -> Vec<Suspension> {
    (0..n)
        .map(|i| {
            let f = (i as f64 * 0.618_033_988_75).fract();
            let g = (i as f64 * 0.754_877_666_25).fract();
            Suspension::front_rear(
                20_000.0 + 40_000.0 * f,
                20_000.0 + 40_000.0 * g,
                1_000.0 + 4_000.0 * g,
                1_000.0 + 4_000.0 * f,
            )
        })
        .collect()
}

/// A full batch of paper-style designs, one per SIMD lane (divan's item rate
/// is designs per second; divide the time by 8 for one design).
#[divan::bench]
fn symmetric_batch(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, false);
    let d = symmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// The same batch with anti-roll bars front and rear: a bar is a term of the
/// stiffness matrix, so it is inside the discretised system and the time
/// loop does the same work (it stays on the split path).
#[divan::bench]
fn symmetric_batch_with_bars(bencher: Bencher) {
    let u = inputs();
    let v = Vehicle {
        anti_roll_bar: suspension_lab::model::vehicle::AntiRollBar {
            front: 25_000.0,
            rear: 12_000.0,
        },
        ..Vehicle::default()
    };
    let sim = Simulator::new(v, 0.001, &u, false);
    let d = symmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// The same batch with the extended metrics measured (the tyres, the travel
/// from the design position, and two seats): their pass over the dense
/// system runs beside the split kernel.
#[divan::bench]
fn extended_batch(bencher: Bencher) {
    use suspension_lab::model::seats::{SeatSpec, Seats};
    let u = inputs();
    let seat = SeatSpec::point;
    let v = Vehicle {
        seats: Seats::from_specs(&[seat("driver", 0.4, 0.35), seat("rear", -0.7, -0.35)]).unwrap(),
        ..Vehicle::default()
    };
    let sim = Simulator::new(v, 0.001, &u, false).with_extended(v);
    let d = symmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// The same batch on a car whose driver sits on a cushion (a seat with its
/// own mass, 70 kg at 4 Hz) beside a point seat, every metric measured: the
/// seated path, 16 states stepped one design at a time.
#[divan::bench]
fn seated_batch(bencher: Bencher) {
    use suspension_lab::model::seats::{SeatSpec, Seats};
    let u = inputs();
    let seats = [
        SeatSpec::cushioned("driver", 0.4, 0.35, 70.0, 44_000.0, 700.0),
        SeatSpec::point("rear", -0.7, -0.35),
    ];
    let v = Vehicle {
        seats: Seats::from_specs(&seats).unwrap(),
        ..Vehicle::default()
    };
    let sim = Simulator::new(v, 0.001, &u, true).with_extended(v);
    let d = symmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// The same batch with every nonlinear element: a rebound ratio of 3, bump
/// stops 30 mm from the design position and one-sided tyres, on the paper's
/// car and road (the nonlinear kernel, one design per lane).
#[divan::bench]
fn nonlinear_batch(bencher: Bencher) {
    use suspension_lab::model::vehicle::{BumpStops, Contact, Dampers, Tyres};
    let u = inputs();
    let v = Vehicle {
        dampers: Dampers {
            rebound_ratio: 3.0,
            ..Dampers::default()
        },
        bump_stops: Some(BumpStops {
            clearance: 0.03,
            stiffness: 250_000.0,
        }),
        tyres: Tyres {
            contact: Contact::OneSided,
        },
        ..Vehicle::default()
    };
    let sim = Simulator::new(v, 0.001, &u, false);
    let d = symmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// A full batch of asymmetric (per-wheel) designs: the general 14-state path.
#[divan::bench]
fn asymmetric_batch(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, false);
    let d = asymmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// One design alone (the other lanes idle): the latency of a single evaluation.
#[divan::bench]
fn single_design(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, false);
    let d = symmetric(1);
    bencher.bench(|| sim.evaluate(divan::black_box(&d)));
}

/// A symmetric batch with the ISO 2631 Wk filter advanced in the loop as well.
#[divan::bench]
fn symmetric_batch_with_wk(bencher: Bencher) {
    let u = inputs();
    let sim = Simulator::new(Vehicle::default(), 0.001, &u, true);
    let d = symmetric(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

/// Building the discrete system of one design (the dense 14-state hold).
#[divan::bench]
fn discretise_one_design() -> suspension_lab::model::discrete::Discrete {
    suspension_lab::model::discrete::Discrete::new(
        &Vehicle::default(),
        &Suspension::baseline(),
        0.001,
    )
}

/// One NSGA-II generation's evaluations on the paper's road: 150 front/rear
/// designs spread over the bounds, on this thread.
#[divan::bench]
fn population_of_150_on_paper_road(bencher: Bencher) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let exp = suspension_lab::spec::Experiment::load(&dir.join("paper.yaml"), &[]).unwrap();
    let v = &exp.variants[0];
    let inputs = suspension_lab::runner::RoadCache::default()
        .inputs(&exp, v)
        .unwrap();
    let car = v.car().unwrap();
    let sim = Simulator::new(car.vehicle, car.simulation.dt, &inputs[0].u, false);
    let d = spread(150);
    bencher
        .counter(divan::counter::ItemsCount::new(150usize))
        .bench(|| sim.evaluate(divan::black_box(&d)));
}

fn class_d() -> suspension_lab::model::stationary::StationaryRoad {
    suspension_lab::model::stationary::StationaryRoad {
        gd0: 1024e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    }
}

/// Expected values of one front/rear design on a stationary ISO class D road,
/// the quadrature prepared once as the optimiser prepares it: the 4 + 3 DOF
/// split (the 15 s simulation it replaces is `single_design`, or
/// `symmetric_batch` / 8 per design in a batch).
#[divan::bench]
fn stationary_one_design(bencher: Bencher) {
    use suspension_lab::model::stationary::{expected_with, Quadrature};
    let v = Vehicle::default();
    let q = Quadrature::new(&v, &class_d());
    let d = Suspension::paper_optimized();
    bencher.bench(|| expected_with(&q, &v, divan::black_box(&d)));
}

/// The same design through the general 7-DOF path (what a per-wheel design takes).
#[divan::bench]
fn stationary_one_design_dense(bencher: Bencher) {
    use suspension_lab::model::stationary::{expected_dense, Quadrature};
    let v = Vehicle::default();
    let q = Quadrature::new(&v, &class_d());
    let d = Suspension::paper_optimized();
    bencher.bench(|| expected_dense(&q, &v, divan::black_box(&d)));
}

/// Preparing the quadrature for a road and speed (once per road set).
#[divan::bench]
fn stationary_quadrature() -> suspension_lab::model::stationary::Quadrature {
    suspension_lab::model::stationary::Quadrature::new(&Vehicle::default(), &class_d())
}

/// Building the split system of one front/rear design (two fixed-size holds).
#[divan::bench]
fn discretise_one_split_design() -> suspension_lab::model::discrete::Split {
    suspension_lab::model::discrete::Split::new(&Vehicle::default(), &Suspension::baseline(), 0.001)
}

/// What `evaluate` pays per design with every output (the Wk filter
/// included): 2 000 front/rear designs on the paper's road, the simulator
/// built inside the timing, on one thread. Issue 19's target: within 1.3× of
/// `symmetric_batch`'s per-design time.
#[divan::bench(sample_count = 20)]
fn evaluate_2000_designs_every_output(bencher: Bencher) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let exp = suspension_lab::spec::Experiment::load(&dir.join("paper.yaml"), &[]).unwrap();
    let v = &exp.variants[0];
    let road = suspension_lab::runner::RoadCache::default()
        .excitations(&exp, v)
        .unwrap()
        .remove(0);
    let d = spread(2000);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    bencher
        .counter(divan::counter::ItemsCount::new(2000usize))
        .bench(|| {
            pool.install(|| {
                road.metrics(
                    &v.car().unwrap().vehicle,
                    v.car().unwrap().simulation.dt,
                    divan::black_box(&d),
                    true,
                    None,
                )
            })
        });
}

/// One batch of eight front/rear designs in every scenario of
/// `experiments/robust.yaml`'s duty cycle (4 realisations × 2 loads × 3
/// speeds of the paper's road), on this thread: divan's item rate is design ×
/// scenario evaluations per second, the figure to set beside
/// `symmetric_batch`'s designs per second.
#[divan::bench(sample_count = 20)]
fn duty_cycle_batch_of_8_in_24_scenarios(bencher: Bencher) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let exp = suspension_lab::spec::Experiment::load(&dir.join("robust.yaml"), &[]).unwrap();
    let v = exp
        .variants
        .iter()
        .find(|v| v.name == "duty_cycle")
        .expect("robust.yaml has a duty cycle");
    let road = &v.car().unwrap().roads[0];
    let cache = suspension_lab::runner::RoadCache::default();
    let (cases, _) = cache
        .cases(
            &exp,
            v.as_car().unwrap(),
            road,
            &suspension_lab::runner::RoadCache::training(v.car().unwrap(), road, 1),
        )
        .unwrap();
    let sims: Vec<Simulator> = cases
        .iter()
        .map(|c| {
            let u = &c.excitation.sampled().expect("a sampled road").u;
            Simulator::new(c.vehicle, v.car().unwrap().simulation.dt, u, false)
        })
        .collect();
    let d = spread(LANES);
    bencher
        .counter(divan::counter::ItemsCount::new(LANES * sims.len()))
        .bench(|| {
            sims.iter()
                .map(|s| s.evaluate(divan::black_box(&d)).len())
                .sum::<usize>()
        });
}
