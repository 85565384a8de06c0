//! The design search's evaluations across processes and hosts: `hopswarm worker`, and the
//! searcher's side of `hopswarm evolve --workers ros` ([`RosPool`]).
//!
//! Three topics of `lander_msgs`, on the ROS domain:
//! - `/evolve/workers` ([`EvaluationWorker`]): every worker announces itself each
//!   [`ANNOUNCE_EVERY`]: its name, its build (the hopswarm version and a digest of its
//!   executable, [`content_digest`]), its experiment (the SHA-256 of its base scenario as TOML,
//!   the kills and its terrain's mesh), its threads and how many evaluations it holds;
//! - `/evolve/requests` ([`EvaluationRequest`]): the searcher sends each evaluation (the design,
//!   the seed, the build and experiment it expects) to one worker of its own build and
//!   experiment, at most [`PER_THREAD`] per worker thread at a time; a worker of another build
//!   or experiment is refused and named;
//! - `/evolve/replies` ([`EvaluationReply`]): the worker's measurements, or why there are none.
//!
//! An evaluation is a pure function of the experiment and the request, run by the same code as
//! a local search ([`hopswarm_design::run_job`]); whichever worker answers, the search's files
//! are the bytes of the local run. A worker silent for [`LIVENESS`] is gone and its evaluations
//! go to the others; one held for [`RESEND_AFTER`] without an answer is sent again (the
//! first answer counts). Requests and replies are reliable and kept for late joiners
//! (transient local), so discovery's order loses none.

use crate::cli::WorkerArgs;
use crate::common::search_base;
use crate::fail::Failure;
use hopswarm_design::{run_job, DesignError, Evaluator, Job, Kills, Measurement};
use hopswarm_msgs::lander_msgs::{EvaluationReply, EvaluationRequest, EvaluationWorker};
use hopswarm_ros::QosDesc;
use hopswarm_scenario::Scenario;
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

pub const WORKERS_TOPIC: &str = "/evolve/workers";
pub const REQUESTS_TOPIC: &str = "/evolve/requests";
pub const REPLIES_TOPIC: &str = "/evolve/replies";
/// How often a worker announces itself.
pub const ANNOUNCE_EVERY: Duration = Duration::from_millis(500);
/// A worker not heard for this long is gone.
pub const LIVENESS: Duration = Duration::from_secs(5);
/// An evaluation held this long without an answer by a worker still heard is sent again.
pub const RESEND_AFTER: Duration = Duration::from_secs(600);
/// Evaluations in flight per worker thread (one running, one waiting).
pub const PER_THREAD: usize = 2;
const JOBS_QOS: QosDesc = QosDesc { reliable: true, transient_local: true, depth: 1024 };
const ANNOUNCE_QOS: QosDesc = QosDesc { reliable: true, transient_local: false, depth: 16 };
const POLL: Duration = Duration::from_millis(2);

fn sha256_hex(bytes: &[u8]) -> String {
    openssl::sha::sha256(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// This build: the hopswarm version and a digest of this executable (two builds of the same
/// source may round differently; only the same executable is trusted to give the same bits).
pub fn build_id() -> Result<String, Failure> {
    static ID: std::sync::OnceLock<Result<String, String>> = std::sync::OnceLock::new();
    ID.get_or_init(|| {
        let exe = std::env::current_exe().map_err(|e| format!("cannot find this executable: {e}"))?;
        let bytes = std::fs::read(&exe).map_err(|e| format!("{}: cannot read this executable: {e}", exe.display()))?;
        Ok(format!("{} {:016x}", env!("CARGO_PKG_VERSION"), content_digest(&bytes)))
    })
    .clone()
    .map_err(Failure::runtime_msg)
}

/// A 64-bit digest of `bytes` that tells executables apart cheaply (about 1 instruction per
/// byte; SHA-256 cost 30 and doubled a short search's instructions): FxHash's word step
/// (rotate, xor, multiply by an odd constant) over the 8-byte words, the length first and the
/// tail bytes last. Each step is a bijection of the state for a fixed word and of the word for a
/// fixed state, so a file that differs from another in one word always gets another digest;
/// files that differ in several collide with a chance of about 2^-64. Not a defence against
/// someone forging an executable (DDS Security is that).
pub fn content_digest(bytes: &[u8]) -> u64 {
    const K: u64 = 0x517c_c1b7_2722_0a95;
    let step = |h: u64, w: u64| (h.rotate_left(5) ^ w).wrapping_mul(K);
    let mut chunks = bytes.chunks_exact(8);
    let mut h = step(0, bytes.len() as u64);
    for c in &mut chunks {
        h = step(h, u64::from_le_bytes(c.try_into().expect("8 bytes")));
    }
    chunks.remainder().iter().fold(h, |h, &b| step(h, u64::from(b)))
}

/// The experiment's digest: the base scenario (as TOML, its model included), the kills and
/// the terrain's mesh (which a shape file's path alone does not pin down).
pub fn experiment_id(base: &Scenario, kills: Kills, mesh_hash: Option<u64>) -> String {
    let text = format!(
        "{}\nkill_fraction {:016x}\nkill_step {}\nmesh {mesh_hash:?}\n",
        base.to_toml(),
        kills.fraction.to_bits(),
        kills.step
    );
    sha256_hex(text.as_bytes())[..16].to_string()
}

fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname").map_or_else(|_| "host".to_string(), |h| h.trim().to_string())
}

fn measurement_of(r: &EvaluationReply) -> Measurement {
    Measurement {
        landers: r.landers,
        live: r.live,
        coverage: r.coverage,
        mean_degree: r.mean_degree,
        min_degree: r.min_degree,
        components: r.components,
        settle_steps: r.settle_steps,
        energy_j: r.energy_j,
        energy_per_lander_j: r.energy_per_lander_j,
        hops: r.hops,
        steps_run: r.steps_run,
        cut_short: r.cut_short,
    }
}

fn reply_to(q: &EvaluationRequest, worker: &str, result: Result<Measurement, (u8, String)>) -> EvaluationReply {
    let head =
        EvaluationReply { client: q.client.clone(), job: q.job, worker: worker.to_string(), ..Default::default() };
    match result {
        Ok(m) => EvaluationReply {
            status: EvaluationReply::STATUS_MEASURED,
            landers: m.landers,
            live: m.live,
            coverage: m.coverage,
            mean_degree: m.mean_degree,
            min_degree: m.min_degree,
            components: m.components,
            settle_steps: m.settle_steps,
            energy_j: m.energy_j,
            energy_per_lander_j: m.energy_per_lander_j,
            hops: m.hops,
            steps_run: m.steps_run,
            cut_short: m.cut_short,
            ..head
        },
        Err((status, error)) => EvaluationReply { status, error, ..head },
    }
}

fn job_of(q: &EvaluationRequest) -> Job {
    let design =
        hopswarm_design::Design { landers: q.landers, degree: q.required_degree, c_cov: q.c_cov, c_com: q.c_com };
    Job { design, seed: q.seed, whole: q.whole }
}

/// One evaluation the searcher waits for.
struct Pending {
    job: Job,
    result: Option<Result<Measurement, String>>,
    /// The worker holding it and since when.
    at: Option<(String, Instant)>,
}

/// A worker of the searcher's build and experiment.
struct Known {
    last_seen: Instant,
    threads: u32,
    /// Evaluations it says it has answered: fewer than before means it restarted under the same
    /// name, without what it held.
    served: u64,
    held: BTreeSet<u64>,
}

/// The searcher's bookkeeping, without middleware: which evaluation waits, which worker holds
/// which, who is gone. Time comes in as arguments.
pub struct Dispatch {
    build: String,
    experiment: String,
    domain: u16,
    wait: Duration,
    next: u64,
    queue: VecDeque<u64>,
    jobs: BTreeMap<u64, Pending>,
    workers: BTreeMap<String, Known>,
    refused: BTreeMap<String, String>,
    /// Since when evaluations wait with no worker to take them.
    stalled_since: Option<Instant>,
    failure: Option<String>,
    /// Evaluations answered, per worker.
    pub served: BTreeMap<String, u64>,
    /// Evaluations taken back from gone workers (or sent again).
    pub handed_over: u64,
}

impl Dispatch {
    pub fn new(build: String, experiment: String, domain: u16, wait: Duration) -> Dispatch {
        Dispatch {
            build,
            experiment,
            domain,
            wait,
            next: 0,
            queue: VecDeque::new(),
            jobs: BTreeMap::new(),
            workers: BTreeMap::new(),
            refused: BTreeMap::new(),
            stalled_since: None,
            failure: None,
            served: BTreeMap::new(),
            handed_over: 0,
        }
    }

    /// Queue `jobs`; their numbers.
    pub fn submit(&mut self, jobs: &[Job]) -> Vec<u64> {
        jobs.iter()
            .map(|&job| {
                let id = self.next;
                self.next += 1;
                self.jobs.insert(id, Pending { job, result: None, at: None });
                self.queue.push_back(id);
                id
            })
            .collect()
    }

    /// A worker's announcement; a line to warn with when it is refused (once per worker) or
    /// restarted.
    pub fn heard(&mut self, w: &EvaluationWorker, now: Instant) -> Option<String> {
        if let Some(k) = self.workers.get_mut(&w.worker) {
            k.last_seen = now;
            if w.served >= k.served {
                k.served = w.served;
                return None;
            }
            k.served = w.served;
            let back: Vec<u64> = std::mem::take(&mut k.held).into_iter().filter(|id| self.is_waiting(*id)).collect();
            self.take_back(&back);
            return Some(format!(
                "worker {} restarted: {} evaluation(s) it held go to the others",
                w.worker,
                back.len()
            ));
        }
        let why = if w.build != self.build {
            format!("runs build {} (this searcher: {})", w.build, self.build)
        } else if w.experiment != self.experiment {
            format!("serves experiment {} (this searcher: {})", w.experiment, self.experiment)
        } else {
            let known = Known { last_seen: now, threads: w.threads.max(1), served: w.served, held: BTreeSet::new() };
            self.workers.insert(w.worker.clone(), known);
            return None;
        };
        (!self.refused.contains_key(&w.worker)).then(|| {
            self.refused.insert(w.worker.clone(), why.clone());
            format!("worker {} {why}: refused (start it from the same executable with the same search flags)", w.worker)
        })
    }

    /// A reply to this searcher; a line to warn with, if any.
    pub fn answered(&mut self, r: &EvaluationReply) -> Option<String> {
        if let Some(k) = self.workers.get_mut(&r.worker) {
            k.held.remove(&r.job);
        }
        let p = self.jobs.get_mut(&r.job)?;
        if p.result.is_some() {
            return None;
        }
        if r.status == EvaluationReply::STATUS_REFUSED {
            // the worker changed under the same name: no more work for it, this job again
            self.workers.remove(&r.worker);
            self.refused.insert(r.worker.clone(), r.error.clone());
            p.at = None;
            self.queue.push_front(r.job);
            return Some(format!("worker {} refused an evaluation: {}", r.worker, r.error));
        }
        p.result = Some(if r.status == EvaluationReply::STATUS_MEASURED {
            Ok(measurement_of(r))
        } else {
            Err(format!("worker {}: {}", r.worker, r.error))
        });
        *self.served.entry(r.worker.clone()).or_default() += 1;
        None
    }

    /// Hand work to free workers, take it back from gone ones; the requests to send (worker,
    /// job number, job) and lines to warn with.
    pub fn tick(&mut self, now: Instant) -> (Vec<(String, u64, Job)>, Vec<String>) {
        let mut lines = Vec::new();
        let gone: Vec<String> =
            self.workers.iter().filter(|(_, k)| now - k.last_seen > LIVENESS).map(|(n, _)| n.clone()).collect();
        for name in gone {
            let k = self.workers.remove(&name).expect("listed");
            let back: Vec<u64> = k.held.into_iter().filter(|id| self.is_waiting(*id)).collect();
            lines.push(format!(
                "worker {name} silent for {} s: gone; {} evaluation(s) it held go to the others",
                LIVENESS.as_secs(),
                back.len()
            ));
            self.take_back(&back);
        }
        let late: Vec<u64> = self
            .jobs
            .iter()
            .filter(|(_, p)| p.result.is_none() && p.at.as_ref().is_some_and(|(_, t)| now - *t > RESEND_AFTER))
            .map(|(&id, _)| id)
            .collect();
        for id in &late {
            if let Some((w, _)) = self.jobs[id].at.clone() {
                if let Some(k) = self.workers.get_mut(&w) {
                    k.held.remove(id);
                }
            }
        }
        self.take_back(&late);
        let mut sends = Vec::new();
        while let Some(&id) = self.queue.front() {
            if self.jobs.get(&id).is_none_or(|p| p.result.is_some()) {
                self.queue.pop_front();
                continue;
            }
            // the least loaded worker (by evaluations per thread), ties by name
            let Some((name, k)) = self
                .workers
                .iter_mut()
                .filter(|(_, k)| k.held.len() < k.threads as usize * PER_THREAD)
                .min_by_key(|(_, k)| k.held.len() * 1000 / k.threads as usize)
            else {
                break;
            };
            self.queue.pop_front();
            k.held.insert(id);
            let p = self.jobs.get_mut(&id).expect("queued jobs are pending");
            p.at = Some((name.clone(), now));
            sends.push((name.clone(), id, p.job));
        }
        self.check_stall(now);
        (sends, lines)
    }

    fn is_waiting(&self, id: u64) -> bool {
        self.jobs.get(&id).is_some_and(|p| p.result.is_none())
    }

    fn take_back(&mut self, ids: &[u64]) {
        for &id in ids.iter().rev() {
            if let Some(p) = self.jobs.get_mut(&id) {
                p.at = None;
                self.queue.push_front(id);
                self.handed_over += 1;
            }
        }
    }

    /// Evaluations waiting with no worker for longer than the wait: the search fails.
    fn check_stall(&mut self, now: Instant) {
        let waiting = self.queue.iter().any(|id| self.is_waiting(*id));
        if !waiting || !self.workers.is_empty() {
            self.stalled_since = None;
            return;
        }
        let since = *self.stalled_since.get_or_insert(now);
        if now - since >= self.wait && self.failure.is_none() {
            let refused: Vec<String> = self.refused.iter().map(|(n, why)| format!("{n} {why}")).collect();
            self.failure = Some(format!(
                "no hopswarm worker of this build and experiment answered on ROS domain {} within {} s \
                 (start `hopswarm worker` with the same search flags on a host of the domain){}",
                self.domain,
                self.wait.as_secs_f64(),
                if refused.is_empty() { String::new() } else { format!("; refused: {}", refused.join("; ")) }
            ));
        }
    }

    /// The results of `ids` once all are in (and forgotten here), or the search's failure.
    pub fn collect(&mut self, ids: &[u64]) -> Option<Result<Vec<Result<Measurement, String>>, String>> {
        if let Some(f) = &self.failure {
            return Some(Err(f.clone()));
        }
        if ids.iter().any(|id| self.is_waiting(*id)) {
            return None;
        }
        Some(Ok(ids
            .iter()
            .map(|id| self.jobs.remove(id).and_then(|p| p.result).expect("every job submitted is answered once"))
            .collect()))
    }

    /// One line on who answered.
    pub fn report(&self) -> String {
        let per: Vec<String> = self.served.iter().map(|(n, k)| format!("{n} {k}")).collect();
        format!(
            "{} evaluation(s) by {} worker(s) ({}), {} handed over",
            self.served.values().sum::<u64>(),
            self.served.len(),
            per.join(", "),
            self.handed_over
        )
    }
}

type Shared = Arc<(Mutex<Dispatch>, Condvar)>;

fn lock(shared: &Shared) -> std::sync::MutexGuard<'_, Dispatch> {
    shared.0.lock().unwrap_or_else(|p| p.into_inner())
}

/// The searcher's evaluator over ROS 2: a thread of its own talks to the workers; callers
/// block until their batch is answered.
pub struct RosPool {
    shared: Shared,
    experiment: String,
    mesh_hash: Option<u64>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl RosPool {
    /// A pool for the experiment `base` with `kills` on `domain`, waiting at most `wait` for a
    /// worker whenever evaluations are queued.
    pub fn start(
        domain: u16,
        base: &Scenario,
        kills: Kills,
        mesh_hash: Option<u64>,
        wait: Duration,
    ) -> Result<RosPool, Failure> {
        let build = build_id()?;
        let experiment = experiment_id(base, kills, mesh_hash);
        let pid = std::process::id();
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let client = format!("{}-{pid}-{nanos}", host_name());
        let shared: Shared =
            Arc::new((Mutex::new(Dispatch::new(build.clone(), experiment.clone(), domain, wait)), Condvar::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (ready_tx, ready_rx) = mpsc::channel();
        let thread = {
            let (shared, stop) = (shared.clone(), stop.clone());
            let (build, experiment) = (build.clone(), experiment.clone());
            std::thread::spawn(move || {
                if let Err(e) = searcher_loop(domain, &client, &build, &experiment, &shared, &stop, &ready_tx) {
                    let mut d = lock(&shared);
                    d.failure.get_or_insert(format!("the workers' link on ROS domain {domain} failed: {e:#}"));
                    shared.1.notify_all();
                    let _ = ready_tx.send(Err(format!("{e:#}")));
                }
            })
        };
        match ready_rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(Failure::runtime_msg(e)),
            Err(_) => return Err(Failure::runtime_msg("the workers' link stopped before it started")),
        }
        hopswarm_ros::console::say(format_args!(
            "evaluations on hopswarm workers on ROS domain {domain} (build {build}, experiment {experiment})"
        ));
        Ok(RosPool { shared, experiment, mesh_hash, stop, thread: Some(thread) })
    }

    /// One line on who answered.
    pub fn report(&self) -> String {
        lock(&self.shared).report()
    }
}

impl Drop for RosPool {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Evaluator for RosPool {
    fn measure(
        &self,
        base: &Scenario,
        kills: Kills,
        jobs: &[Job],
    ) -> Result<Vec<Result<Measurement, DesignError>>, DesignError> {
        let experiment = experiment_id(base, kills, self.mesh_hash);
        if experiment != self.experiment {
            return Err(DesignError::Evaluator(format!(
                "the search asked for experiment {experiment}, but its workers serve {}",
                self.experiment
            )));
        }
        let mut d = lock(&self.shared);
        let ids = d.submit(jobs);
        loop {
            if let Some(done) = d.collect(&ids) {
                let results = done.map_err(DesignError::Evaluator)?;
                return Ok(results.into_iter().map(|r| r.map_err(DesignError::Evaluator)).collect());
            }
            d = self.shared.1.wait(d).unwrap_or_else(|p| p.into_inner());
        }
    }
}

/// The searcher's side of the topics, until `stop`.
fn searcher_loop(
    domain: u16,
    client: &str,
    build: &str,
    experiment: &str,
    shared: &Shared,
    stop: &AtomicBool,
    ready: &mpsc::Sender<Result<(), String>>,
) -> anyhow::Result<()> {
    let ctx = hopswarm_ros::context(domain, hopswarm_ros::Role::Tool)?;
    let mut node = hopswarm_ros::node(&ctx, "/", "hopswarm_evolve")?;
    let workers = hopswarm_ros::subscription::<EvaluationWorker>(&mut node, WORKERS_TOPIC, ANNOUNCE_QOS)?;
    let replies = hopswarm_ros::subscription::<EvaluationReply>(&mut node, REPLIES_TOPIC, JOBS_QOS)?;
    let requests = hopswarm_ros::publisher::<EvaluationRequest>(&mut node, REQUESTS_TOPIC, JOBS_QOS)?;
    let _ = ready.send(Ok(()));
    let mut rejected = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        let mut lines = Vec::new();
        let mut d = lock(shared);
        loop {
            match workers.take() {
                Ok(Some((w, _))) => lines.extend(d.heard(&w, now)),
                Ok(None) => break,
                Err(_) => rejected += 1,
            }
        }
        let mut answered = false;
        loop {
            match replies.take() {
                Ok(Some((r, _))) if r.client == client => {
                    lines.extend(d.answered(&r));
                    answered = true;
                }
                Ok(Some(_)) => {}
                Ok(None) => break,
                Err(_) => rejected += 1,
            }
        }
        let (sends, more) = d.tick(now);
        lines.extend(more);
        if answered || d.failure.is_some() {
            shared.1.notify_all();
        }
        drop(d);
        for (worker, job, j) in sends {
            let q = EvaluationRequest {
                client: client.to_string(),
                worker,
                job,
                build: build.to_string(),
                experiment: experiment.to_string(),
                seed: j.seed,
                whole: j.whole,
                landers: j.design.landers,
                required_degree: j.design.degree,
                c_cov: j.design.c_cov,
                c_com: j.design.c_com,
            };
            requests.publish(q).map_err(|e| anyhow::anyhow!("cannot publish on {REQUESTS_TOPIC}: {e:?}"))?;
        }
        for l in lines {
            tracing::warn!("{l}");
        }
        std::thread::sleep(POLL);
    }
    if rejected > 0 {
        tracing::warn!("{rejected} unreadable message(s) on {WORKERS_TOPIC} and {REPLIES_TOPIC} rejected");
    }
    Ok(())
}

/// `hopswarm worker`: serve evaluations of the experiment its search flags name until SIGINT
/// or SIGTERM.
pub fn command(a: WorkerArgs) -> Result<(), Failure> {
    let (base, _, terrain) = search_base(&a.search)?;
    let kills = crate::common::search_config(&a.search).kills();
    let experiment = experiment_id(&base, kills, terrain.mesh_hash());
    let build = build_id()?;
    let domain = hopswarm_ros::domain_id(a.domain).map_err(Failure::input)?;
    let threads = match a.search.threads {
        Some(0) => return Err(Failure::input("--threads 0: at least one thread is needed")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let name = a.name.clone().unwrap_or_else(|| format!("{}-{}", host_name(), std::process::id()));
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed)).map_err(Failure::runtime)?;
    }
    hopswarm_ros::console::say(format_args!(
        "worker {name}: serving experiment {experiment} ({} model, {} % killed at step {}) on ROS domain {domain} \
         with {threads} thread(s), build {build}",
        a.search.model,
        kills.fraction * 100.0,
        kills.step
    ));
    let me = Worker { name: &name, build: &build, experiment: &experiment, threads };
    let served = me.serve(domain, &base, kills, &terrain, &stop).map_err(Failure::runtime)?;
    hopswarm_ros::console::say(format_args!("worker {name}: stopped after {served} evaluation(s)"));
    Ok(())
}

struct Worker<'a> {
    name: &'a str,
    build: &'a str,
    experiment: &'a str,
    threads: usize,
}

impl Worker<'_> {
    /// Answer requests until `stop`; the evaluations answered.
    fn serve(
        &self,
        domain: u16,
        base: &Scenario,
        kills: Kills,
        terrain: &hopswarm_terrain_io::TerrainSource,
        stop: &AtomicBool,
    ) -> anyhow::Result<u64> {
        let ctx = hopswarm_ros::context(domain, hopswarm_ros::Role::Tool)?;
        let mut node = hopswarm_ros::node(&ctx, "/", "hopswarm_worker")?;
        let requests = hopswarm_ros::subscription::<EvaluationRequest>(&mut node, REQUESTS_TOPIC, JOBS_QOS)?;
        let replies = hopswarm_ros::publisher::<EvaluationReply>(&mut node, REPLIES_TOPIC, JOBS_QOS)?;
        let announce = hopswarm_ros::publisher::<EvaluationWorker>(&mut node, WORKERS_TOPIC, ANNOUNCE_QOS)?;
        let (job_tx, job_rx) = mpsc::channel::<EvaluationRequest>();
        let job_rx = Mutex::new(job_rx);
        let (done_tx, done_rx) = mpsc::channel::<EvaluationReply>();
        let factory = |s: &Scenario| terrain.world(s, "the evolution's base scenario");
        std::thread::scope(|scope| {
            for _ in 0..self.threads {
                let (job_rx, done_tx) = (&job_rx, done_tx.clone());
                scope.spawn(move || loop {
                    let next = job_rx.lock().unwrap_or_else(|p| p.into_inner()).recv();
                    let Ok(q) = next else { return };
                    // a panic is this worker's fault, not the design's: refuse, so that the
                    // searcher hands the evaluation on and stops using this worker
                    let run = std::panic::AssertUnwindSafe(|| run_job(base, kills, &job_of(&q), &factory));
                    let result = match std::panic::catch_unwind(run) {
                        Ok(r) => r.map_err(|e| (EvaluationReply::STATUS_FAILED, e.to_string())),
                        Err(_) => Err((
                            EvaluationReply::STATUS_REFUSED,
                            format!("worker {}: the evaluation panicked (see its log)", self.name),
                        )),
                    };
                    if done_tx.send(reply_to(&q, self.name, result)).is_err() {
                        return;
                    }
                });
            }
            drop(done_tx);
            let served = self.answer(&requests, &replies, &announce, &job_tx, &done_rx, stop);
            drop(job_tx);
            served
        })
    }

    /// The worker's loop: take requests, hand them to the threads, publish the answers and the
    /// announcements.
    fn answer(
        &self,
        requests: &ros2_client::Subscription<EvaluationRequest>,
        replies: &ros2_client::Publisher<EvaluationReply>,
        announce: &ros2_client::Publisher<EvaluationWorker>,
        job_tx: &mpsc::Sender<EvaluationRequest>,
        done_rx: &mpsc::Receiver<EvaluationReply>,
        stop: &AtomicBool,
    ) -> anyhow::Result<u64> {
        let (mut held, mut served, mut rejected) = (0u32, 0u64, 0u64);
        let mut clients = BTreeSet::new();
        let mut last_announce: Option<Instant> = None;
        let publish = |r: EvaluationReply| {
            replies.publish(r).map_err(|e| anyhow::anyhow!("cannot publish on {REPLIES_TOPIC}: {e:?}"))
        };
        while !stop.load(Ordering::Relaxed) {
            loop {
                let q = match requests.take() {
                    Ok(Some((q, _))) => q,
                    Ok(None) => break,
                    Err(_) => {
                        rejected += 1;
                        continue;
                    }
                };
                if q.worker != self.name {
                    continue;
                }
                if clients.insert(q.client.clone()) {
                    hopswarm_ros::console::say(format_args!("worker {}: first request from {}", self.name, q.client));
                }
                if q.build != self.build || q.experiment != self.experiment {
                    let why = format!(
                        "worker {} runs build {} and experiment {}, the request names build {} and experiment {}",
                        self.name, self.build, self.experiment, q.build, q.experiment
                    );
                    publish(reply_to(&q, self.name, Err((EvaluationReply::STATUS_REFUSED, why))))?;
                    continue;
                }
                held += 1;
                job_tx.send(q).map_err(|_| anyhow::anyhow!("the evaluation threads stopped"))?;
            }
            while let Ok(r) = done_rx.try_recv() {
                held -= 1;
                served += 1;
                publish(r)?;
            }
            if last_announce.is_none_or(|t| t.elapsed() >= ANNOUNCE_EVERY) {
                last_announce = Some(Instant::now());
                let w = EvaluationWorker {
                    worker: self.name.to_string(),
                    build: self.build.to_string(),
                    experiment: self.experiment.to_string(),
                    threads: self.threads as u32,
                    busy: held,
                    served,
                };
                announce.publish(w).map_err(|e| anyhow::anyhow!("cannot publish on {WORKERS_TOPIC}: {e:?}"))?;
            }
            std::thread::sleep(POLL);
        }
        if rejected > 0 {
            tracing::warn!("worker {}: {rejected} unreadable request(s) rejected", self.name);
        }
        Ok(served)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hopswarm_design::Design;

    fn announce(name: &str, build: &str, experiment: &str) -> EvaluationWorker {
        EvaluationWorker {
            worker: name.into(),
            build: build.into(),
            experiment: experiment.into(),
            threads: 1,
            ..Default::default()
        }
    }

    fn job(seed: u64) -> Job {
        Job { design: Design { landers: 40, degree: 3, c_cov: 1.0, c_com: 0.05 }, seed, whole: false }
    }

    fn measured(to: &str, job: u64) -> EvaluationReply {
        EvaluationReply {
            job,
            worker: to.into(),
            status: EvaluationReply::STATUS_MEASURED,
            landers: 40,
            ..Default::default()
        }
    }

    #[test]
    fn work_goes_to_workers_of_the_same_build_and_experiment_and_back_from_gone_ones() {
        let t0 = Instant::now();
        let mut d = Dispatch::new("b".into(), "e".into(), 7, Duration::from_secs(30));
        let ids = d.submit(&[job(1), job(2), job(3), job(4), job(5)]);
        assert!(d.heard(&announce("w1", "b", "e"), t0).is_none());
        let refusal = d.heard(&announce("w2", "other", "e"), t0).expect("another build is refused");
        assert!(refusal.contains("w2") && refusal.contains("other"), "{refusal}");
        assert!(d.heard(&announce("w2", "other", "e"), t0).is_none(), "refused once");
        assert!(d.heard(&announce("w3", "b", "e2"), t0).unwrap().contains("experiment e2"));
        // w1 takes PER_THREAD evaluations; nobody else may
        let (sends, _) = d.tick(t0);
        assert_eq!(sends.iter().map(|s| (s.0.as_str(), s.1)).collect::<Vec<_>>(), [("w1", ids[0]), ("w1", ids[1])]);
        assert!(d.heard(&announce("w4", "b", "e"), t0).is_none());
        let (sends, _) = d.tick(t0);
        assert_eq!(sends.iter().map(|s| (s.0.as_str(), s.1)).collect::<Vec<_>>(), [("w4", ids[2]), ("w4", ids[3])]);
        assert!(d.answered(&measured("w1", ids[0])).is_none());
        // w4 falls silent: what it held goes to w1, which keeps announcing
        let later = t0 + LIVENESS + Duration::from_millis(1);
        d.heard(&announce("w1", "b", "e"), later);
        let (sends, lines) = d.tick(later);
        assert!(lines.iter().any(|l| l.contains("w4") && l.contains("2 evaluation(s)")), "{lines:?}");
        assert_eq!(sends.iter().map(|s| s.1).collect::<Vec<_>>(), [ids[2]]);
        assert_eq!(d.handed_over, 2);
        // a late answer of the gone worker still counts once
        assert!(d.answered(&measured("w4", ids[3])).is_none());
        assert!(d.answered(&measured("w4", ids[3])).is_none());
        assert_eq!(d.served["w4"], 1);
        for id in [ids[1], ids[2]] {
            d.answered(&measured("w1", id));
        }
        assert!(d.collect(&ids).is_none(), "one evaluation still waits");
        d.tick(later);
        d.answered(&measured("w1", ids[4]));
        let results = d.collect(&ids).expect("all in").expect("no failure");
        assert_eq!(results.len(), 5);
        assert!(results.iter().all(|r| r.as_ref().is_ok_and(|m| m.landers == 40)));
    }

    #[test]
    fn a_worker_restarted_under_its_name_gives_back_what_it_held() {
        let t0 = Instant::now();
        let mut d = Dispatch::new("b".into(), "e".into(), 7, Duration::from_secs(30));
        let ids = d.submit(&[job(1), job(2)]);
        let mut w = announce("w", "b", "e");
        w.served = 9;
        d.heard(&w, t0);
        assert_eq!(d.tick(t0).0.len(), 2);
        w.served = 0;
        let line = d.heard(&w, t0).expect("a restart is said");
        assert!(line.contains("w restarted: 2 evaluation(s)"), "{line}");
        assert_eq!(d.tick(t0).0.iter().map(|s| s.1).collect::<Vec<_>>(), ids);
    }

    #[test]
    fn evaluations_with_no_worker_fail_the_search_after_the_wait_naming_the_domain_and_the_refused() {
        let t0 = Instant::now();
        let mut d = Dispatch::new("b".into(), "e".into(), 42, Duration::from_secs(3));
        let ids = d.submit(&[job(1)]);
        d.heard(&announce("old", "a", "e"), t0);
        d.tick(t0);
        assert!(d.collect(&ids).is_none());
        d.tick(t0 + Duration::from_secs(2));
        assert!(d.collect(&ids).is_none(), "still within the wait");
        d.tick(t0 + Duration::from_secs(3));
        let e = d.collect(&ids).unwrap().unwrap_err();
        assert!(e.contains("ROS domain 42") && e.contains("within 3 s") && e.contains("old runs build a"), "{e}");
    }

    #[test]
    fn the_executable_digest_changes_with_any_one_byte_and_with_the_length() {
        let base: Vec<u8> = (0..1001u32).map(|i| (i * 7 % 251) as u8).collect();
        let d = content_digest(&base);
        for i in [0, 7, 8, 500, 999, 1000] {
            let mut other = base.clone();
            other[i] ^= 1;
            assert_ne!(content_digest(&other), d, "byte {i}");
        }
        let mut longer = base.clone();
        longer.push(0);
        assert_ne!(content_digest(&longer), d);
        assert_eq!(content_digest(&base), d);
    }

    #[test]
    fn a_measurement_crosses_the_wire_bit_for_bit() {
        let m = Measurement {
            landers: 65,
            live: 59,
            coverage: 0.1 + 0.2,
            mean_degree: std::f64::consts::PI,
            min_degree: 2,
            components: 1,
            settle_steps: 91,
            energy_j: 1e-300,
            energy_per_lander_j: f64::MIN_POSITIVE,
            hops: u64::MAX,
            steps_run: 11_999,
            cut_short: true,
        };
        let q = EvaluationRequest { client: "c".into(), job: 3, ..Default::default() };
        let bytes = hopswarm_msgs::encode(&reply_to(&q, "w", Ok(m)));
        let back: EvaluationReply = hopswarm_msgs::decode(&bytes).unwrap();
        assert_eq!(measurement_of(&back), m);
        assert_eq!((back.client.as_str(), back.job, back.worker.as_str()), ("c", 3, "w"));
    }
}
