//! The live viewer's painter thread: it renders frames while the window thread keeps handling
//! input, so the window stays responsive however long a frame takes to draw (a software
//! adapter at millions of particles takes seconds).
//!
//! At most one frame is in flight. The window asks for a frame when something changed and
//! the painter is idle; what changes while it paints is folded into the next request, so
//! requests never queue up behind a slow renderer and the picture is never more than one
//! frame behind the input.

use super::frame::{compose, FrameJob, Painted, Renderers};
use super::screenshot;
use super::surface::Presenter;
use spherode_core::Registry;
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
use std::thread::Scope;

/// What the window thread sends the painter.
enum Message {
    /// Present frames on this surface from now on.
    Attach(Presenter),
    /// Draw (and present) this frame.
    Paint(Box<FrameJob>),
}

/// The window thread's handle on the painter.
pub struct Painter {
    jobs: Option<Sender<Message>>,
    done: Receiver<anyhow::Result<Painted>>,
    /// The id of the frame being painted.
    in_flight: Option<u64>,
}

impl Painter {
    /// Starts the painter in `scope` (it borrows the registry for its renderers); `wake` is
    /// called after every frame so the window's event loop picks it up.
    pub fn spawn<'scope, 'env: 'scope>(
        scope: &'scope Scope<'scope, 'env>,
        reg: &'env Registry,
        wake: Box<dyn Fn() + Send + 'env>,
    ) -> Painter {
        let (jobs, inbox) = mpsc::channel::<Message>();
        let (outbox, done) = mpsc::channel();
        std::thread::Builder::new()
            .name("spherode-painter".into())
            .spawn_scoped(scope, move || {
                let mut renderers = Renderers::new(reg);
                let mut presenter: Option<Presenter> = None;
                while let Ok(msg) = inbox.recv() {
                    let job = match msg {
                        Message::Attach(p) => {
                            presenter = Some(p);
                            continue;
                        }
                        Message::Paint(job) => job,
                    };
                    let painted = paint(&job, &mut renderers, presenter.as_mut());
                    if outbox.send(painted).is_err() {
                        break;
                    }
                    wake();
                }
            })
            .expect("spawning the painter thread");
        Painter {
            jobs: Some(jobs),
            done,
            in_flight: None,
        }
    }

    /// Hands the window's surface to the painter, which presents every frame from now on.
    pub fn attach(&mut self, presenter: Presenter) -> anyhow::Result<()> {
        self.send(Message::Attach(presenter))
    }

    fn send(&self, msg: Message) -> anyhow::Result<()> {
        self.jobs
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("the painter has stopped"))?
            .send(msg)
            .map_err(|_| anyhow::anyhow!("the painter thread has ended"))
    }

    /// True while a frame is being painted.
    pub fn busy(&self) -> bool {
        self.in_flight.is_some()
    }

    /// Hands `job` to the painter; false (and nothing sent) while another frame is in flight.
    pub fn submit(&mut self, job: FrameJob) -> anyhow::Result<bool> {
        if self.busy() {
            return Ok(false);
        }
        let id = job.id;
        self.send(Message::Paint(Box::new(job)))?;
        self.in_flight = Some(id);
        Ok(true)
    }

    /// The finished frame, if the one in flight is done (never blocks).
    pub fn poll(&mut self) -> Option<anyhow::Result<Painted>> {
        self.in_flight?;
        match self.done.try_recv() {
            Ok(p) => {
                let asked = self.in_flight.take();
                Some(p.and_then(|p| match asked {
                    Some(id) if id == p.id => Ok(p),
                    _ => Err(anyhow::anyhow!(
                        "the painter answered frame {} for frame {asked:?}",
                        p.id
                    )),
                }))
            }
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => {
                self.in_flight = None;
                Some(Err(anyhow::anyhow!("the painter thread has ended")))
            }
        }
    }

    /// Paints `job` and waits for it (scripted mode, where every frame must be drawn in
    /// order); a frame already in flight is finished and dropped first.
    pub fn paint_now(&mut self, job: FrameJob) -> anyhow::Result<Painted> {
        if self.busy() {
            let _ = self.done.recv();
            self.in_flight = None;
        }
        self.submit(job)?;
        self.in_flight = None;
        self.done
            .recv()
            .map_err(|_| anyhow::anyhow!("the painter thread has ended"))?
    }

    /// Lets the painter thread end (after the frame in flight).
    pub fn close(&mut self) {
        self.jobs = None;
    }
}

/// Draws `job`, presents it on `presenter` (resized to the job first when the window has
/// changed size) and writes the screenshot it asks for; `paint_ms` covers all of it.
fn paint(
    job: &FrameJob,
    renderers: &mut Renderers,
    presenter: Option<&mut Presenter>,
) -> anyhow::Result<Painted> {
    let started = std::time::Instant::now();
    let mut painted = compose(job, renderers)?;
    if let Some(p) = presenter {
        if p.size() != (job.width, job.height) {
            p.resize(job.width, job.height);
        }
        painted.presented = p.present(&painted.image)?;
    }
    painted.paint_ms = started.elapsed().as_secs_f64() * 1e3;
    if let Some(path) = &job.screenshot {
        screenshot::save(path, &painted.image, &painted.sidecar)?;
        painted.saved = Some(path.clone());
    }
    Ok(painted)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::frame::ViewJob;
    use crate::view::orbit::Orbit;
    use crate::view::snapshot::{Figures, RunState, Snapshot};
    use spherode_core::pipeline::{RenderSettings, StageSpec};
    use spherode_core::{Aabb, Particles, Phase, Vec3, Vec3A};
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;

    fn job(id: u64) -> FrameJob {
        let mut p = Particles::default();
        for k in 0..200 {
            let x = (k % 20) as f32 * 0.05;
            let y = (k / 20) as f32 * 0.05;
            p.push(Vec3A::new(x, y, 0.5), Vec3A::ZERO, 1.0, Phase::Fluid);
        }
        let bounds = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let render = RenderSettings {
            renderer: StageSpec::named("cpu_splat"),
            ..RenderSettings::default()
        };
        FrameJob {
            id,
            width: 96,
            height: 64,
            views: vec![ViewJob {
                label: None,
                render,
                snap: Some(Arc::new(Snapshot {
                    particles: Arc::new(p),
                    device: None,
                    spacing: 0.05,
                    figures: Figures::default(),
                    state: RunState::Paused,
                    notice: None,
                    served: 0,
                })),
            }],
            orbit: Orbit::fit(&bounds, 40.0),
            bounds,
            fps: 0.0,
            paint_ms: 0.0,
            window_ms_max: 0.0,
            typing: None,
            notice: None,
            pace: None,
            frames: 0,
            wall: 0.0,
            screenshot: None,
        }
    }

    #[test]
    fn one_frame_in_flight_and_the_window_never_waits_for_it() {
        let reg = spherode_run::builtin_registry();
        let wakes = Arc::new(AtomicUsize::new(0));
        let w = wakes.clone();
        std::thread::scope(|scope| {
            let mut painter = Painter::spawn(
                scope,
                &reg,
                Box::new(move || {
                    w.fetch_add(1, Ordering::SeqCst);
                }),
            );
            assert!(painter.poll().is_none(), "nothing asked, nothing painted");
            assert!(painter.submit(job(1)).expect("submit"));
            assert!(painter.busy());
            assert!(
                !painter.submit(job(2)).expect("submit"),
                "a second request waits for the window's next turn"
            );
            let painted = loop {
                if let Some(p) = painter.poll() {
                    break p.expect("painted");
                }
                std::thread::yield_now();
            };
            assert_eq!(painted.id, 1);
            assert_eq!((painted.image.width, painted.image.height), (96, 64));
            let first = painted.image.rgba[..4].to_vec();
            assert!(
                painted.image.rgba.chunks_exact(4).any(|px| px != first),
                "the particles show"
            );
            // The painter wakes the window after handing the image over, so the wake may
            // land a moment after the image is there.
            let asked = std::time::Instant::now();
            while wakes.load(Ordering::SeqCst) == 0 && asked.elapsed().as_secs() < 10 {
                std::thread::yield_now();
            }
            assert_eq!(wakes.load(Ordering::SeqCst), 1, "the window was woken once");
            assert!(!painter.busy());
            let now = painter.paint_now(job(3)).expect("painted");
            assert_eq!(now.id, 3);
            assert_eq!(now.image.rgba, painted.image.rgba, "same job, same pixels");
            painter.close();
        });
    }
}
