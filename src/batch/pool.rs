//! The pool of worker processes. Each worker thread owns one child process,
//! takes the next job from a shared queue, sends it and waits for the reply. A
//! child that dies (exit, signal) turns its job into an error row and is
//! replaced; the batch goes on.

use super::spec::Job;
use super::worker::{Reply, REPLY_PREFIX};
use crate::report::row::EpisodeRow;
use crate::scenario::Scenario;
use std::collections::{BTreeMap, VecDeque};
use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::{mpsc, Arc, Mutex};

/// How to run the pool.
#[derive(Debug, Clone)]
pub struct PoolOptions {
    /// Worker processes.
    pub workers: usize,
    /// The worker's command: a program and its arguments, which serves jobs
    /// as `densemerge worker` does (`--timings` is appended when asked).
    pub worker: Vec<std::ffi::OsString>,
    /// Keep the `wall_*` columns.
    pub timings: bool,
}

struct Worker {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Worker {
    fn spawn(opts: &PoolOptions) -> std::io::Result<Self> {
        let (program, args) = opts
            .worker
            .split_first()
            .ok_or_else(|| std::io::Error::other("no worker command"))?;
        let mut cmd = Command::new(program);
        cmd.args(args);
        if opts.timings {
            cmd.arg("--timings");
        }
        let mut child = cmd
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()?;
        let stdin = child
            .stdin
            .take()
            .ok_or_else(|| std::io::Error::other("no worker stdin"))?;
        let stdout = BufReader::new(
            child
                .stdout
                .take()
                .ok_or_else(|| std::io::Error::other("no worker stdout"))?,
        );
        Ok(Self { child, stdin, stdout })
    }

    /// Sends `job` and waits for its reply; `Err` if the worker died or garbled it.
    fn run(&mut self, job: &Job) -> Result<EpisodeRow, WorkerError> {
        let line = serde_json::to_string(job).map_err(WorkerError::Reply)?;
        writeln!(self.stdin, "{line}")
            .and_then(|_| self.stdin.flush())
            .map_err(WorkerError::Io)?;
        let mut buf = String::new();
        loop {
            buf.clear();
            let n = self.stdout.read_line(&mut buf).map_err(WorkerError::Io)?;
            if n == 0 {
                return Err(WorkerError::Closed);
            }
            if let Some(json) = buf.trim_end().strip_prefix(REPLY_PREFIX) {
                let reply: Reply = serde_json::from_str(json).map_err(WorkerError::Reply)?;
                if reply.index != job.index {
                    return Err(WorkerError::OutOfOrder {
                        got: reply.index,
                        want: job.index,
                    });
                }
                return Ok(reply.row);
            }
        }
    }

    /// Ends the child and says how it ended.
    fn bury(mut self) -> String {
        let _ = self.child.kill();
        match self.child.wait() {
            Ok(status) => {
                use std::os::unix::process::ExitStatusExt;
                match (status.code(), status.signal()) {
                    (_, Some(sig)) => format!("worker died by signal {sig}"),
                    (Some(code), _) => format!("worker exited with code {code}"),
                    _ => "worker died".into(),
                }
            }
            Err(e) => format!("worker lost: {e}"),
        }
    }
}

/// Why a worker gave no row for a job.
#[derive(Debug, thiserror::Error)]
pub enum WorkerError {
    /// Talking to the worker failed.
    #[error("{0}")]
    Io(std::io::Error),
    /// It closed its output (it died).
    #[error("worker closed its output")]
    Closed,
    /// Its reply (or the job) was not valid JSON of the expected shape.
    #[error("bad reply: {0}")]
    Reply(serde_json::Error),
    /// It answered another job.
    #[error("reply for job {got} while waiting for {want}")]
    OutOfOrder {
        /// The job it answered.
        got: usize,
        /// The job asked.
        want: usize,
    },
    /// It could not be started.
    #[error("cannot start a worker: {0}")]
    Spawn(std::io::Error),
    /// The job queue's lock was poisoned (another worker thread panicked).
    #[error("the job queue is poisoned")]
    Poisoned,
}

/// `--jobs` (`jobs`), or the number of cores; at least 1, and no more worker processes
/// than the machine's memory holds.
pub fn worker_count(jobs: Option<usize>) -> Result<usize, String> {
    let most = max_workers();
    match jobs {
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get()).min(most)),
        Some(n) if (1..=most).contains(&n) => Ok(n),
        Some(n) => Err(format!(
            "--jobs: expected 1 to {most} worker processes ({WORKER_MIB} MiB each in this machine's memory), got {n}"
        )),
    }
}

/// Memory one worker process (embedded Python and a SUMO) may take, MiB.
pub const WORKER_MIB: u64 = 256;

/// How many workers this machine's memory holds (`MemTotal` / [`WORKER_MIB`]), at least 1.
pub fn max_workers() -> usize {
    let total_kib = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            m.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        })
        .unwrap_or(4 << 20);
    ((total_kib / 1024 / WORKER_MIB) as usize).max(1)
}

/// Runs `jobs` on the pool, calling `on_row` (on this thread) with every
/// finished job and its row, in completion order.
pub fn run(
    jobs: Vec<Job>,
    scenarios: &BTreeMap<(PathBuf, String), Scenario>,
    opts: &PoolOptions,
    mut on_row: impl FnMut(&Job, EpisodeRow) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let workers = opts.workers.clamp(1, jobs.len().max(1));
    let queue = Arc::new(Mutex::new(VecDeque::from(jobs)));
    let (tx, rx) = mpsc::channel::<(Job, EpisodeRow)>();
    let scenarios = Arc::new(scenarios.clone());
    let mut handles = Vec::new();
    for _ in 0..workers {
        let (queue, tx, opts, scenarios) = (queue.clone(), tx.clone(), opts.clone(), scenarios.clone());
        handles.push(std::thread::spawn(move || -> Result<(), WorkerError> {
            let mut worker: Option<Worker> = None;
            loop {
                let Some(job) = queue.lock().map_err(|_| WorkerError::Poisoned)?.pop_front() else {
                    break;
                };
                let w = match worker.as_mut() {
                    Some(w) => w,
                    None => worker.insert(Worker::spawn(&opts).map_err(WorkerError::Spawn)?),
                };
                let row = match w.run(&job) {
                    Ok(row) => row,
                    Err(why) => {
                        let death = worker.take().map_or_else(String::new, Worker::bury);
                        let message = format!("{death} ({why})");
                        job.failed_row(&scenarios, &message)
                    }
                };
                if tx.send((job, row)).is_err() {
                    break;
                }
            }
            if let Some(w) = worker {
                drop(w.stdin);
                let mut child = w.child;
                let _ = child.wait();
            }
            Ok(())
        }));
    }
    drop(tx);
    let mut failure = None;
    for (job, row) in rx {
        if let Err(e) = on_row(&job, row) {
            failure = Some(e);
            break;
        }
    }
    if let Some(e) = failure {
        queue.lock().map_err(|e| anyhow::anyhow!("{e}"))?.clear();
        return Err(e);
    }
    for h in handles {
        h.join()
            .map_err(|_| anyhow::anyhow!("a worker thread panicked"))?
            .map_err(|e| anyhow::anyhow!(e))?;
    }
    Ok(())
}
