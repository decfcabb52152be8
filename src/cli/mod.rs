//! Command-line definitions and dispatch. clap types stay here; the library only sees its
//! own option structs.

mod commands;
mod progress;
mod signals;

use clap::{Parser, Subcommand};
use ridestudy::points::Shard;
use std::path::PathBuf;
use std::process::ExitCode;

const ABOUT: &str = "Parametric design studies of vehicle ride comfort and road holding (Guiggiani, ch. 10).";

const LONG_ABOUT: &str = "\
ridestudy expands a declarative study (a TOML file naming a model, fixed parameters and \
axes to sweep) into its grid of designs, evaluates every design in parallel — natural \
frequencies and modes, nodes of bounce and pitch, c_opt and damper tuning, RMS body \
acceleration (ISO 2631-1 weighted), tyre load and travel on ISO 8608 random roads — and \
writes Parquet tables (one row per design) and plots. With an [optimize] table it finds \
instead, for each point of the axes, the design that minimises an output under \
constraints (`vary`, `minimize`, `subject_to`), or the exact trade-off curve against a \
second output (`pareto = { against, points }`). Axes may be distributions (`k = { uniform = [lo, hi] }`, `{ log_uniform = [lo, hi] }`) drawn by [sample] (scrambled Sobol', Latin hypercube or random, seeded), and [sensitivity] adds Sobol' first-order and total indices with bootstrap confidence to sensitivity/indices.parquet.";

/// The long help: the text above and every registered model with its one-line doc.
fn long_about() -> String {
    let models: Vec<String> =
        ridestudy::models::ModelKind::ALL.iter().map(|m| format!("  {:<12} {}", m.name(), m.spec().doc)).collect();
    format!("{LONG_ABOUT}\n\nModels (`model = \"...\"` in a study):\n{}", models.join("\n"))
}

const AFTER_HELP: &str = "\
Examples:
  ridestudy run studies/                  run every shipped study (skips manual ones)
  ridestudy check studies/damper-map.toml  validate a study and show its first points
  ridestudy model half_car                the keys a half-car study takes, and its columns
  ridestudy keys                          every table of a study file and its keys
  ridestudy run studies/optimum-comfort.toml   the best k and c per m_n/m_s and speed, constrained
  ridestudy run studies/sensitivity-inerter.toml   which of six inputs drives comfort (Sobol' indices)
  ridestudy run studies/overnight.toml --threads 2 --resume
  ridestudy run my-study.toml --shard 0/4 --out /scratch/runs
  ridestudy status outputs/damper-map     is the dataset complete?
  ridestudy plot outputs/damper-map       redraw the plots and the report page from the Parquet files
  ridestudy analyze outputs/damper-map    after the last shard: the `pareto` column (and Sobol' indices)

Results: outputs/<name>/results/*.parquet, read with
  pl.read_parquet(\"outputs/<name>/results/*.parquet\")   or   pd.read_parquet(\"outputs/<name>/results\")
The page of a study's results, plots and provenance: outputs/<name>/report.html (a folder
run also writes outputs/index.html, linking every study's page).

Ctrl-C or SIGTERM (Slurm's pre-emption) stops a run cleanly: completed parts are kept, the
manifest says `interrupted`, the command that resumes it is printed; a second signal stops at once.

Exit codes: 0 done, 1 a run failed, 2 a study or the command line is invalid (a folder run
runs every valid study first), 130 stopped by Ctrl-C, 143 by SIGTERM.";

/// The command line.
#[derive(Debug, Parser)]
#[command(name = "ridestudy", version, about = ABOUT, long_about = long_about(), after_help = AFTER_HELP)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a study, or every study in a folder, writing Parquet tables and plots.
    Run(RunArgs),
    /// Validate a study: print its size, its first resolved points and what it computes.
    Check {
        /// The study file.
        study: PathBuf,
    },
    /// List the studies in a folder with their models, sizes and descriptions.
    List {
        /// The folder (default: studies).
        #[arg(default_value = "studies")]
        dir: PathBuf,
    },
    /// List a model's inputs (keys of a study, with units) and output columns, from its
    /// specification; every model without a name.
    Model {
        /// A model name (quarter_car, pitch_plane, half_car, ...).
        name: Option<String>,
    },
    /// List every table of a study file and its keys, with the type, default, unit, an
    /// example and what each is (the list the validator takes its keys from).
    Keys,
    /// Report whether an output folder holds its complete dataset and nothing else (exit 0
    /// only then): every part its manifest records, each file the one written, no other file
    /// in its tables, every step that needs all rows done.
    ///
    /// By default each part's size and Parquet footer are checked (about a millisecond a
    /// part); --verify also hashes every byte (it reads the whole dataset once).
    Status {
        /// The study's output folder, e.g. outputs/damper-map.
        dir: PathBuf,
        /// Hash every file and compare with the manifest (catches a flipped bit).
        #[arg(long)]
        verify: bool,
    },
    /// Fill in what needs every row of a complete folder (the `pareto` column of
    /// `[output] pareto`, the Sobol' indices of [sensitivity]), after a sharded or Slurm
    /// run; a run that completes the folder does it itself.
    ///
    /// The study is the one the manifest records (as the last run read it), or --study FILE
    /// when given (it must be the same study: only settings outside its hash may differ,
    /// such as `[sensitivity] outputs`).
    Analyze {
        /// The study's output folder, e.g. outputs/damper-map.
        dir: PathBuf,
        /// The study file to analyze with, instead of the manifest's copy.
        #[arg(long, value_name = "FILE")]
        study: Option<PathBuf>,
    },
    /// Redraw a study's plots from its Parquet files alone, then its report page (report.html).
    Plot {
        /// The study's output folder, e.g. outputs/damper-map.
        dir: PathBuf,
    },
    /// Write (and with --submit, submit) an sbatch script that runs a study as a Slurm job array.
    Slurm(SlurmArgs),
}

/// `ridestudy run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// A study file, or a folder whose *.toml studies all run (those marked manual = true are skipped).
    pub study: PathBuf,
    /// Write under DIR/<name>/ instead of outputs/<name>/.
    #[arg(long, value_name = "DIR", default_value = "outputs")]
    pub out: PathBuf,
    /// Worker threads (default 0: one per core; at most 64 or 4 per core, whichever is more).
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = threads)]
    pub threads: usize,
    /// Continue an interrupted run: compute only the parts that are missing.
    #[arg(long)]
    pub resume: bool,
    /// Replace whatever the output folder holds (another study's results, an earlier run).
    #[arg(long)]
    pub force: bool,
    /// Run shard I of N (0-based); on a Slurm array task the shard is taken from
    /// SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT when this is not given.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Stop at the first point whose status is not ok (completed parts are kept).
    #[arg(long)]
    pub fail_fast: bool,
    /// Run a study of more than 10^9 points without asking.
    #[arg(long)]
    pub yes: bool,
    /// No progress display.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The most worker threads `--threads` takes: 64, or 4 per core where that is more. More only
/// share the same cores, and cost the process its threads (100 000 failed to start and hung)
/// and a stop request its promptness (thousands of threads took minutes to stop).
fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).max(64)
}

/// `--threads N`: a whole number from 0 (one per core) to [`max_threads`].
fn threads(text: &str) -> Result<usize, String> {
    let most = max_threads();
    let n: usize =
        text.trim().parse().map_err(|_| format!("not a whole number of threads: give 0 (one per core) to {most}"))?;
    if n > most {
        return Err(format!(
            "{n} threads are more than this machine can use: at most {most} (64, or 4 per core where that is more; 0 is one per core)"
        ));
    }
    Ok(n)
}

/// `ridestudy slurm`.
#[derive(Debug, clap::Args)]
pub struct SlurmArgs {
    /// The study file.
    pub study: PathBuf,
    /// Number of array tasks (shards).
    #[arg(long, value_name = "N")]
    pub tasks: u64,
    /// Slurm partition.
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit per task, in Slurm's format (e.g. 02:00:00).
    #[arg(long, value_name = "T", default_value = "04:00:00")]
    pub time: String,
    /// CPUs per task (worker threads of each shard).
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: u32,
    /// Output base folder (results in DIR/<name>/), on a file system every node sees.
    #[arg(long, value_name = "DIR", default_value = "outputs")]
    pub out: PathBuf,
    /// The cluster's MaxArraySize (default: read from `scontrol show config`, else Slurm's
    /// default 1001); more tasks are split into several arrays.
    #[arg(long, value_name = "N")]
    pub max_array_size: Option<u64>,
    /// Run at most K tasks of each array at once (`--array=...%K`).
    #[arg(long, value_name = "K")]
    pub throttle: Option<u32>,
    /// Submit the script with sbatch after writing it.
    #[arg(long)]
    pub submit: bool,
}

/// Parses the command line and runs the command.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => commands::run(&args),
        Command::Check { study } => commands::check(&study),
        Command::List { dir } => commands::list(&dir),
        Command::Model { name } => commands::model(name.as_deref()),
        Command::Keys => commands::keys(),
        Command::Status { dir, verify } => commands::status(&dir, verify),
        Command::Plot { dir } => commands::plot(&dir),
        Command::Analyze { dir, study } => commands::analyze(&dir, study.as_deref()),
        Command::Slurm(args) => commands::slurm(&args),
    }
}

/// A study or command-line error is exit code 2; anything else 1.
pub fn exit_code(e: &anyhow::Error) -> ExitCode {
    if e.chain().any(|c| {
        c.downcast_ref::<ridestudy::study::StudyError>().is_some() || c.downcast_ref::<commands::UsageError>().is_some()
    }) {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}
