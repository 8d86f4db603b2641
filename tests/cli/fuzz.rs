//! A seeded mutation test: every key of experiments/quick.yaml (and the
//! paper.yaml it extends) set to hostile values, the spec's text cut and
//! garbled, and damaged results and shard files; each case must end in exit
//! 0, or exit 2 with one line starting `error: `, within bounded time and
//! memory: never a panic, an abort or a hang.
//!
//! `FUZZ_SEED` and `FUZZ_CASES` choose the cases (defaults: seed 1, 40 of
//! each kind, which CI runs in well under a minute).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::common::{quick, root};

/// SplitMix64: a small seeded generator, so a failing case can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn setting(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs the binary under a 6 GiB address-space limit and a 60 s timeout (the
/// first quick run takes about 25 s on two cores, more on a loaded machine);
/// asserts it ended as the contract says. Returns the exit code.
fn check(dir: &Path, args: &[String], case: &str) -> i32 {
    let bin = assert_cmd::cargo::cargo_bin("suspension-lab");
    let quoted: Vec<String> = std::iter::once(bin.display().to_string())
        .chain(args.iter().cloned())
        .map(|a| format!("'{}'", a.replace('\'', r"'\''")))
        .collect();
    let t = Instant::now();
    let mut child = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "ulimit -v 6291456; exec timeout -s KILL 60 {}",
            quoted.join(" ")
        ))
        .current_dir(dir)
        .env("CI", "1")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = String::new();
    use std::io::Read;
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    let code = status.code().unwrap_or(-1);
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(
        code == 0 || (code == 2 && lines.len() == 1 && lines[0].starts_with("error: ")),
        "{case}: exit {code} after {:?}, stderr:\n{stderr}",
        t.elapsed()
    );
    assert!(!stderr.contains("panicked"), "{case}: {stderr}");
    assert!(
        t.elapsed() < Duration::from_secs(60),
        "{case}: {:?}",
        t.elapsed()
    );
    code
}

/// Every leaf key path of a YAML tree, `a.b.0.c` as `--set` writes it.
fn leaves(v: &serde_yaml::Value, at: String, out: &mut Vec<String>) {
    match v {
        serde_yaml::Value::Mapping(m) => {
            for (k, x) in m {
                if let Some(k) = k.as_str() {
                    let p = if at.is_empty() {
                        k.to_string()
                    } else {
                        format!("{at}.{k}")
                    };
                    leaves(x, p, out);
                }
            }
        }
        serde_yaml::Value::Sequence(s) => {
            for (i, x) in s.iter().enumerate() {
                leaves(x, format!("{at}.{i}"), out);
            }
        }
        _ => out.push(at),
    }
}

const VALUES: [&str; 24] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    ".nan",
    ".inf",
    "-.inf",
    "1e-320",
    "1e12",
    "18446744073709551615",
    "4294967297",
    "x",
    "[]",
    "{}",
    "[1, 2]",
    "true",
    "null",
    "'\u{1}'",
    "&a [*a]",
    "{a: {b: {c: [[[[[]]]]]}}}",
    "~",
    "2.5",
    "''",
    "\"../../../../etc/passwd\"",
];

#[test]
fn hostile_spec_keys_and_texts_end_in_one_line_or_success() {
    let seed = setting("FUZZ_SEED", 1);
    let cases = setting("FUZZ_CASES", 40) as usize;
    let mut rng = Rng(seed);
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let paper = std::fs::read_to_string(root().join("experiments/paper.yaml")).unwrap();
    let mut keys = Vec::new();
    leaves(
        &serde_yaml::from_str(&paper).unwrap(),
        String::new(),
        &mut keys,
    );
    let quick_text = std::fs::read_to_string(&spec).unwrap();
    leaves(
        &serde_yaml::from_str(&quick_text).unwrap(),
        String::new(),
        &mut keys,
    );
    keys.sort();
    keys.dedup();
    let long = format!("'{}'", "n".repeat(300));
    let mut codes = [0usize; 3];
    for k in 0..cases {
        let key = &keys[rng.below(keys.len())];
        let value = match rng.below(VALUES.len() + 1) {
            i if i == VALUES.len() => long.as_str(),
            i => VALUES[i],
        };
        // Half the cases cut the key short or index past a list's end.
        let key = match rng.below(4) {
            0 => key
                .rsplit_once('.')
                .map(|k| k.0.to_string())
                .unwrap_or(key.clone()),
            1 => format!("{key}.7"),
            _ => key.clone(),
        };
        let args: Vec<String> = ["evaluate", "quick.yaml", "--json", "--set"]
            .iter()
            .map(|s| s.to_string())
            .chain([format!("{key}={value}")])
            .collect();
        check(
            d,
            &args,
            &format!("seed {seed} case {k}: --set {key}={value}"),
        );
    }
    // The spec's text cut, lines dropped or doubled, bytes replaced.
    for k in 0..cases {
        let mut lines: Vec<String> = paper.lines().map(str::to_owned).collect();
        match rng.below(4) {
            0 => lines.truncate(rng.below(lines.len())),
            1 => {
                let i = rng.below(lines.len());
                lines.remove(i);
            }
            2 => {
                let i = rng.below(lines.len());
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            _ => {
                let i = rng.below(lines.len());
                let garbage = [
                    "\t",
                    "{",
                    "]",
                    "&x",
                    "*y",
                    ": :",
                    "\u{feff}",
                    "- -",
                    "!!binary x",
                ];
                lines[i].push_str(garbage[rng.below(garbage.len())]);
            }
        }
        std::fs::write(d.join("paper.yaml"), lines.join("\n")).unwrap();
        let args = vec!["evaluate".to_string(), "quick.yaml".into(), "--json".into()];
        let code = check(d, &args, &format!("seed {seed} text case {k}"));
        codes[code as usize] += 1;
    }
    eprintln!(
        "seed {seed}: {} cases ran, {} were refused with one line",
        codes[0], codes[2]
    );
    // Not vacuous: some mutations are harmless, most are not.
    assert!(codes[0] > 0 && codes[2] > 0, "{codes:?}");
}

/// Files of a folder, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

/// One damage to a file: cut short, bits flipped, emptied, swapped for another.
fn damage(rng: &mut Rng, file: &Path, others: &[PathBuf]) {
    let mut bytes = std::fs::read(file).unwrap();
    match rng.below(4) {
        0 => bytes.truncate(rng.below(bytes.len())),
        1 => {
            for _ in 0..1 + rng.below(4) {
                let i = rng.below(bytes.len());
                bytes[i] ^= 1 << rng.below(8);
            }
        }
        2 => bytes.clear(),
        _ => bytes = std::fs::read(&others[rng.below(others.len())]).unwrap(),
    }
    std::fs::write(file, bytes).unwrap();
}

#[test]
fn damaged_results_and_shards_end_in_one_line_or_success() {
    let seed = setting("FUZZ_SEED", 1);
    let cases = setting("FUZZ_CASES", 40) as usize / 2;
    let mut rng = Rng(seed ^ 0x5eed);
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    quick(d);
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    assert_eq!(
        check(d, &s(&["run", "quick.yaml", "--quiet"]), "first run"),
        0
    );
    assert_eq!(
        check(
            d,
            &s(&["run", "quick.yaml", "--quiet", "--shard", "0/1"]),
            "shard"
        ),
        0
    );
    let results = d.join("results/quick");
    let good = d.join("good");
    std::fs::create_dir_all(&good).unwrap();
    let originals = files(&results);
    for f in &originals {
        std::fs::copy(f, good.join(f.file_name().unwrap())).unwrap();
    }
    let shards = results.join("shards");
    let shard_files = files(&shards);
    for k in 0..cases {
        // A results file damaged: report and check.
        let f = &originals[rng.below(originals.len())];
        damage(&mut rng, f, &originals);
        for cmd in ["report", "check"] {
            check(
                d,
                &s(&[cmd, "quick.yaml"]),
                &format!("seed {seed} results case {k}: {} then {cmd}", f.display()),
            );
        }
        std::fs::copy(good.join(f.file_name().unwrap()), f).unwrap();
        // A shard damaged: merge.
        let sh = &shard_files[rng.below(shard_files.len())];
        let before = std::fs::read(sh).unwrap();
        damage(&mut rng, sh, &shard_files);
        check(
            d,
            &s(&["merge", "quick.yaml", "--quiet"]),
            &format!("seed {seed} shard case {k}: {}", sh.display()),
        );
        std::fs::write(sh, before).unwrap();
    }
}

/// The second attack's classes, seeded: alias bombs of random width (a list,
/// a long string, in a `--set` value), weights whose sum overflows, speeds
/// too small to be speeds, FIFOs and devices where a file is named, a
/// manifest with a file dropped from its list, option values that look
/// like options, work inside every size limit that would run for hours (or
/// above a tiny `--max-hours`), and `#SBATCH` values sbatch would split or
/// unquote. Each must end as the contract says, under the same address
/// space and time limits.
#[test]
fn second_round_classes_end_in_one_line_or_success() {
    let seed = setting("FUZZ_SEED", 1);
    let cases = (setting("FUZZ_CASES", 40) as usize / 4).max(9);
    let mut rng = Rng(seed ^ 0xb0b);
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    quick(d);
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    assert_eq!(
        check(d, &s(&["run", "quick.yaml", "--quiet"]), "first run"),
        0
    );
    let results = d.join("results/quick");
    let manifest = std::fs::read_to_string(results.join("manifest.json")).unwrap();
    let fifo = d.join("pipe");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let (mut refused, mut accepted) = (0, Vec::new());
    for k in 0..cases {
        let class = k % 9;
        let width = 1000 + rng.below(9000);
        let case = format!("seed {seed} second-round case {k} (class {class}, width {width})");
        let code = match class {
            0 => {
                let list = vec!["1"; width].join(", ");
                let uses = vec!["*a"; width].join(", ");
                std::fs::write(
                    d.join("bomb.yaml"),
                    format!(
                        "extends: quick.yaml\nname: b\ndesigns: {{x: &a [{list}], y: [{uses}]}}\n"
                    ),
                )
                .unwrap();
                check(d, &s(&["evaluate", "bomb.yaml"]), &case)
            }
            1 => {
                let long = "x".repeat(width * 100);
                let uses = vec!["*s"; width].join(", ");
                std::fs::write(
                    d.join("bomb.yaml"),
                    format!("extends: quick.yaml\nname: b\ndescription: &s {long}\ndesigns: {{y: [{uses}]}}\n"),
                )
                .unwrap();
                check(d, &s(&["evaluate", "bomb.yaml"]), &case)
            }
            2 => {
                let list = vec!["1"; width].join(",");
                let uses = vec!["*a"; width].join(",");
                let set = format!("description={{x: &a [{list}], y: [{uses}]}}");
                check(d, &s(&["evaluate", "quick.yaml", "--set", &set]), &case)
            }
            3 => {
                let w = format!("1e{}", 301 + rng.below(8));
                let set = format!(
                    "scenarios={{loads: [{{name: a, weight: {w}}}, {{name: b, weight: {w}}}], speeds: [{{speed: 10, weight: {w}}}]}}"
                );
                check(d, &s(&["evaluate", "quick.yaml", "--set", &set]), &case)
            }
            4 => {
                let v = format!("{}e-{}", 1 + rng.below(9), 4 + rng.below(320));
                let key = ["vehicle.speed", "scenarios.speeds.0.speed"][rng.below(2)];
                let set = if key.starts_with("scenarios") {
                    format!("scenarios={{speeds: [{{speed: {v}}}]}}")
                } else {
                    format!("{key}={v}")
                };
                check(d, &s(&["evaluate", "quick.yaml", "--set", &set]), &case)
            }
            5 => {
                let target = [
                    "results/quick/fronts.parquet",
                    "results/quick/manifest.json",
                ][rng.below(2)];
                let p = d.join(target);
                let kept = std::fs::read(&p).unwrap();
                std::fs::remove_file(&p).unwrap();
                if rng.below(2) == 0 {
                    std::os::unix::fs::symlink(&fifo, &p).unwrap();
                } else {
                    std::os::unix::fs::symlink("/dev/zero", &p).unwrap();
                }
                let code = check(d, &s(&["report", "quick.yaml"]), &case);
                std::fs::remove_file(&p).unwrap();
                std::fs::write(&p, kept).unwrap();
                code
            }
            7 => {
                // Work inside every size limit, hours on any machine: refused
                // by the estimate before it starts, as is any work above a
                // tiny --max-hours.
                if rng.below(2) == 0 {
                    let n = 70_000 + rng.below(30_001);
                    let set = format!("validation.realisations={n}");
                    check(
                        d,
                        &s(&["run", "quick.yaml", "--quiet", "--set", &set]),
                        &case,
                    )
                } else {
                    let h = format!("{}e-{}", 1 + rng.below(9), 10 + rng.below(30));
                    // (`run --force`: results that are up to date need no work.)
                    let cmd = [&["run", "--force"][..], &["merge"], &["evaluate"]][rng.below(3)];
                    let mut args = vec![cmd[0], "quick.yaml", "--max-hours", &h];
                    args.extend_from_slice(&cmd[1..]);
                    check(d, &s(&args), &case)
                }
            }
            8 => {
                // A value sbatch's own #SBATCH parser would split or unquote.
                let evil = [
                    "x' --output=/tmp/EVIL.log",
                    "x\\' --output=/tmp/EVIL",
                    "a b",
                    "\"x\"",
                    "q\\",
                ][rng.below(5)];
                let flag = ["--partition", "--time", "--sbatch-option"][rng.below(3)];
                let arg = if flag == "--sbatch-option" {
                    format!("--sbatch-option=--comment={evil}")
                } else {
                    format!("{flag}={evil}")
                };
                let code = check(
                    d,
                    &s(&["slurm", "quick.yaml", "--shards", "2", &arg]),
                    &case,
                );
                assert!(
                    !d.join("slurm/quick/array.sh").exists()
                        || !std::fs::read_to_string(d.join("slurm/quick/array.sh"))
                            .unwrap()
                            .contains("EVIL"),
                    "{case}: an injected option reached the script"
                );
                code
            }
            _ => {
                let files = [
                    "fronts.parquet",
                    "selected.parquet",
                    "generalisation.parquet",
                    "timings.json",
                ];
                let f = files[rng.below(files.len())];
                let mut m: serde_json::Value = serde_json::from_str(&manifest).unwrap();
                m["files"]
                    .as_array_mut()
                    .unwrap()
                    .retain(|x| x.as_str() != Some(f));
                std::fs::write(results.join("manifest.json"), m.to_string()).unwrap();
                let cmd = ["report", "check"][rng.below(2)];
                let code = check(d, &s(&[cmd, "quick.yaml"]), &case);
                std::fs::write(results.join("manifest.json"), &manifest).unwrap();
                // Option values that look like options, or are not numbers.
                let bad = ["-1", "--force", "0/0", "1/-1", "$(id)"][rng.below(5)];
                let c2 = check(d, &s(&["run", "quick.yaml", "--shard", bad]), &case);
                assert_eq!(c2, 2, "{case}: --shard {bad}");
                code
            }
        };
        refused += usize::from(code == 2);
        if code != 2 {
            accepted.push(case);
        }
    }
    // Every class here is hostile: each case is refused, none runs as if good.
    assert_eq!(
        refused, cases,
        "seed {seed}: {refused} of {cases} refused; accepted: {accepted:?}"
    );
}
