//! `goalrl sweep`: a sweep file run here on rayon (the default), as one shard of it
//! (`--shard K/N`), or on a Ray cluster through the Python package (`--backend ray`); and
//! `goalrl sweep merge`, which joins shards. Every way ends in the same assembly from the
//! journal, so `results.json` is the same bytes (`goalrl_repro::sweep`).

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

use goalrl_repro::journal::Journal;
use goalrl_repro::pipeline::RunParams;
use goalrl_repro::runner::{costs, jobs, missing, MemoryStore};
use goalrl_repro::sweep::shard::{check_set, Manifest, Shard, MANIFEST};
use goalrl_repro::sweep::Sweep;

use crate::cmd::run::RunArgs;
use crate::execute::{self, Options};
use crate::util::write_atomic;
use goalrl_report::OutDir;

/// Where a sweep's jobs run.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// Here, on rayon's thread pool (--threads).
    Local,
    /// On a Ray cluster, through the Python package (`pip install ./crates/goalrl-py ray`).
    Ray,
}

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    cmd: Option<SweepCmd>,
    /// The sweep file (docs/SWEEPS.md): a base experiment and a grid or list of changes.
    #[arg(value_name = "SWEEP.toml", required = true)]
    spec: Option<PathBuf>,
    #[command(flatten)]
    run: RunArgs,
    /// Run only slice K of N of the sweep's jobs (1 <= K <= N; e.g. a SLURM array task), into
    /// --out; join the slices with `goalrl sweep merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Where the jobs run: here (local) or on a Ray cluster (ray).
    #[arg(long, value_enum, default_value = "local")]
    backend: Backend,
    /// With --backend ray: the cluster's address (default: RAY_ADDRESS, else a local cluster
    /// started for the run).
    #[arg(long)]
    address: Option<String>,
    /// With --backend ray: jobs per Ray task (default: about four tasks per CPU of the cluster).
    #[arg(long)]
    batch: Option<usize>,
    /// With --backend ray: how many times Ray runs a task again when its worker dies (default 3).
    #[arg(long)]
    max_retries: Option<u32>,
}

#[derive(clap::Subcommand)]
enum SweepCmd {
    /// Join the folders of every shard of a sweep into its results (the same as one run).
    Merge {
        /// The shards' folders (each written by `goalrl sweep SWEEP.toml --shard K/N --out DIR`).
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Output directory of the merged results.
        #[arg(long)]
        out: PathBuf,
        /// The sweep file, if it moved since the shards ran (default: the path in shard.json).
        #[arg(long, value_name = "SWEEP.toml")]
        spec: Option<PathBuf>,
        /// Replace results of another run in --out.
        #[arg(long)]
        force: bool,
    },
}

/// `goalrl sweep …`.
pub fn run(args: SweepArgs) -> Result<()> {
    if let Some(SweepCmd::Merge { dirs, out, spec, force }) = args.cmd {
        return merge(&dirs, &out, spec.as_deref(), force);
    }
    let path = args.spec.clone().expect("clap requires the sweep file");
    // The flags first (cheap), then every point compiled (every file read, every field
    // checked), all before any work.
    let opts = args.run.options()?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    if args.batch == Some(0) {
        bail!("--batch 0: a task runs at least one job; fix: give 1 or more, or leave it out");
    }
    if args.backend == Backend::Local && (args.address.is_some() || args.batch.is_some() || args.max_retries.is_some())
    {
        bail!("--address, --batch and --max-retries are for --backend ray; fix: add --backend ray, or leave them out");
    }
    if shard.is_some() && args.backend == Backend::Ray {
        bail!("--shard with --backend ray: the cluster runs every job of the sweep itself; fix: give one of them");
    }
    let sweep = Sweep::load(&path)?;
    match (shard, args.backend) {
        (Some(_), Backend::Ray) => unreachable!("refused above"),
        (Some(k), Backend::Local) => run_shard(&sweep, &path, k, &opts),
        (None, Backend::Local) => execute::execute_sweep(&sweep, &opts, |_| Ok(())),
        (None, Backend::Ray) => {
            // Before the output folder is made: a Python without the package is refused first.
            check_python(&python())?;
            let opts = Options {
                journal_only: true,
                ..opts
            };
            execute::execute_sweep(&sweep, &opts, |dir| ray(&sweep, &path, &opts, dir, &args))
        }
    }
}

/// The Python that runs the Ray driver: `$GOALRL_PYTHON`, else the active virtual
/// environment's (`$VIRTUAL_ENV/bin/python`), else `python3`.
fn python() -> String {
    if let Ok(p) = std::env::var("GOALRL_PYTHON") {
        return p;
    }
    match std::env::var_os("VIRTUAL_ENV") {
        Some(v) if Path::new(&v).join("bin/python").exists() => Path::new(&v).join("bin/python").display().to_string(),
        _ => "python3".to_string(),
    }
}

/// Refuses to start the Ray driver with a Python that lacks the package or Ray, saying which
/// Python was tried and how to point the command at the right one.
fn check_python(py: &str) -> Result<()> {
    let fix = "fix: the Ray backend runs through the Python package: activate the virtual environment that has \
               goalrl and Ray (after ./test.sh: `. target/venv/bin/activate`), or set GOALRL_PYTHON to its python \
               (`GOALRL_PYTHON=target/venv/bin/python goalrl sweep …`), or install both into this Python \
               (`pip install ./crates/goalrl-py ray`)";
    let out = std::process::Command::new(py)
        .args(["-c", "import goalrl, ray"])
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| anyhow::anyhow!("--backend ray: cannot start `{py}`: {e}; {fix}"))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let why = err
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("it failed")
            .trim();
        bail!(
            "--backend ray: `{py}` (GOALRL_PYTHON, else the active virtual environment's python, else python3) cannot \
             import goalrl and ray ({}); {fix}",
            goalrl_sim::input::excerpt(why)
        );
    }
    Ok(())
}

/// Fills `dir/journal.jsonl` with every trial of the sweep through the Python package's Ray
/// driver (`python -m goalrl ray-sweep`); the caller then assembles the results from it.
fn ray(sweep: &Sweep, path: &Path, opts: &Options, dir: &OutDir, args: &SweepArgs) -> Result<()> {
    let py = python();
    let journal = dir.path("journal.jsonl")?;
    let mut cmd = std::process::Command::new(&py);
    // The driver refuses to run unless its goalrl compiles the same trials as this one.
    let fingerprint = format!("{:016x}", sweep.fingerprint(&opts.budget));
    cmd.args(["-m", "goalrl", "ray-sweep", "--journal"])
        .arg(&journal)
        .args(["--expect-fingerprint", &fingerprint])
        .args(["--expect-build", goalrl_repro::BUILD_ID])
        .arg(path);
    if let Some(t) = opts.budget.trials {
        cmd.args(["--trials", &t.to_string()]);
    }
    if let Some(s) = opts.budget.steps {
        cmd.args(["--steps", &s.to_string()]);
    }
    if opts.quick {
        cmd.arg("--quick");
    }
    if let Some(a) = &args.address {
        cmd.args(["--address", a]);
    }
    if let Some(b) = args.batch {
        cmd.args(["--batch", &b.to_string()]);
    }
    if let Some(r) = args.max_retries {
        cmd.args(["--max-retries", &r.to_string()]);
    }
    let status = cmd.status().map_err(|e| {
        anyhow::anyhow!(
            "--backend ray: cannot start `{py}`: {e}; fix: the Ray backend runs through the Python package: \
             install it and Ray (`pip install ./crates/goalrl-py ray`), or set GOALRL_PYTHON to a Python that has both"
        )
    })?;
    if !status.success() {
        bail!(
            "--backend ray: the Ray driver (`{py} -m goalrl ray-sweep`) failed ({status}); the trials it finished are in {}; \
             fix: see its message above, then run the same command again (it resumes)",
            journal.display()
        );
    }
    Ok(())
}

/// `--shard K/N`: this slice's jobs into `--out` (journal and `shard.json`), no results.
fn run_shard(sweep: &Sweep, path: &Path, shard: Shard, opts: &Options) -> Result<()> {
    let params = RunParams {
        budget: opts.budget,
        quick: opts.quick,
        threads: opts.threads,
        figures: false,
    };
    goalrl_repro::pipeline::check(&sweep.experiments, &params)?;
    let fingerprint = format!("{:016x}", sweep.fingerprint(&opts.budget));
    let all = jobs(&sweep.experiments, &opts.budget);
    let mine = shard.select(&all, &costs(&sweep.experiments, &opts.budget, &all));
    let dir = OutDir::lock(&opts.out)?;
    let spec = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let mut manifest = Manifest {
        sweep: sweep.spec.id.clone(),
        spec: spec.display().to_string(),
        fingerprint,
        shard,
        budget: opts.budget,
        quick: opts.quick,
        jobs: mine.len(),
        complete: false,
    };
    if let Ok(old) = Manifest::read(&opts.out) {
        let same = (&old.fingerprint, old.shard, old.budget) == (&manifest.fingerprint, shard, opts.budget);
        if !same && !opts.force {
            bail!(
                "{} holds shard {} of sweep `{}` ({}), not shard {shard} of this one ({}); fix: choose a new --out, or add --force",
                opts.out.display(),
                old.shard,
                old.sweep,
                old.fingerprint,
                manifest.fingerprint
            );
        }
        if !same {
            let _ = std::fs::remove_file(opts.out.join("journal.jsonl"));
        }
    }
    let write = |m: &Manifest| -> Result<()> {
        write_atomic(
            &dir.path(MANIFEST)?,
            (serde_json::to_string_pretty(m)? + "\n").as_bytes(),
        )
    };
    write(&manifest)?;
    let journal = Journal::open(&dir.path("journal.jsonl")?)?;
    let trials: u64 = mine
        .iter()
        .map(|(_, j)| j.expected(&sweep.experiments, &opts.budget).len() as u64)
        .sum();
    let bar = bar(trials);
    let t0 = std::time::Instant::now();
    let ran = goalrl_repro::sweep::run_shard(sweep, &params, shard, &journal, |_, _| bar.inc(1))?;
    bar.finish_and_clear();
    manifest.complete = true;
    write(&manifest)?;
    eprintln!(
        "shard {shard} of sweep `{}`: {ran} of {} jobs ({trials} trials) in {:.1} s into {}",
        sweep.spec.id,
        all.len(),
        t0.elapsed().as_secs_f64(),
        opts.out.display()
    );
    eprintln!("when every shard is done: goalrl sweep merge DIR1 DIR2 … --out OUT");
    Ok(())
}

fn bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{bar:40}] {pos}/{len} trials  {elapsed_precise} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar
}

/// `path` made absolute through its nearest existing ancestor (links resolved), the rest of
/// it, which does not exist yet, appended.
fn absolute(path: &Path) -> Option<PathBuf> {
    let mut rest = Vec::new();
    let mut p = path;
    loop {
        if let Ok(c) = std::fs::canonicalize(p) {
            return Some(rest.iter().rev().fold(c, |c, r| c.join(r)));
        }
        rest.push(p.file_name()?.to_os_string());
        p = p
            .parent()
            .filter(|q| !q.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
    }
}

/// `goalrl sweep merge`: checks the shards, reads their journals, and writes the sweep's results
/// into `out` exactly as one unsharded run would.
fn merge(dirs: &[PathBuf], out: &Path, spec: Option<&Path>, force: bool) -> Result<()> {
    // The shards are read only: the merged folder may not be one of them, or inside one.
    if let Some(o) = absolute(out) {
        for d in dirs {
            if std::fs::canonicalize(d).is_ok_and(|d| o.starts_with(&d)) {
                bail!(
                    "--out {}: is the shard folder {} (or inside it), which the merge only reads; fix: give the \
                     merged results a folder of their own, e.g. --out merged",
                    out.display(),
                    d.display()
                );
            }
        }
    }
    let set: Vec<(PathBuf, Manifest)> = dirs
        .iter()
        .map(|d| Ok((d.clone(), Manifest::read(d)?)))
        .collect::<Result<_>>()?;
    check_set(&set)?;
    let first = &set[0].1;
    let path = spec
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(&first.spec));
    let sweep = Sweep::load(&path).with_context(|| {
        format!(
            "reading the sweep the shards ran ({}; if it moved, give its new place with --spec FILE)",
            path.display()
        )
    })?;
    let fingerprint = format!("{:016x}", sweep.fingerprint(&first.budget));
    if fingerprint != first.fingerprint {
        bail!(
            "{} is not the sweep the shards ran (its trials' fingerprint is {fingerprint}, the shards' {}): it changed since, \
             or goalrl did; fix: give --spec the file they ran, or run the shards again",
            path.display(),
            first.fingerprint
        );
    }
    let mut records = Vec::new();
    for (d, _) in &set {
        // Read only: the shards' folders may be copies, read-only, and are left as they are.
        let path = d.join("journal.jsonl");
        if std::fs::symlink_metadata(&path).is_err() {
            bail!(
                "{}: is missing from the shard folder; fix: run that shard again with the same command (it resumes), \
                 then merge",
                path.display()
            );
        }
        records.extend(Journal::read(&path)?);
    }
    let store = MemoryStore::of(records.iter().cloned());
    let lacking = missing(&sweep.experiments, &first.budget, &store);
    if let Some((i, _)) = lacking.first() {
        let all = jobs(&sweep.experiments, &first.budget);
        let k = Shard::of(*i, first.shard.n, &costs(&sweep.experiments, &first.budget, &all));
        bail!(
            "{} jobs lack trials in the shards' journals (the first is job {i}, of shard {k}); fix: run shard {k} again \
             with the same command (it resumes), then merge",
            lacking.len()
        );
    }
    let opts = Options {
        out: out.to_path_buf(),
        budget: first.budget,
        quick: first.quick,
        threads: None,
        force,
        command: std::env::args().collect::<Vec<_>>().join(" "),
        journal_only: true,
    };
    // This sweep's trials, each once, into the merged folder's journal.
    execute::execute_sweep(&sweep, &opts, |dir| {
        let journal = Journal::open(&dir.path("journal.jsonl")?)?;
        for rec in records.iter().filter(|r| sweep.owns(r)) {
            journal.put_new(rec)?;
        }
        Ok(())
    })
}
