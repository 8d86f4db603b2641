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
    },
    /// Simulate the baseline and the spec's `designs:` on every road set (no optimisation).
    Evaluate {
        /// The experiment spec (YAML).
        spec: PathBuf,
        /// One JSON object per line instead of a table.
        #[arg(long)]
        json: bool,
        /// Override a spec key.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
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

const COMMANDS: [&str; 9] = [
    "run",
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

fn dispatch(command: Command) -> Result<ExitCode, Error> {
    match command {
        Command::Run {
            spec,
            set,
            force,
            quiet,
            history,
        } => {
            let exp = Experiment::load(&spec, &set)?;
            runner::install_interrupt_handler();
            let opts = RunOptions {
                force,
                quiet,
                history,
                ..RunOptions::default()
            };
            match runner::run(&exp, &opts)? {
                Outcome::Ran { runs, seconds } => {
                    eprintln!(
                        "{}: {runs} runs in {seconds:.1} s → results/{}/",
                        exp.spec.name, exp.spec.name
                    );
                    let out = report::write(&exp, &opts.results_root, &PathBuf::from("reports"))?;
                    eprintln!("report → {}", out.display());
                }
                Outcome::UpToDate => {
                    eprintln!("{}: results/{}/ is up to date (same spec, same binary); --force to recompute", exp.spec.name, exp.spec.name);
                    let md = PathBuf::from("reports")
                        .join(&exp.spec.name)
                        .join("report.md");
                    if !md.exists() {
                        let out =
                            report::write(&exp, &opts.results_root, &PathBuf::from("reports"))?;
                        eprintln!("report → {}", out.display());
                    }
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Evaluate { spec, json, set } => {
            let exp = Experiment::load(&spec, &set)?;
            let lines = runner::evaluate::evaluate(&exp)?;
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
                let n = report::check::write_expectations(&exp, &PathBuf::from("results"))?;
                eprintln!("{n} expectations → {}", exp.expectations_path().display());
                return Ok(ExitCode::SUCCESS);
            }
            let outcome = report::check::check(&exp, &PathBuf::from("results"))?;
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
