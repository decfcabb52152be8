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
    /// The cluster's MaxArraySize: array indices run from 0 to this minus one, so a study of
    /// more tasks is split into several arrays.
    pub max_array_size: u64,
    /// At most this many tasks of an array run at once (`--array=...%K`), if set.
    pub throttle: Option<u32>,
}

/// Slurm's default MaxArraySize (slurm.conf), when the cluster's cannot be read.
pub const DEFAULT_MAX_ARRAY_SIZE: u64 = 1001;

/// One job array of a study: its file name and its sbatch script.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArrayScript {
    /// File name, `<name>.sbatch`, or `<name>-<k>.sbatch` when the study needs several arrays.
    pub file: String,
    /// The first shard it runs (its task I runs shard first + I).
    pub first: u64,
    /// Number of tasks.
    pub tasks: u64,
    /// The script.
    pub text: String,
}

/// The job arrays of a study: one, or as many as MaxArraySize requires, each running a
/// contiguous range of the study's `spec.tasks` shards.
pub fn sbatch_scripts(study: &Study, spec: &ArraySpec) -> Vec<ArrayScript> {
    let size = spec.max_array_size.max(1);
    let arrays = spec.tasks.div_ceil(size);
    (0..arrays)
        .map(|k| {
            let first = k * size;
            let tasks = size.min(spec.tasks - first);
            let file =
                if arrays == 1 { format!("{}.sbatch", study.name) } else { format!("{}-{k}.sbatch", study.name) };
            let text = script(study, spec, first, tasks, (k, arrays));
            ArrayScript { file, first, tasks, text }
        })
        .collect()
}

/// Where the script and the task logs of a study go: `<out>/<name>/slurm/`.
pub fn slurm_dir(out_base: &Path, study: &Study) -> PathBuf {
    out_base.join(&study.name).join("slurm")
}

/// Single-quotes a string for the shell.
fn quote(s: &Path) -> String {
    format!("'{}'", s.display().to_string().replace('\'', r"'\''"))
}

/// The sbatch script of a study's job array (the whole study in one array).
pub fn sbatch_script(study: &Study, spec: &ArraySpec) -> String {
    script(study, spec, 0, spec.tasks, (0, 1))
}

/// The script of array `k` of `arrays`, running shards `first .. first + tasks` of `spec.tasks`.
fn script(study: &Study, spec: &ArraySpec, first: u64, tasks: u64, (k, arrays): (u64, u64)) -> String {
    let logs = slurm_dir(&spec.out_base, study).join("logs");
    let mut s = String::new();
    let _ = writeln!(s, "#!/bin/bash");
    let _ = writeln!(
        s,
        "# ridestudy job array for study `{}` ({} points), written by `ridestudy slurm`.",
        study.name,
        study.points()
    );
    if arrays > 1 {
        let _ = writeln!(
            s,
            "# Array {} of {arrays} (MaxArraySize {}): its task I runs shard {first} + I of {}.",
            k + 1,
            spec.max_array_size,
            spec.tasks
        );
    }
    let _ = writeln!(
        s,
        "# Task I runs shard {first} + I of {}; a failed or pre-empted task resumes its own parts when run again",
        spec.tasks
    );
    let _ = writeln!(
        s,
        "# (sbatch --array=I this-file). Check the dataset with: ridestudy status {}",
        quote(&spec.out_base.join(&study.name))
    );
    let _ = writeln!(s, "#SBATCH --job-name=ridestudy-{}", study.name);
    let throttle = spec.throttle.map(|t| format!("%{t}")).unwrap_or_default();
    let _ = writeln!(s, "#SBATCH --array=0-{}{throttle}", tasks - 1);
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
    let shard =
        if first == 0 { "${SLURM_ARRAY_TASK_ID}".to_string() } else { format!("$(({first} + SLURM_ARRAY_TASK_ID))") };
    let _ = writeln!(
        s,
        "exec {} run {} --out {} --resume --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\" --shard \"{shard}/{}\"",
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
            max_array_size: DEFAULT_MAX_ARRAY_SIZE,
            throttle: None,
        };
        let script = sbatch_script(&study, &spec);
        assert!(script.contains("#SBATCH --array=0-3"));
        assert!(script.contains("#SBATCH --partition=short"));
        assert!(script.contains("--resume"));
        assert!(script.contains("--shard \"${SLURM_ARRAY_TASK_ID}/4\""));
        assert!(script.contains("'/scratch/it'\\''s'"), "{script}");
        assert!(idle_tasks(&study, 4).is_some());
        assert_eq!(
            sbatch_scripts(&study, &spec),
            vec![ArrayScript { file: "s.sbatch".into(), first: 0, tasks: 4, text: script }]
        );
    }

    /// A study of more tasks than MaxArraySize allows becomes several arrays that together run
    /// every shard exactly once; a throttle limits each.
    #[test]
    fn too_many_tasks_for_one_array_are_split() {
        let text =
            "name = \"big\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1.0\nm_n = 0.1\nk = 1.0\np = 8.0\nc = 0.5\n";
        let study = crate::study::from_text(Path::new("big.toml"), text).unwrap();
        let spec = ArraySpec {
            binary: "/opt/bin/ridestudy".into(),
            study_file: "/home/me/big.toml".into(),
            out_base: "/scratch/runs".into(),
            tasks: 2500,
            partition: None,
            time: "01:00:00".into(),
            cpus_per_task: 4,
            max_array_size: 1001,
            throttle: Some(64),
        };
        let arrays = sbatch_scripts(&study, &spec);
        let files: Vec<&str> = arrays.iter().map(|a| a.file.as_str()).collect();
        assert_eq!(files, ["big-0.sbatch", "big-1.sbatch", "big-2.sbatch"]);
        let ranges: Vec<(u64, u64)> = arrays.iter().map(|a| (a.first, a.tasks)).collect();
        assert_eq!(ranges, [(0, 1001), (1001, 1001), (2002, 498)]);
        assert!(arrays[0].text.contains("#SBATCH --array=0-1000%64"), "{}", arrays[0].text);
        assert!(arrays[0].text.contains("--shard \"${SLURM_ARRAY_TASK_ID}/2500\""));
        assert!(arrays[2].text.contains("#SBATCH --array=0-497%64"));
        assert!(arrays[2].text.contains("--shard \"$((2002 + SLURM_ARRAY_TASK_ID))/2500\""), "{}", arrays[2].text);
        assert!(arrays[1].text.contains("# Array 2 of 3 (MaxArraySize 1001)"));
        // every shard exactly once
        let mut shards: Vec<u64> = arrays.iter().flat_map(|a| a.first..a.first + a.tasks).collect();
        shards.dedup();
        assert_eq!(shards, (0..2500).collect::<Vec<_>>());
    }
}
