//! The simulation thread of one variant: it owns a [`Simulation`], steps it while the window
//! lets it, and publishes snapshots into its [`Mailbox`] whenever the window has taken the
//! last one (so copying the particles never outpaces drawing them).
//!
//! Variants share one clock ([`Clock`]), so split views show the same moment: stepping
//! freely, a variant that is ahead in simulated time waits for the others; asked for steps,
//! the first variant takes them and the others step until they reach its time.

use super::reach::{self, Reach};
use super::snapshot::{Figures, Mailbox, PhaseMs, RunState, Snapshot};
use spherode_core::pipeline::{apply_overrides, validate_physics, validate_stages};
use spherode_core::{Particles, Pipeline, Registry, StepStats};
use spherode_run::Simulation;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, TryRecvError};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// What the window asks of a simulation thread; every command carries an id that comes back
/// as [`Snapshot::served`] once it is done.
#[derive(Debug, Clone)]
pub enum Command {
    /// Step freely.
    Play,
    /// Stop stepping.
    Pause,
    /// Advance the shared clock by this many steps of the first variant (the others step
    /// until they reach its time), also while paused, then publish.
    Steps(u64),
    /// Start again from t = 0.
    Restart,
    /// Apply `key=value` overrides: a new solver from the current world, or a restart when
    /// the world itself changes ([`reach`]).
    Set(Vec<String>),
    /// End the thread.
    Quit,
}

/// The variants' shared clock.
pub struct Clock {
    /// The simulated time of every variant stepping freely (f64 bits; +∞ for one that is
    /// not, so it holds nobody back).
    times: Vec<AtomicU64>,
    /// The first variant's time after the last [`Command::Steps`] it finished, by command id.
    lead: Mutex<Lead>,
    led: Condvar,
}

#[derive(Clone, Copy)]
struct Lead {
    id: u64,
    time: f64,
    /// The first variant's thread has ended; nobody waits for it any more.
    closed: bool,
}

impl Clock {
    /// A clock for `n` variants.
    pub fn new(n: usize) -> Clock {
        Clock {
            times: (0..n)
                .map(|_| AtomicU64::new(f64::INFINITY.to_bits()))
                .collect(),
            lead: Mutex::new(Lead {
                id: 0,
                time: 0.0,
                closed: false,
            }),
            led: Condvar::new(),
        }
    }

    fn set_lead(&self, id: u64, time: f64, closed: bool) {
        if let Ok(mut l) = self.lead.lock() {
            *l = Lead {
                id: id.max(l.id),
                time,
                closed: closed || l.closed,
            };
        }
        self.led.notify_all();
    }

    /// The first variant's time once it has finished command `id`; `None` if it never will.
    fn wait_lead(&self, id: u64) -> Option<f64> {
        let guard = self.lead.lock().ok()?;
        let l = self
            .led
            .wait_while(guard, |l| l.id < id && !l.closed)
            .ok()?;
        (l.id >= id).then_some(l.time)
    }

    fn set(&self, i: usize, t: f64) {
        self.times[i].store(t.to_bits(), Ordering::SeqCst);
    }

    /// True when variant `i` at time `t` is ahead of some other variant.
    fn ahead(&self, i: usize, t: f64) -> bool {
        self.times
            .iter()
            .enumerate()
            .any(|(j, a)| j != i && f64::from_bits(a.load(Ordering::SeqCst)) < t)
    }
}

/// Runs variant `index` of `pipeline` until [`Command::Quit`] (or the window hangs up); the
/// solver's parallel work runs on `pool`, which every variant shares.
#[allow(clippy::too_many_arguments)]
pub fn run(
    index: usize,
    pipeline: Pipeline,
    reg: &Registry,
    pool: &rayon::ThreadPool,
    commands: Receiver<(u64, Command)>,
    mailbox: &Mailbox,
    clock: &Clock,
    playing: bool,
) {
    let mut w = Worker {
        index,
        reg,
        pool,
        mailbox,
        clock,
        pipeline: pipeline.clone(),
        sim: None,
        template: None,
        play: playing,
        state: if playing {
            RunState::Running
        } else {
            RunState::Paused
        },
        notice: None,
        served: 0,
        last: StepStats::default(),
        since: (0, spherode_core::PhaseTimes::default()),
        ms: PhaseMs::default(),
    };
    let _farewell = Farewell {
        index,
        clock,
        mailbox,
    };
    w.restart(pipeline);
    w.publish();
    loop {
        let stepping = w.state == RunState::Running;
        let t = if stepping { w.time() } else { f64::INFINITY };
        w.clock.set(index, t);
        let next = if !stepping {
            match commands.recv() {
                Ok(c) => Some(c),
                Err(_) => break,
            }
        } else if w.clock.ahead(index, t) {
            // Another variant is behind: wait for it (or for the window).
            match commands.recv_timeout(Duration::from_millis(2)) {
                Ok(c) => Some(c),
                Err(RecvTimeoutError::Timeout) => continue,
                Err(RecvTimeoutError::Disconnected) => break,
            }
        } else {
            match commands.try_recv() {
                Ok(c) => Some(c),
                Err(TryRecvError::Empty) => None,
                Err(TryRecvError::Disconnected) => break,
            }
        };
        match next {
            Some((_, Command::Quit)) => break,
            Some((id, cmd)) => {
                w.handle(id, cmd);
                w.served = id;
                w.publish();
            }
            None => {
                let stepped = w.step_once();
                if !stepped || w.mailbox.is_empty() {
                    w.publish();
                }
            }
        }
    }
}

/// Whatever ends a simulation thread (its loop, or a bug unwinding through it), nobody is
/// left waiting for it: its clock entry stops holding others back, the followers stop
/// waiting for a leader, and a scripted window stops waiting for its snapshots.
struct Farewell<'a> {
    index: usize,
    clock: &'a Clock,
    mailbox: &'a Mailbox,
}

impl Drop for Farewell<'_> {
    fn drop(&mut self) {
        self.clock.set(self.index, f64::INFINITY);
        if self.index == 0 {
            self.clock.set_lead(0, 0.0, true);
        }
        self.mailbox.close();
    }
}

struct Worker<'a> {
    index: usize,
    reg: &'a Registry,
    pool: &'a rayon::ThreadPool,
    mailbox: &'a Mailbox,
    clock: &'a Clock,
    /// The pipeline of the current run (with every `:set` so far).
    pipeline: Pipeline,
    sim: Option<Simulation>,
    /// For a solver that keeps its particles on a device: the world as it was uploaded
    /// (phases, normals), shared by every snapshot of this run, so publishing copies nothing.
    template: Option<Arc<Particles>>,
    /// Whether the window wants free stepping (space), whatever the run's state now.
    play: bool,
    state: RunState,
    notice: Option<String>,
    served: u64,
    last: StepStats,
    /// Steps and phase times since the last snapshot.
    since: (u64, spherode_core::PhaseTimes),
    ms: PhaseMs,
}

impl Worker<'_> {
    fn time(&self) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.world.time)
    }

    /// A fresh run of `p`; on failure the old run (if any) is dropped and the error shown.
    fn restart(&mut self, p: Pipeline) {
        self.sim = None;
        self.template = None;
        self.last = StepStats::default();
        let reg = self.reg;
        match self
            .pool
            .install(|| Simulation::without_outputs(p.clone(), reg))
        {
            Ok(sim) => {
                self.sim = Some(sim);
                self.pipeline = p;
                self.state = self.resumed();
            }
            Err(e) => self.fail(format!(
                "building the run: {}",
                crate::exit::message(&anyhow::Error::from(e))
            )),
        }
    }

    /// The state a run that can step again takes: what the window last asked for.
    fn resumed(&self) -> RunState {
        if self.play {
            RunState::Running
        } else {
            RunState::Paused
        }
    }

    fn fail(&mut self, msg: String) {
        self.state = RunState::Failed(msg);
    }

    /// One step, or the state that says why not.
    fn step_once(&mut self) -> bool {
        let Some(sim) = &mut self.sim else {
            return false;
        };
        if !sim.running() {
            self.state = RunState::Finished;
            return false;
        }
        match self.pool.install(|| sim.step()) {
            Ok(stats) => {
                self.since.0 += 1;
                self.since.1.accumulate(&stats.times);
                self.last = stats;
                if self.state == RunState::Running {
                    self.clock.set(self.index, sim.world.time);
                }
                true
            }
            Err(e) => {
                let msg = crate::exit::message(&anyhow::Error::from(e));
                self.fail(msg);
                false
            }
        }
    }

    fn handle(&mut self, id: u64, cmd: Command) {
        match cmd {
            Command::Play => {
                self.play = true;
                if self.state == RunState::Paused {
                    self.state = RunState::Running;
                }
            }
            Command::Pause => {
                self.play = false;
                if self.state == RunState::Running {
                    self.state = RunState::Paused;
                }
            }
            Command::Steps(n) if self.index == 0 => {
                for _ in 0..n {
                    if !self.step_once() {
                        break;
                    }
                }
                self.clock.set_lead(id, self.time(), false);
            }
            Command::Steps(_) => {
                if let Some(t) = self.clock.wait_lead(id) {
                    while self.time() < t && self.step_once() {}
                }
            }
            Command::Restart => {
                let p = self.pipeline.clone();
                self.restart(p);
                self.notice = Some("restarted".into());
            }
            Command::Set(sets) => self.set(&sets),
            Command::Quit => {}
        }
    }

    fn set(&mut self, sets: &[String]) {
        let what = sets.join(" ");
        let checked = reach::of_sets(sets).and_then(|r| {
            let p = apply_overrides(&self.pipeline, sets)?;
            validate_stages(&p, self.reg)?;
            validate_physics(&p)?;
            Ok((r, p))
        });
        let (reach, p) = match checked {
            Ok(x) => x,
            Err(e) => {
                self.notice = Some(format!("{what}: {}", crate::exit::message(&e)));
                return;
            }
        };
        let at_start = self.sim.as_ref().is_none_or(|s| s.world.step == 0);
        match reach {
            Reach::View | Reach::Schedule => {
                if let Some(sim) = &mut self.sim {
                    sim.pipeline = p.clone();
                }
                self.pipeline = p;
                if self.state == RunState::Finished {
                    self.state = self.resumed();
                }
                self.notice = Some(format!("{what}: applied"));
            }
            Reach::Solver if !at_start => {
                let rebuilt = self
                    .sim
                    .as_mut()
                    .ok_or_else(|| anyhow::anyhow!("no run to rebuild"))
                    .and_then(|sim| Ok(sim.checkpoint()?))
                    .and_then(|c| {
                        let (reg, pool) = (self.reg, self.pool);
                        let resumed =
                            pool.install(|| Simulation::resume_without_outputs(p.clone(), reg, c));
                        Ok(resumed?)
                    });
                match rebuilt {
                    Ok(sim) => {
                        let t = sim.world.time;
                        self.sim = Some(sim);
                        self.template = None;
                        self.pipeline = p;
                        self.notice = Some(format!("{what}: solver rebuilt at t = {t:.4} s"));
                    }
                    Err(e) => {
                        self.notice =
                            Some(format!("{what}: not applied: {}", crate::exit::message(&e)));
                    }
                }
            }
            Reach::Solver | Reach::World => {
                self.restart(p);
                self.notice = Some(if reach == Reach::World {
                    format!("{what}: needs a new world, the run restarted")
                } else {
                    format!("{what}: applied from t = 0")
                });
            }
        }
    }

    fn publish(&mut self) {
        // A solver on a device lends its buffers, and the painter draws from them there;
        // any other state is copied (a device without a handle is synced first).
        let device = self.sim.as_ref().and_then(Simulation::device_particles);
        if device.is_none() {
            if let Some(Err(e)) = self.sim.as_mut().map(Simulation::sync) {
                self.fail(crate::exit::message(&anyhow::Error::from(e)));
            }
        }
        let (particles, spacing, mut figures) = match &self.sim {
            Some(sim) => {
                let p = &sim.world.particles;
                let mut f = Figures::count(p, &self.last);
                f.time = sim.world.time;
                f.steps = sim.world.step;
                let particles = match &device {
                    Some(_) => self
                        .template
                        .get_or_insert_with(|| Arc::new(p.clone()))
                        .clone(),
                    None => Arc::new(p.clone()),
                };
                (particles, sim.pipeline.scene.spacing, f)
            }
            None => (
                Arc::new(Particles::default()),
                self.pipeline.scene.spacing,
                Figures::default(),
            ),
        };
        if self.since.0 > 0 {
            self.ms = PhaseMs::mean(&self.since.1, self.since.0);
            self.since = (0, spherode_core::PhaseTimes::default());
        }
        figures.ms = self.ms;
        self.mailbox.deliver(Snapshot {
            particles,
            device,
            spacing,
            figures,
            state: self.state.clone(),
            notice: self.notice.clone(),
            served: self.served,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_holds_back_only_the_variant_ahead() {
        let c = Clock::new(3);
        assert!(!c.ahead(0, 5.0), "nobody is stepping freely");
        c.set(0, 1.0);
        c.set(1, 2.0);
        assert!(c.ahead(1, 2.0));
        assert!(!c.ahead(0, 1.0));
        c.set(0, f64::INFINITY);
        assert!(!c.ahead(1, 2.0), "a paused variant holds nobody back");
    }

    #[test]
    fn followers_get_the_leaders_time_or_are_released() {
        let c = Clock::new(2);
        c.set_lead(3, 0.25, false);
        assert_eq!(c.wait_lead(3), Some(0.25));
        assert_eq!(
            c.wait_lead(2),
            Some(0.25),
            "a later answer serves an earlier ask"
        );
        c.set_lead(0, 0.0, true);
        assert_eq!(c.wait_lead(9), None, "a gone leader answers nothing");
    }
}
