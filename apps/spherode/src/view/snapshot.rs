//! What a simulation thread hands the window: a copy of the particles and the live figures,
//! through a one-slot mailbox that the window empties and the thread refills.

use serde::Serialize;
use spherode_core::{Particles, Phase, PhaseTimes, StepStats};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// Whether a run is stepping.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Stepping freely.
    Running,
    /// Waiting for the window (paused, or stepping only what it grants).
    Paused,
    /// At the pipeline's end (`run.duration` or `run.max_steps`).
    Finished,
    /// Stopped by an error (a blow-up, a failed rebuild); the message says which.
    Failed(String),
}

/// The figures the overlay shows for one variant.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Figures {
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// The last step's dt (s).
    pub dt: f32,
    /// Mean milliseconds per step, per phase, over the steps since the last snapshot.
    pub ms: PhaseMs,
    /// Particles per phase.
    pub fluid: usize,
    /// Solid particles.
    pub solid: usize,
    /// Sediment particles.
    pub sediment: usize,
    /// Wall particles.
    pub boundary: usize,
    /// The last step's pressure-solver iterations (density solve; 0 for WCSPH).
    pub pressure_iterations: u32,
    /// The last step's divergence-solve iterations (0 for WCSPH).
    pub divergence_iterations: u32,
    /// The last step's mean |ρ − ρ0| / ρ0 over fluid particles.
    pub density_error: f32,
}

/// Milliseconds per step by phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PhaseMs {
    /// Neighbor search.
    pub neighbors: f64,
    /// Density and EOS.
    pub density: f64,
    /// Forces.
    pub forces: f64,
    /// An implicit pressure solve.
    pub pressure: f64,
    /// Integration.
    pub integrate: f64,
    /// Erosion.
    pub erosion: f64,
    /// All phases.
    pub total: f64,
}

impl PhaseMs {
    /// The mean per step of `times` summed over `steps` steps.
    pub fn mean(times: &PhaseTimes, steps: u64) -> PhaseMs {
        let n = steps.max(1) as f64;
        PhaseMs {
            neighbors: times.neighbors / n,
            density: times.density / n,
            forces: times.forces / n,
            pressure: times.pressure / n,
            integrate: times.integrate / n,
            erosion: times.erosion / n,
            total: times.total() / n,
        }
    }
}

impl Figures {
    /// Counts per phase of `p`, with the last step's solver figures.
    pub fn count(p: &Particles, last: &StepStats) -> Figures {
        Figures {
            fluid: p.count(Phase::Fluid),
            solid: p.count(Phase::Solid),
            sediment: p.count(Phase::Sediment),
            boundary: p.count(Phase::Boundary),
            dt: last.dt,
            pressure_iterations: last.pressure_iterations,
            divergence_iterations: last.divergence_iterations,
            density_error: last.density_error,
            ..Figures::default()
        }
    }
}

/// One published state of a variant.
#[derive(Clone)]
pub struct Snapshot {
    /// The particles as of [`Figures::steps`] (empty while the first world is built). With
    /// [`device`](Self::device) set, the world as uploaded (phases and normals hold; the
    /// moving state is on the device).
    pub particles: Arc<Particles>,
    /// The solver's handle on the particles it keeps on a device
    /// (`spherode_gpu::sph::DeviceParticles`): the painter draws from it there.
    pub device: Option<Arc<dyn std::any::Any + Send + Sync>>,
    /// The particle spacing (splat size).
    pub spacing: f32,
    /// The figures.
    pub figures: Figures,
    /// Whether the run is stepping.
    pub state: RunState,
    /// The last thing that happened to the run (a restart, a rebuilt solver, an error in a
    /// `:set`), for the overlay.
    pub notice: Option<String>,
    /// The id of the last command the thread finished, so a scripted window can wait for it.
    pub served: u64,
}

/// The one-slot mailbox between a simulation thread and the window.
pub struct Mailbox {
    slot: Mutex<Option<Arc<Snapshot>>>,
    /// The id of the latest snapshot's `served`, kept after the slot is emptied; `u64::MAX`
    /// once the thread has ended (nothing more will come).
    served: Mutex<u64>,
    ready: Condvar,
    wake: Box<dyn Fn() + Send + Sync>,
}

impl Mailbox {
    /// A mailbox that calls `wake` (which wakes the window's event loop) on every delivery.
    pub fn new(wake: Box<dyn Fn() + Send + Sync>) -> Mailbox {
        Mailbox {
            slot: Mutex::new(None),
            served: Mutex::new(0),
            ready: Condvar::new(),
            wake,
        }
    }

    /// True when the window has taken the last snapshot (so a new one is worth copying).
    pub fn is_empty(&self) -> bool {
        self.slot.lock().map(|s| s.is_none()).unwrap_or(true)
    }

    /// Puts `snap` in the slot (replacing any the window has not taken) and wakes the window.
    pub fn deliver(&self, snap: Snapshot) {
        let served = snap.served;
        if self.served.lock().is_ok_and(|s| *s == u64::MAX) {
            return;
        }
        if let Ok(mut s) = self.slot.lock() {
            *s = Some(Arc::new(snap));
        }
        if let Ok(mut s) = self.served.lock() {
            *s = served;
        }
        self.ready.notify_all();
        (self.wake)();
    }

    /// Marks the thread as gone, so [`wait_served`](Self::wait_served) stops waiting.
    pub fn close(&self) {
        if let Ok(mut s) = self.served.lock() {
            *s = u64::MAX;
        }
        self.ready.notify_all();
    }

    /// Takes the latest snapshot, if a new one arrived.
    pub fn take(&self) -> Option<Arc<Snapshot>> {
        self.slot.lock().ok().and_then(|mut s| s.take())
    }

    /// Blocks until a snapshot serving command `id` (or a later one) was delivered; false
    /// after `timeout`.
    pub fn wait_served(&self, id: u64, timeout: Duration) -> bool {
        let Ok(guard) = self.served.lock() else {
            return false;
        };
        match self.ready.wait_timeout_while(guard, timeout, |s| *s < id) {
            Ok((_, t)) => !t.timed_out(),
            Err(_) => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn snap(served: u64) -> Snapshot {
        Snapshot {
            particles: Arc::new(Particles::default()),
            device: None,
            spacing: 0.1,
            figures: Figures::default(),
            state: RunState::Paused,
            notice: None,
            served,
        }
    }

    #[test]
    fn the_mailbox_keeps_the_latest_wakes_and_answers_waits() {
        let wakes = Arc::new(AtomicUsize::new(0));
        let w = wakes.clone();
        let m = Mailbox::new(Box::new(move || {
            w.fetch_add(1, Ordering::SeqCst);
        }));
        assert!(m.is_empty() && m.take().is_none());
        m.deliver(snap(1));
        m.deliver(snap(2));
        assert_eq!(wakes.load(Ordering::SeqCst), 2);
        assert_eq!(m.take().map(|s| s.served), Some(2), "the latest wins");
        assert!(m.is_empty());
        assert!(m.wait_served(2, Duration::from_millis(1)));
        assert!(!m.wait_served(3, Duration::from_millis(5)), "times out");
        m.close();
        assert!(
            m.wait_served(3, Duration::from_millis(1)),
            "a closed box waits no more"
        );
        m.deliver(snap(4));
        assert!(m.take().is_none(), "nothing arrives after close");
    }
}
