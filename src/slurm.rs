//! Scale-out on a Slurm cluster, without a home-made scheduler: a study becomes a job array
//! of N tasks, task I running `ridestudy run STUDY --shard I/N --resume` into a shared output
//! folder. Shards are fixed by the study (see [`crate::points::Parts`]), so a failed or
//! pre-empted task is simply run again (or requeued by Slurm) and resumes its own parts.

use crate::points::Parts;
use crate::study::Study;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What the array needs to know.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArraySpec {
    /// Absolute path of the ridestudy binary the tasks run.
    pub binary: PathBuf,
    /// Absolute path of the study file.
    pub study_file: PathBuf,
    /// Absolute output base folder, visible from every node.
    pub out_base: PathBuf,
    /// Number of tasks.
    pub tasks: u64,
    /// Partition, if not the default.
    pub partition: Option<String>,
    /// Time limit per task, in Slurm's format.
    pub time: String,
    /// CPUs per task (the worker threads of each shard).
    pub cpus_per_task: u32,
}

/// Where the script and the task logs of a study go: `<out>/<name>/slurm/`.
pub fn slurm_dir(out_base: &Path, study: &Study) -> PathBuf {
    out_base.join(&study.name).join("slurm")
}

/// Single-quotes a string for the shell.
fn quote(s: &Path) -> String {
    format!("'{}'", s.display().to_string().replace('\'', r"'\''"))
}

/// The sbatch script of a study's job array.
pub fn sbatch_script(study: &Study, spec: &ArraySpec) -> String {
    let logs = slurm_dir(&spec.out_base, study).join("logs");
    let mut s = String::new();
    let _ = writeln!(s, "#!/bin/bash");
    let _ = writeln!(
        s,
        "# ridestudy job array for study `{}` ({} points), written by `ridestudy slurm`.",
        study.name,
        study.points()
    );
    let _ = writeln!(
        s,
        "# Task I runs shard I/{}; a failed or pre-empted task resumes its own parts when run again",
        spec.tasks
    );
    let _ = writeln!(
        s,
        "# (sbatch --array=I this-file). Check the dataset with: ridestudy status {}",
        quote(&spec.out_base.join(&study.name))
    );
    let _ = writeln!(s, "#SBATCH --job-name=ridestudy-{}", study.name);
    let _ = writeln!(s, "#SBATCH --array=0-{}", spec.tasks - 1);
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", spec.cpus_per_task);
    let _ = writeln!(s, "#SBATCH --time={}", spec.time);
    if let Some(p) = &spec.partition {
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    let _ = writeln!(s, "#SBATCH --requeue");
    let _ = writeln!(s, "#SBATCH --open-mode=append");
    let _ = writeln!(s, "#SBATCH --output={}/%A_%a.log", logs.display());
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(
        s,
        "exec {} run {} --out {} --resume --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\" --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\"",
        quote(&spec.binary),
        quote(&spec.study_file),
        quote(&spec.out_base),
        spec.cpus_per_task,
        spec.tasks
    );
    s
}

/// A warning when the array has more tasks than the study has parts (some tasks idle).
pub fn idle_tasks(study: &Study, tasks: u64) -> Option<String> {
    let parts = Parts::new(study.points(), crate::run::max_part_points(study)).count();
    (tasks > parts).then(|| {
        format!(
            "{} has only {parts} parts: {} of the {tasks} tasks will find nothing to do; use --tasks {parts} or fewer",
            study.name,
            tasks - parts
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_runs_each_shard_with_resume() {
        let text = "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1.0\nm_n = 0.1\nk = 1.0\np = 8.0\nc = 0.5\n";
        let study = crate::study::from_text(Path::new("s.toml"), text).unwrap();
        let spec = ArraySpec {
            binary: "/opt/bin/ridestudy".into(),
            study_file: "/home/me/s.toml".into(),
            out_base: "/scratch/it's".into(),
            tasks: 4,
            partition: Some("short".into()),
            time: "01:00:00".into(),
            cpus_per_task: 2,
        };
        let script = sbatch_script(&study, &spec);
        assert!(script.contains("#SBATCH --array=0-3"));
        assert!(script.contains("#SBATCH --partition=short"));
        assert!(script.contains("--resume"));
        assert!(script.contains("--shard \"${SLURM_ARRAY_TASK_ID}/4\""));
        assert!(script.contains("'/scratch/it'\\''s'"), "{script}");
        assert!(idle_tasks(&study, 4).is_some());
    }
}
