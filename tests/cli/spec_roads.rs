//! The spec's road sets as the model sees them: every random segment of every
//! road set of `experiments/paper.yaml` draws its own phases.

use std::path::Path;

use suspension_lab::road::Segment;

#[test]
fn no_two_road_sets_of_the_paper_spec_share_a_realisation() {
    // Every random segment's phases for realisations 0…R of every road set of
    // paper.yaml: a shared phase vector would make two sets (or two
    // realisations) the same road up to its class's scale.
    let exp = suspension_lab::spec::Experiment::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/paper.yaml"),
        &[],
    )
    .unwrap();
    let r_max = exp.base.validation.as_ref().map_or(30, |v| v.realisations);
    let mut seen: Vec<(String, u64, Vec<f64>)> = Vec::new();
    let mut random_sets = 0;
    for set in exp.base.car().unwrap().roads.iter() {
        if !set.description.is_random() {
            continue;
        }
        random_sets += 1;
        for r in 0..=r_max {
            for seg in &set.description.realisation(r).segments {
                if let Segment::Iso8608(iso) = seg {
                    let phases = iso.components().2[0][..16].to_vec();
                    for (name, r2, other) in &seen {
                        assert!(
                            phases != *other,
                            "{} realisation {r} is {name} realisation {r2} up to scale",
                            set.name()
                        );
                    }
                    seen.push((set.name().to_string(), r, phases));
                }
            }
        }
    }
    assert!(
        random_sets >= 3,
        "paper.yaml has {random_sets} random road sets"
    );
}
