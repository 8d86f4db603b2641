//! Executing the plan: runs in parallel with progress bars (overall, and one
//! per run with evaluations per second), stopped cleanly by Ctrl-C at the end
//! of the current generation.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::plan::{Job, Plan};
use super::RunOptions;
use crate::error::{Error, Result};
use crate::optim::observe::{Archive, Fronts, Generation};
use crate::optim::{self, Control, RunResult};
use crate::spec::Experiment;

/// The flag Ctrl-C sets; every run checks it once per generation.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// True when progress bars are not drawn (asked, in CI, or no terminal).
pub(super) fn hidden(quiet: bool) -> bool {
    use std::io::IsTerminal;
    quiet || std::env::var_os("CI").is_some() || !std::io::stderr().is_terminal()
}

/// Installs the Ctrl-C handler once; a second Ctrl-C exits at once.
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\nstopping after the current generation; earlier results stay as they were (Ctrl-C again to quit now)");
        });
    });
}

/// Runs the plan's jobs `which` in parallel with progress bars; `finished` is
/// called as each run completes (a shard writes its file there). Returns each
/// run's result and wall time, in the order of `which`.
pub(super) fn execute(
    exp: &Experiment,
    plan: &Plan,
    which: &[usize],
    opts: &RunOptions,
    finished: &(dyn Fn(&Job, &RunResult, f64) -> Result<()> + Sync),
) -> Result<Vec<(RunResult, f64)>> {
    let total: u64 = which.iter().map(|&k| plan.budget(exp, &plan.jobs[k])).sum();
    let mp = MultiProgress::with_draw_target(if hidden(opts.quiet) {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    });
    let overall = mp.add(ProgressBar::new(total));
    overall.set_style(
        ProgressStyle::with_template("{prefix:>8} [{elapsed_precise}] {wide_bar} {pos}/{len} evaluations ({per_sec}, {eta} left) {msg}")
            .expect("valid template"),
    );
    overall.set_prefix(exp.name.clone());
    let done = std::sync::atomic::AtomicUsize::new(0);
    overall.set_message(format!("runs 0/{}", which.len()));
    let run_style =
        ProgressStyle::with_template("  {prefix:<40} {bar:30} {pos:>6}/{len} {per_sec} {msg}")
            .expect("valid template");
    type Output = std::result::Result<Result<(RunResult, f64)>, optim::Stopped>;
    let outputs: Vec<Output> = which
        .par_iter()
        .map(|&k| {
            let job = &plan.jobs[k];
            let v = &exp.variants[job.variant];
            let problem = plan.problem_of(job);
            let alg = &v.algorithms[job.algorithm];
            let bar = mp.add(ProgressBar::new(plan.budget(exp, job)));
            bar.set_style(run_style.clone());
            let g = &job.key.group;
            bar.set_prefix(format!(
                "{} {} {} seed {}",
                g.variant,
                g.algorithm.name(),
                g.road,
                job.key.seed
            ));
            // The observers: progress always, every evaluated design with
            // `--history`, each generation's front where a reference front
            // will measure distances to it.
            // With a termination rule the bar says how fast the front still
            // grows against the rule's tolerance: when the run ends depends
            // on that, not on a fixed budget's ETA.
            let rule = alg.termination();
            if let Some(t) = rule {
                bar.set_message(format!(
                    "hypervolume growth over {} generations: waiting for the window (stops below {})",
                    t.window,
                    percent(t.hv_tol)
                ));
            }
            let mut last = 0;
            let mut progress = |g: &Generation<'_>| {
                overall.inc(g.stats.evaluations - last);
                last = g.stats.evaluations;
                bar.set_position(g.stats.evaluations);
                if let (Some(t), Some(growth)) = (rule, g.growth) {
                    bar.set_message(format!(
                        "hypervolume growth over {} generations: {} (stops below {})",
                        t.window,
                        percent(growth),
                        percent(t.hv_tol)
                    ));
                }
            };
            let (mut archive, mut fronts) = (Archive::default(), Fronts::default());
            let mut control = Control::new(&STOP).with(&mut progress);
            if opts.history {
                control = control.with(&mut archive);
            }
            if v.reference.is_some() {
                control = control.with(&mut fronts);
            }
            let t = Instant::now();
            let r = alg.run(problem, job.key.seed, &mut control);
            drop(control);
            let r = r.map(|mut r| {
                archive.record(&mut r);
                fronts.record(&mut r);
                r
            });
            bar.finish_and_clear();
            // A run that stopped early gives back the budget it did not use,
            // so the overall bar's ETA is of the work left.
            if let Ok(r) = &r {
                let used = r.history.last().map_or(0, |h| h.evaluations);
                overall.dec_length(plan.budget(exp, job).saturating_sub(used));
            }
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            overall.set_message(format!("runs {n}/{}", which.len()));
            r.map(|r| {
                let seconds = t.elapsed().as_secs_f64();
                finished(job, &r, seconds).map(|_| (r, seconds))
            })
        })
        .collect();
    overall.finish_and_clear();
    if STOP.load(Ordering::SeqCst) || outputs.iter().any(|o| o.is_err()) {
        return Err(Error::Interrupted);
    }
    outputs.into_iter().map(|o| o.expect("checked")).collect()
}

/// A relative growth as a percentage for a progress bar (`0.31 %`, `inf`).
fn percent(x: f64) -> String {
    if x.is_infinite() {
        "from no front to one".into()
    } else {
        format!("{:.3} %", 100.0 * x)
    }
}
