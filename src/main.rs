//! The `suspension-lab` command: a thin layer that parses the command line,
//! calls the library and turns its errors into short messages and exit codes.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use suspension_lab::runner::{self, Outcome, RunOptions};
use suspension_lab::spec::Experiment;
use suspension_lab::{report, Error};

/// Reproduce, check and extend a full-car passive-suspension design study.
#[derive(Parser)]
#[command(version, about, long_about = None, after_help = "A bare spec path means `run`: `suspension-lab experiments/paper.yaml`.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every variant × algorithm × road set × seed, write results/<name>/ and the report.
    Run {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// Override a spec key, e.g. `--set algorithms.0.nsga2.population=50`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Recompute even when matching results exist.
        #[arg(long)]
        force: bool,
        /// No progress bars.
        #[arg(long, short)]
        quiet: bool,
        /// Also write every evaluated design to population.parquet.
        #[arg(long)]
        history: bool,
        /// Run only shard I of N (0 ≤ I < N), each finished run to results/<name>/shards/.
        #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
        shard: Option<String>,
        /// Start even when the work is estimated above H hours on this machine (default 1).
        #[arg(long, value_name = "H", value_parser = max_hours, allow_negative_numbers = true)]
        max_hours: Option<f64>,
    },
    /// Combine the shards' runs into results/<name>/ (as a plain run would) and write the report.
    Merge {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// Override a spec key (as the shards had it).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// The shards kept every evaluated design.
        #[arg(long)]
        history: bool,
        /// No progress output.
        #[arg(long, short)]
        quiet: bool,
        /// Start even when the work is estimated above H hours on this machine (default 1).
        #[arg(long, value_name = "H", value_parser = max_hours, allow_negative_numbers = true)]
        max_hours: Option<f64>,
    },
    /// Write (and with --submit, submit) a Slurm job array of N shards and its merge job.
    Slurm {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// Number of shards, one array task each.
        #[arg(long, allow_negative_numbers = true)]
        shards: usize,
        /// Submit both scripts with sbatch, the merge after the array (afterok).
        #[arg(long)]
        submit: bool,
        /// sbatch --partition (over the spec's slurm.partition).
        #[arg(long, allow_hyphen_values = true)]
        partition: Option<String>,
        /// sbatch --time, e.g. 01:00:00 (over slurm.time).
        #[arg(long, allow_hyphen_values = true)]
        time: Option<String>,
        /// CPUs, and threads, of each array task (over slurm.cpus_per_task; default 1).
        #[arg(long, allow_negative_numbers = true)]
        cpus_per_task: Option<usize>,
        /// A further #SBATCH line, e.g. --sbatch-option=--account=x (repeatable).
        #[arg(
            long = "sbatch-option",
            value_name = "OPTION",
            allow_hyphen_values = true
        )]
        sbatch_option: Vec<String>,
        /// Override a spec key in every task.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Keep every evaluated design.
        #[arg(long)]
        history: bool,
        /// --max-hours of every task and the merge (default: the job's --time, else 1).
        #[arg(long, value_name = "H", value_parser = max_hours, allow_negative_numbers = true)]
        max_hours: Option<f64>,
    },
    /// Simulate the baseline and the spec's `designs:` on every road set (no optimisation).
    Evaluate {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// One JSON object per line instead of a table.
        #[arg(long)]
        json: bool,
        /// Realisation r of every sampled road set (0, the default: the road as
        /// written; r > 0: the one the out-of-sample validation calls r).
        #[arg(
            long,
            value_name = "R",
            default_value_t = 0,
            allow_negative_numbers = true
        )]
        realisation: u64,
        /// Override a spec key.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Start even when the work is estimated above H hours on this machine (default 1).
        #[arg(long, value_name = "H", value_parser = max_hours, allow_negative_numbers = true)]
        max_hours: Option<f64>,
    },
    /// Regenerate reports/<name>/ (Markdown and PNG) from results/<name>/.
    Report {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// Override a spec key.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Compare the improvement percentages in results/<name>/ with the committed expectations.
    Check {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// Write the current figures as the new expectations instead of comparing.
        #[arg(long)]
        update: bool,
        /// Override a spec key.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
}

/// `--max-hours`: a positive number of hours.
fn max_hours(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(h) if h.is_finite() && h > 0.0 => Ok(h),
        _ => Err(format!(
            "expected a positive number of hours, got `{}`",
            suspension_lab::error::token(s)
        )),
    }
}

const COMMANDS: [&str; 11] = [
    "run",
    "merge",
    "slurm",
    "evaluate",
    "report",
    "check",
    "help",
    "--help",
    "-h",
    "--version",
    "-V",
];

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().collect();
    if args.len() > 1 && !COMMANDS.contains(&args[1].as_str()) && !args[1].starts_with('-') {
        args.insert(1, "run".into());
    }
    let cli = Cli::parse_from(args);
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            match e {
                Error::Interrupted => ExitCode::from(130),
                Error::Drift(_) => ExitCode::from(1),
                _ => ExitCode::from(2),
            }
        }
    }
}

/// Prints the spec's warnings on stderr, one a line: `warning: FILE: KEY (kind): why`.
fn print_warnings(exp: &Experiment) {
    for w in exp.warnings() {
        eprintln!(
            "warning: {}: {} ({}): {}",
            exp.path.display(),
            w.key,
            w.kind,
            w.message
        );
    }
}

/// Prints the verdict's decision and the warnings the run itself raised
/// (those of the spec were printed before it), from `verdict.json`.
fn print_verdict(exp: &Experiment, results: &std::path::Path) {
    let Some((decision, warnings)) = report::json::read_back(results) else {
        return;
    };
    for (kind, place, message) in warnings.iter().filter(|w| w.0 != "event_beyond_distance") {
        eprintln!(
            "warning: {}: {place} ({kind}): {message}",
            exp.path.display()
        );
    }
    eprintln!(
        "verdict: {} → {}",
        decision.replace('_', " "),
        results.join(report::json::FILE).display()
    );
}

fn dispatch(command: Command) -> Result<ExitCode, Error> {
    match command {
        Command::Run {
            spec,
            set,
            force,
            quiet,
            history,
            shard,
            max_hours,
        } => {
            // The shard is checked before the spec is read: a typo costs nothing.
            let shard = shard
                .map(|s| s.parse::<runner::Shard>())
                .transpose()
                .map_err(|m| Error::input(&spec, None, m))?;
            let exp = Experiment::load(&spec, &set)?;
            print_warnings(&exp);
            runner::install_interrupt_handler();
            let opts = RunOptions {
                force,
                quiet,
                history,
                max_hours: max_hours.unwrap_or(runner::work::DEFAULT_MAX_HOURS),
                ..RunOptions::default()
            };
            if let Some(shard) = shard {
                let out = runner::run_shard(&exp, &opts, shard)?;
                eprintln!(
                    "{}: shard {}/{}: {} runs, {} finished before, {} run now in {:.1} s (estimated {}) → results/{}/shards/",
                    exp.name,
                    shard.index,
                    shard.count,
                    out.runs,
                    out.already,
                    out.runs - out.already,
                    out.seconds,
                    runner::work::duration(out.estimated),
                    exp.name
                );
                return Ok(ExitCode::SUCCESS);
            }
            let reports = PathBuf::from("reports");
            let finish =
                |dir: &std::path::Path| report::write_from(&exp, dir, &reports).map(|_| ());
            match runner::run(&exp, &opts, &finish)? {
                Outcome::Ran {
                    runs,
                    seconds,
                    estimated,
                    repaired,
                } => {
                    if !repaired.is_empty() {
                        eprintln!(
                            "{}: results/{}/ had {} damaged or missing ({}): computed again",
                            exp.name,
                            exp.name,
                            if repaired.len() == 1 {
                                "a file"
                            } else {
                                "files"
                            },
                            repaired.join(", ")
                        );
                    }
                    eprintln!(
                        "{}: {runs} runs in {seconds:.1} s (estimated {}) → results/{}/",
                        exp.name,
                        runner::work::duration(estimated),
                        exp.name
                    );
                    eprintln!(
                        "report → {}",
                        reports.join(&exp.name).join("report.md").display()
                    );
                    print_verdict(&exp, &opts.results_root.join(&exp.name));
                }
                Outcome::UpToDate => {
                    eprintln!("{}: results/{}/ is up to date (same spec, same binary); --force to recompute", exp.name, exp.name);
                    let md = PathBuf::from("reports").join(&exp.name).join("report.md");
                    if !md.exists() {
                        let out =
                            report::write(&exp, &opts.results_root, &PathBuf::from("reports"))?;
                        eprintln!("report → {}", out.display());
                    }
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Merge {
            spec,
            set,
            history,
            quiet,
            max_hours,
        } => {
            let exp = Experiment::load(&spec, &set)?;
            let opts = RunOptions {
                quiet,
                history,
                max_hours: max_hours.unwrap_or(runner::work::DEFAULT_MAX_HOURS),
                ..RunOptions::default()
            };
            let reports = PathBuf::from("reports");
            let finish =
                |dir: &std::path::Path| report::write_from(&exp, dir, &reports).map(|_| ());
            if let Outcome::Ran {
                runs,
                seconds,
                estimated,
                ..
            } = runner::merge(&exp, &opts, &finish)?
            {
                eprintln!(
                    "{}: {runs} runs merged in {seconds:.1} s (estimated {}) → results/{}/",
                    exp.name,
                    runner::work::duration(estimated),
                    exp.name
                );
            }
            eprintln!(
                "report → {}",
                reports.join(&exp.name).join("report.md").display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Slurm {
            spec,
            shards,
            submit,
            partition,
            time,
            cpus_per_task,
            sbatch_option,
            set,
            history,
            max_hours,
        } => {
            let exp = Experiment::load(&spec, &set)?;
            let opts = runner::slurm::SlurmOptions {
                max_hours,
                shards,
                settings: suspension_lab::spec::SlurmSpec {
                    partition,
                    time,
                    cpus_per_task,
                    options: sbatch_option,
                },
                sets: set,
                history,
            };
            let scripts = runner::slurm::write_scripts(&exp, &opts)?;
            println!("job array: {}", scripts.array.display());
            println!("merge:     {}", scripts.merge.display());
            if submit {
                let (array, merge) = runner::slurm::submit(&scripts)?;
                println!("submitted: array {array}, merge {merge} (after the array succeeds)");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Evaluate {
            spec,
            json,
            realisation,
            set,
            max_hours,
        } => {
            let exp = Experiment::load(&spec, &set)?;
            print_warnings(&exp);
            let lines = runner::evaluate::evaluate(
                &exp,
                realisation,
                max_hours.unwrap_or(runner::work::DEFAULT_MAX_HOURS),
            )?;
            if json {
                for l in &lines {
                    println!("{}", serde_json::to_string(l).expect("serialisable"));
                }
            } else {
                print!("{}", runner::evaluate::table(&lines));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Report { spec, set } => {
            let exp = Experiment::load(&spec, &set)?;
            let out = report::write(&exp, &PathBuf::from("results"), &PathBuf::from("reports"))?;
            eprintln!("report → {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Check { spec, set, update } => {
            let exp = Experiment::load(&spec, &set)?;
            if update {
                let n = suspension_lab::check::write_expectations(&exp, &PathBuf::from("results"))?;
                eprintln!("{n} expectations → {}", exp.expectations_path().display());
                return Ok(ExitCode::SUCCESS);
            }
            let outcome = suspension_lab::check::check(&exp, &PathBuf::from("results"))?;
            print!("{}", outcome.table);
            if outcome.drifted.is_empty() {
                Ok(ExitCode::SUCCESS)
            } else {
                Err(Error::Drift(format!(
                    "drifted beyond tolerance: {}",
                    outcome.drifted.join(", ")
                )))
            }
        }
    }
}
