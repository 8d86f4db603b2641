//! The full-car model against independent derivations: rigid-body statics,
//! symmetry, the Lyapunov covariance of the same linear system under a shaped
//! random road, convergence in the time step, and a fine-step Runge–Kutta
//! integration of the paper's equations written out term by term; and, in
//! [`reference`], against an independent exact simulation of the paper's
//! equations; in [`physics`], what the chassis engineer's additions (the
//! design position, tyres, bars, seats, motion ratios) do. They need nothing above the model: `cargo test -p
//! suspension-model` builds neither polars nor plotters.

mod nonlinear;
mod physics;
mod reference;
mod seated;

use std::path::Path;

use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_distr_free::standard_normal;
use suspension_model::road::iso8608::{IsoSegment, Tracks};
use suspension_model::road::{
    Event, EventKind, Profile, RoadSpec, Segment, Shape, Track, WheelInputs,
};
use suspension_model::{Simulator, Suspension, Vehicle};

/// A standard normal variate by Box–Muller from the project's own generator.
mod rand_distr_free {
    use rand::RngExt;
    pub fn standard_normal(rng: &mut rand_pcg::Pcg64) -> f64 {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// The wheel inputs of a road for a vehicle on a time grid.
fn inputs_for(spec: &RoadSpec, vehicle: &Vehicle, dt: f64, duration: f64) -> Vec<[f64; 4]> {
    let profile = spec
        .profile(Path::new("."), Path::new("test.yaml"), 0)
        .unwrap();
    let steps = (duration / dt).round() as usize;
    WheelInputs::new(
        &spec.name,
        &profile,
        vehicle.speed,
        vehicle.wheelbase(),
        dt,
        steps,
        Path::new("test.yaml"),
    )
    .unwrap()
    .u
}

/// A road of these segments and events, sampled every 0.01 m.
fn road(segments: Vec<Segment>, events: Vec<Event>) -> RoadSpec {
    RoadSpec {
        name: "test".into(),
        file: None,
        segments,
        events,
        stationary: None,
        step: 0.01,
    }
}

fn paper_road(tracks: Tracks, bump_track: Track) -> RoadSpec {
    road(
        vec![
            Segment::Iso8608(IsoSegment {
                class: 'C',
                length: 180.0,
                seed: 3,
                tracks,
                taper: 5.0,
                terms: 1000,
                band: [0.011, 2.83],
                realisation: 0,
            }),
            Segment::Flat { length: 10.0 },
            Segment::Bump {
                kind: EventKind::Bump,
                shape: Shape::Cosine,
                height: 0.05,
                length: 1.0,
                track: bump_track,
            },
            Segment::Flat { length: 60.0 },
        ],
        vec![],
    )
}

#[test]
fn a_constant_height_settles_everything_there() {
    // A step of h on both tracks: in the end the wheels and the body sit at h, level.
    let v = Vehicle::default();
    let h = 0.07;
    let p = Profile {
        x: vec![0.0, 1000.0],
        left: vec![h, h],
        right: vec![h, h],
    };
    let u = WheelInputs::new(
        "step",
        &p,
        v.speed,
        v.wheelbase(),
        0.001,
        40_000,
        Path::new("t"),
    )
    .unwrap()
    .u;
    let sim = Simulator::new(v, 0.001, &u, false);
    for design in [
        Suspension::baseline(),
        Suspension::front_rear(22_000.0, 58_000.0, 1_100.0, 4_900.0),
    ] {
        let (_, t) = sim.trace(&design);
        let last = t.time.len() - 1;
        assert!((t.heave[last] - h).abs() < 1e-9, "heave {}", t.heave[last]);
        assert!(t.roll[last].abs() < 1e-9 && t.pitch[last].abs() < 1e-9);
        for w in 0..4 {
            assert!(
                t.tire_deflection[w][last].abs() < 1e-9
                    && t.suspension_deflection[w][last].abs() < 1e-9
            );
        }
    }
}

#[test]
fn a_one_sided_step_settles_in_pure_roll_with_no_deflection() {
    // Lifting the left track by h: the rigid body can follow with x_c = h·d/(c+d),
    // θx = −h/(c+d), θy = 0 and every spring at its free length, so that is where
    // it must settle (the paper's sign: positive θx lowers the left side).
    let v = Vehicle {
        c: 0.8,
        d: 1.2,
        ..Vehicle::default()
    };
    let h = 0.04;
    let p = Profile {
        x: vec![0.0, 1000.0],
        left: vec![h, h],
        right: vec![0.0, 0.0],
    };
    let u = WheelInputs::new(
        "step",
        &p,
        v.speed,
        v.wheelbase(),
        0.001,
        40_000,
        Path::new("t"),
    )
    .unwrap()
    .u;
    let sim = Simulator::new(v, 0.001, &u, false);
    let (_, t) = sim.trace(&Suspension::paper_optimized());
    let last = t.time.len() - 1;
    assert!(
        (t.heave[last] - h * v.d / (v.c + v.d)).abs() < 1e-9,
        "heave {}",
        t.heave[last]
    );
    assert!(
        (t.roll[last] + h / (v.c + v.d)).abs() < 1e-9,
        "roll {}",
        t.roll[last]
    );
    assert!(t.pitch[last].abs() < 1e-9);
    for w in 0..4 {
        assert!(
            t.suspension_deflection[w][last].abs() < 1e-9,
            "wheel {w}: {}",
            t.suspension_deflection[w][last]
        );
    }
}

#[test]
fn identical_tracks_give_no_roll_and_a_left_bump_rolls_left_up() {
    // On the dense 14-state path, where roll is a state coupled to every wheel
    // (the split path has no roll input for identical tracks, so it could not
    // fail): a left-right symmetric car on identical tracks must not roll.
    let v = Vehicle::default();
    let u = inputs_for(&paper_road(Tracks::Identical, Track::Both), &v, 0.001, 15.0);
    let sim = Simulator::new(v, 0.001, &u, false);
    let symmetric = [Suspension::paper_optimized(), Suspension::baseline()];
    for m in sim.evaluate_dense(&symmetric) {
        assert!(
            m.max_pitch > 1e-3 && m.max_roll < 1e-12 * m.max_pitch,
            "roll {} (pitch {}) with identical tracks on the dense path",
            m.max_roll,
            m.max_pitch
        );
    }
    // The same road does roll a car whose left and right springs differ: the
    // dense path sees roll where there is some.
    let lopsided = Suspension {
        stiffness: [30_000.0, 40_000.0, 40_000.0, 30_000.0],
        damping: [1_500.0; 4],
        anti_roll_bar: None,
        rebound_ratio: None,
    };
    let m = sim.evaluate_dense(&[lopsided])[0];
    assert!(
        m.max_roll > 1e-4,
        "a left-right asymmetric car on identical tracks must roll, got {}",
        m.max_roll
    );

    // A bump under the left track alone: the left side rises first, so θx < 0.
    let bump = road(
        vec![Segment::Flat { length: 10.0 }],
        vec![Event {
            kind: EventKind::Bump,
            shape: Shape::Cosine,
            height: 0.05,
            length: 1.0,
            position: 5.0,
            track: Track::Left,
        }],
    );
    let p = bump.profile(Path::new("."), Path::new("t"), 0).unwrap();
    let mut p2 = p.clone();
    p2.x.push(100.0);
    p2.left.push(0.0);
    p2.right.push(0.0);
    let u = WheelInputs::new(
        "b",
        &p2,
        v.speed,
        v.wheelbase(),
        0.001,
        3_000,
        Path::new("t"),
    )
    .unwrap()
    .u;
    let (_, t) = Simulator::new(v, 0.001, &u, false).trace(&Suspension::baseline());
    let peak = t.roll.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    let first = t.roll.iter().find(|r| r.abs() > 0.01 * peak).unwrap();
    assert!(
        *first < 0.0,
        "a left bump must give negative roll first, got {first}"
    );
    // Mirror: the same bump on the right gives the mirrored roll history.
    let mut mirror = p2.clone();
    std::mem::swap(&mut mirror.left, &mut mirror.right);
    let u = WheelInputs::new(
        "b",
        &mirror,
        v.speed,
        v.wheelbase(),
        0.001,
        3_000,
        Path::new("t"),
    )
    .unwrap()
    .u;
    let (_, tm) = Simulator::new(v, 0.001, &u, false).trace(&Suspension::baseline());
    for (a, b) in t.roll.iter().zip(&tm.roll) {
        assert!((a + b).abs() < 1e-12 * peak.max(1.0));
    }
    for (a, b) in t.pitch.iter().zip(&tm.pitch) {
        assert!((a - b).abs() < 1e-12);
    }
}

/// Solves `A P + P Aᵀ + W = 0` through the Kronecker form.
fn lyapunov(a: &DMatrix<f64>, w: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let k = eye.kronecker(a) + a.kronecker(&eye);
    let rhs = -DMatrix::from_column_slice(n * n, 1, w.as_slice());
    let p = k.lu().solve(&rhs).expect("stable system");
    DMatrix::from_column_slice(n, n, p.as_slice())
}

#[test]
fn random_road_variances_match_the_lyapunov_covariance() {
    // Road heights at the four wheels as independent first-order shaped noise
    // ṙ = −α r + w (the usual approximation of an ISO road with waviness 2, cut on
    // at 0.011 cycles/m), without the wheelbase delay. The car plus the shaping
    // filter is a stationary linear system whose covariance solves a Lyapunov
    // equation; a long simulation must reproduce its variances.
    let v = Vehicle::default();
    let design = Suspension::front_rear(30_000.0, 40_000.0, 2_000.0, 3_000.0);
    let (gd0, n0, n_low) = (256e-6, 0.1, 0.011);
    let alpha = 2.0 * std::f64::consts::PI * n_low * v.speed;
    let q = 2.0 * std::f64::consts::PI.powi(2) * gd0 * n0 * n0 * v.speed;

    let (a, b) = v.state_space(&design);
    let n = 18;
    let mut aa = DMatrix::<f64>::zeros(n, n);
    for i in 0..14 {
        for j in 0..14 {
            aa[(i, j)] = a[(i, j)];
        }
        for j in 0..4 {
            aa[(i, 14 + j)] = b[(i, j)];
        }
    }
    let mut w = DMatrix::<f64>::zeros(n, n);
    for j in 0..4 {
        aa[(14 + j, 14 + j)] = -alpha;
        w[(14 + j, 14 + j)] = q;
    }
    let p = lyapunov(&aa, &w);
    // Variances of the outputs as quadratic forms c P cᵀ.
    let var = |c: &DMatrix<f64>| (c * &p * c.transpose())[(0, 0)];
    let row = |f: &dyn Fn(usize) -> f64| DMatrix::from_fn(1, n, |_, j| f(j));
    let accel = row(&|j| aa[(7, j)]);
    let j1 = var(&accel).sqrt();
    let j2 = (0..4)
        .map(|i| {
            var(&row(&|j| {
                if j == 3 + i {
                    1.0
                } else if j == 14 + i {
                    -1.0
                } else {
                    0.0
                }
            }))
        })
        .sum::<f64>()
        .sqrt();
    let j3 = (var(&row(&|j| (j == 1) as u8 as f64)) + var(&row(&|j| (j == 2) as u8 as f64))).sqrt();

    // The same process sampled exactly at dt: r_{k+1} = φ r_k + σ ε.
    let dt = 0.001;
    let steps = 3_000_000;
    let phi = (-alpha * dt).exp();
    let sigma = (q * (1.0 - phi * phi) / (2.0 * alpha)).sqrt();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(17);
    let stationary = (q / (2.0 * alpha)).sqrt();
    let mut r: [f64; 4] = std::array::from_fn(|_| stationary * standard_normal(&mut rng));
    let mut u = Vec::with_capacity(steps + 1);
    for _ in 0..=steps {
        u.push(r);
        for x in &mut r {
            *x = phi * *x + sigma * standard_normal(&mut rng);
        }
    }
    let m = Simulator::new(v, dt, &u, false).evaluate(&[design])[0];
    for (name, sim, exact) in [("J1", m.j1, j1), ("J2", m.j2, j2), ("J3", m.j3, j3)] {
        let rel = sim / exact - 1.0;
        eprintln!(
            "{name}: simulated {sim:.6}, Lyapunov {exact:.6} ({:+.2} %)",
            100.0 * rel
        );
        assert!(
            rel.abs() < 0.04,
            "{name}: simulated {sim} vs Lyapunov {exact}"
        );
    }
}

#[test]
fn metrics_converge_in_the_time_step() {
    let v = Vehicle::default();
    let spec = paper_road(Tracks::Independent, Track::Left);
    let coarse = inputs_for(&spec, &v, 0.001, 15.0);
    let fine = inputs_for(&spec, &v, 0.0001, 15.0);
    let designs = [
        Suspension::baseline(),
        Suspension::paper_optimized(),
        Suspension::front_rear(60_000.0, 20_000.0, 5_000.0, 1_000.0),
    ];
    let a = Simulator::new(v, 0.001, &coarse, false).evaluate(&designs);
    let b = Simulator::new(v, 0.0001, &fine, false).evaluate(&designs);
    for (x, y) in a.iter().zip(&b) {
        for (name, p, q) in [("J1", x.j1, y.j1), ("J2", x.j2, y.j2), ("J3", x.j3, y.j3)] {
            assert!(
                (p / q - 1.0).abs() < 0.002,
                "{name}: dt 1 ms {p} vs 0.1 ms {q}"
            );
        }
    }
}

/// The paper's equations of section 2, written out as printed, as `q̈ = f(q, q̇, u)`.
fn paper_accelerations(
    v: &Vehicle,
    s: &Suspension,
    q: &[f64; 7],
    qd: &[f64; 7],
    u: &[f64; 4],
) -> [f64; 7] {
    let (xc, tx, ty) = (q[0], q[1], q[2]);
    let (vc, vx, vy) = (qd[0], qd[1], qd[2]);
    let (a, b, c, d) = (v.a, v.b, v.c, v.d);
    let (k, bs, kt) = (s.stiffness, s.damping, v.tire_stiffness);
    let x = [q[3], q[4], q[5], q[6]];
    let xd = [qd[3], qd[4], qd[5], qd[6]];
    // Spring and damper arguments of the four corners, exactly as printed.
    let e1 = x[0] - xc + c * tx + a * ty;
    let e2 = x[1] - xc - d * tx + a * ty;
    let e3 = x[2] - xc - d * tx - b * ty;
    let e4 = x[3] - xc + c * tx - b * ty;
    let r1 = xd[0] - vc + c * vx + a * vy;
    let r2 = xd[1] - vc - d * vx + a * vy;
    let r3 = xd[2] - vc - d * vx - b * vy;
    let r4 = xd[3] - vc + c * vx - b * vy;
    let f = [
        k[0] * e1 + bs[0] * r1,
        k[1] * e2 + bs[1] * r2,
        k[2] * e3 + bs[2] * r3,
        k[3] * e4 + bs[3] * r4,
    ];
    let mw = v.unsprung_mass;
    [
        (f[0] + f[1] + f[2] + f[3]) / v.sprung_mass,
        (d * f[1] + d * f[2] - c * f[0] - c * f[3]) / v.roll_inertia,
        (b * f[2] + b * f[3] - a * f[0] - a * f[1]) / v.pitch_inertia,
        (kt * (u[0] - x[0]) - f[0]) / mw,
        (kt * (u[1] - x[1]) - f[1]) / mw,
        (kt * (u[2] - x[2]) - f[2]) / mw,
        (kt * (u[3] - x[3]) - f[3]) / mw,
    ]
}

#[test]
fn exact_discretisation_agrees_with_fine_step_runge_kutta_on_the_papers_equations() {
    let v = Vehicle::default();
    let design = Suspension {
        stiffness: [27_000.0, 31_000.0, 45_000.0, 38_000.0],
        damping: [3_600.0, 2_100.0, 4_000.0, 1_200.0],
        anti_roll_bar: None,
        rebound_ratio: None,
    };
    let spec = paper_road(Tracks::Independent, Track::Left);
    let dt = 0.001;
    let u = inputs_for(&spec, &v, dt, 15.0);
    let (_, trace) = Simulator::new(v, dt, &u, false).trace(&design);
    // RK4 with 20 substeps per sample, the road linear between samples.
    let sub = 20;
    let h = dt / sub as f64;
    let mut q = [0.0; 7];
    let mut qd = [0.0; 7];
    let mut worst: f64 = 0.0;
    let scale = trace.heave.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..u.len() - 1 {
        for s in 0..sub {
            let at = |frac: f64| -> [f64; 4] {
                std::array::from_fn(|i| u[k][i] + frac * (u[k + 1][i] - u[k][i]))
            };
            let t0 = s as f64 / sub as f64;
            let deriv = |q: &[f64; 7], qd: &[f64; 7], frac: f64| {
                (*qd, paper_accelerations(&v, &design, q, qd, &at(frac)))
            };
            let add = |x: &[f64; 7], y: &[f64; 7], c: f64| -> [f64; 7] {
                std::array::from_fn(|i| x[i] + c * y[i])
            };
            let (k1q, k1v) = deriv(&q, &qd, t0);
            let (k2q, k2v) = deriv(
                &add(&q, &k1q, h / 2.0),
                &add(&qd, &k1v, h / 2.0),
                t0 + 0.5 / sub as f64,
            );
            let (k3q, k3v) = deriv(
                &add(&q, &k2q, h / 2.0),
                &add(&qd, &k2v, h / 2.0),
                t0 + 0.5 / sub as f64,
            );
            let (k4q, k4v) = deriv(&add(&q, &k3q, h), &add(&qd, &k3v, h), t0 + 1.0 / sub as f64);
            for i in 0..7 {
                q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        let j = k + 1;
        worst = worst
            .max((q[0] - trace.heave[j]).abs())
            .max((q[1] - trace.roll[j]).abs())
            .max((q[2] - trace.pitch[j]).abs());
        for w in 0..4 {
            worst = worst.max((q[3 + w] - u[j][w] - trace.tire_deflection[w][j]).abs());
        }
    }
    assert!(
        worst < 1e-6 * scale,
        "largest state difference {worst:e} (heave scale {scale})"
    );
}

#[test]
fn the_split_symmetric_path_agrees_with_the_dense_system() {
    // A symmetric design takes the decoupled (8 + 6 state) path; the dense
    // 14-state path simulates the same equations in other coordinates.
    let v = Vehicle::default();
    let spec = paper_road(Tracks::Independent, Track::Left);
    let u = inputs_for(&spec, &v, 0.001, 15.0);
    let sim = Simulator::new(v, 0.001, &u, true);
    let designs = [
        Suspension::baseline(),
        Suspension::paper_optimized(),
        Suspension::front_rear(59_000.0, 21_000.0, 1_100.0, 4_900.0),
    ];
    let split = sim.evaluate(&designs);
    let dense = sim.evaluate_dense(&designs);
    for (s, d) in split.iter().zip(&dense) {
        for (a, b) in [
            (s.j1, d.j1),
            (s.j2, d.j2),
            (s.j3, d.j3),
            (s.wk_accel, d.wk_accel),
            (s.max_suspension_travel, d.max_suspension_travel),
            (s.max_roll, d.max_roll),
            (s.max_pitch, d.max_pitch),
        ] {
            assert!((a / b - 1.0).abs() < 1e-9, "split {a} vs dense {b}");
        }
    }
    // An asymmetric design in the same call still gets the dense path, and its
    // result does not depend on its batch-mates.
    let odd = Suspension {
        stiffness: [30_000.0, 31_000.0, 40_000.0, 40_000.0],
        damping: [2_000.0; 4],
        anti_roll_bar: None,
        rebound_ratio: None,
    };
    let alone = sim.evaluate(&[odd])[0];
    let mixed = sim.evaluate(&[designs[0], odd, designs[1]])[1];
    assert_eq!(alone, mixed);
}

#[test]
fn a_symmetric_design_gives_the_same_bits_in_any_lane_batch_and_in_its_trace() {
    // The split path runs in two passes; the trace takes the single traced
    // loop for its histories but must report the passes' metrics. A design's
    // bits must not depend on its lane or on the batch it shares.
    let v = Vehicle::default();
    let spec = paper_road(Tracks::Independent, Track::Left);
    let u = inputs_for(&spec, &v, 0.001, 15.0);
    let sim = Simulator::new(v, 0.001, &u, true);
    let target = Suspension::front_rear(47_000.0, 33_000.0, 2_300.0, 3_700.0);
    let alone = sim.evaluate(&[target])[0];
    let others: Vec<Suspension> = (0..12)
        .map(|i| Suspension::front_rear(20_000.0 + 3_000.0 * i as f64, 40_000.0, 1_500.0, 2_500.0))
        .collect();
    for lane in [0, 5, 7, 8, 11] {
        let mut batch = others.clone();
        batch.insert(lane, target);
        assert_eq!(
            sim.evaluate(&batch)[lane],
            alone,
            "design at position {lane}"
        );
    }
    let (traced, t) = sim.trace(&target);
    assert_eq!(traced, alone);
    // The histories are the same motion: the RMS of the traced acceleration
    // (trapezoidal, as the metrics) agrees with J1 to rounding.
    let n = t.accel.len();
    let sum: f64 = t.accel.iter().map(|a| a * a).sum::<f64>()
        - 0.5 * (t.accel[0].powi(2) + t.accel[n - 1].powi(2));
    let j1 = (sum / (n - 1) as f64).sqrt();
    assert!(
        (j1 / alone.j1 - 1.0).abs() < 1e-12,
        "trace J1 {j1} vs {}",
        alone.j1
    );
}

#[test]
fn stationary_expected_values_match_simulations_of_the_same_class_within_their_sampling_error() {
    stationary_against_simulation(Tracks::Independent, None);
}

#[test]
fn fully_coherent_tracks_match_simulations_of_identical_tracks() {
    // ρ = 0: γ ≡ 1, the tracks the same road, as the generator's `identical`.
    use suspension_model::stationary::Coherence;
    stationary_against_simulation(Tracks::Identical, Some(Coherence::Exponential(0.0)));
}

fn stationary_against_simulation(
    tracks: Tracks,
    coherence: Option<suspension_model::stationary::Coherence>,
) {
    // ISO class C over the whole band, independent tracks, simulated on 16
    // realisations (seeds) of 120 s each. One realisation's mean squares are
    // not its class's expectation: the generator's sinusoids have fixed random
    // phases, so the left–right cross terms at each frequency stay in however
    // long it runs, a few percent for J1 and ten for J3 (few sinusoids carry
    // the body's low frequencies). Across realisations they average out: the
    // expected mean square must lie within three standard errors of the
    // realisations' mean, plus 1 % for the generator's Riemann sum (Δf = 0.04
    // Hz at 15 m/s) and the start's transient.
    use suspension_model::stationary::{expected, StationaryRoad};
    let v = Vehicle::default();
    let duration = 120.0;
    let designs = [
        Suspension::baseline(),
        Suspension::paper_optimized(),
        Suspension {
            stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
            damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
            anti_roll_bar: None,
            rebound_ratio: None,
        },
    ];
    let seeds = 16u64;
    // Per design and index: the mean squares of every realisation.
    let mut squares = vec![[Vec::new(), Vec::new(), Vec::new()]; designs.len()];
    for seed in 1..=seeds {
        let spec = road(
            vec![Segment::Iso8608(IsoSegment {
                class: 'C',
                length: v.speed * duration + 20.0,
                seed,
                tracks,
                taper: 5.0,
                terms: 1000,
                band: [0.011, 2.83],
                realisation: 0,
            })],
            vec![],
        );
        let u = inputs_for(&spec, &v, 0.001, duration);
        for (k, m) in Simulator::new(v, 0.001, &u, false)
            .evaluate(&designs)
            .iter()
            .enumerate()
        {
            for (j, x) in [m.j1, m.j2, m.j3].iter().enumerate() {
                squares[k][j].push(x * x);
            }
        }
    }
    let class_c = StationaryRoad {
        gd0: 256e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence,
    };
    for (d, sq) in designs.iter().zip(&squares) {
        let e = expected(&v, d, &class_c);
        for (j, (name, x)) in [("J1", e.j1), ("J2", e.j2), ("J3", e.j3)]
            .iter()
            .enumerate()
        {
            let n = sq[j].len() as f64;
            let mean = sq[j].iter().sum::<f64>() / n;
            let sd = (sq[j].iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let se = sd / n.sqrt();
            eprintln!(
                "{name}: expected {:.5}, realisations {:.5} (rms of the mean square; ±{:.2} % se)",
                x,
                mean.sqrt(),
                100.0 * se / mean
            );
            assert!(
                (x * x - mean).abs() < 3.0 * se + 0.01 * mean,
                "{d:?} {name}: expected {x}, realisations' rms {} ± {}",
                mean.sqrt(),
                se / mean
            );
        }
    }
}
