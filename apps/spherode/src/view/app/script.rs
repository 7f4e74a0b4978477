//! Scripted mode (`--frames`): each frame's keys and steps before it is drawn, and the
//! screenshot, sidecar and final line after the last.

use super::LiveApp;
use crate::view::screenshot;
use crate::view::snapshot::{RunState, Snapshot};
use crate::view::worker::Command;
use spherode_core::Image;
use std::time::{Duration, Instant};

/// How long a scripted frame waits for the simulation before giving up.
const SCRIPT_WAIT: Duration = Duration::from_secs(600);

impl LiveApp {
    /// Scripted mode, before a frame is drawn: the frame's keys, its steps, and the wait for
    /// every variant to have done them.
    pub(super) fn script_step(&mut self) -> anyhow::Result<()> {
        let Some(total) = self.opts.frames else {
            return Ok(());
        };
        let last = self.frames + 1 >= total;
        let pending = self.opts.keys.len() - self.keys_applied;
        let n = if last { pending } else { pending.min(1) };
        for _ in 0..n {
            let a = self.opts.keys[self.keys_applied].clone();
            self.keys_applied += 1;
            self.act(a);
        }
        if let (Some(k), true) = (self.opts.steps_per_frame, self.playing) {
            if k > 0 {
                self.send_all(Command::Steps(k));
            }
        }
        for v in &self.views {
            if !v.mailbox.wait_served(v.sent, SCRIPT_WAIT) {
                anyhow::bail!(
                    "the simulation of {} did not answer within {} s",
                    v.label.as_deref().unwrap_or("the view"),
                    SCRIPT_WAIT.as_secs()
                );
            }
        }
        Ok(())
    }

    pub(super) fn end_script(
        &mut self,
        image: &Image,
        sidecar: &serde_json::Value,
        started: Instant,
    ) -> anyhow::Result<()> {
        self.done = true;
        let wall = started.elapsed().as_secs_f64();
        let mut sidecar = sidecar.clone();
        sidecar["frames"] = self.frames.into();
        sidecar["wall_seconds"] = wall.into();
        let fps = if wall > 0.0 {
            self.frames as f64 / wall
        } else {
            0.0
        };
        sidecar["fps"] = fps.into();
        sidecar["new_states"] = self.fresh.into();
        sidecar["new_states_per_second"] = (self.fresh as f64 / wall.max(1e-9)).into();
        if let Some(path) = &self.opts.screenshot {
            screenshot::save(path, image, &sidecar)?;
        }
        if let Some(rec) = self.recording.take() {
            crate::out::outln!("{}", rec.finish()?)?;
        }
        let times: Vec<String> = self
            .views
            .iter()
            .map(|v| match &v.snap {
                Some(s) => format!(
                    "{}t = {:.5} s after {} steps",
                    v.label
                        .as_deref()
                        .map_or(String::new(), |l| format!("{l}: ")),
                    s.figures.time,
                    s.figures.steps
                ),
                None => "no snapshot yet".into(),
            })
            .collect();
        crate::out::outln!(
            "view: {} frames in {:.2} s ({:.1} fps); {}{}",
            self.frames,
            wall,
            fps,
            times.join("; "),
            self.opts
                .screenshot
                .as_ref()
                .map_or(String::new(), |p| format!("; saved {}", p.display()))
        )?;
        if let Some((label, msg)) = self.views.iter().find_map(|v| match v.snap.as_deref() {
            Some(Snapshot {
                state: RunState::Failed(m),
                ..
            }) => Some((v.label.clone(), m.clone())),
            _ => None,
        }) {
            anyhow::bail!(
                "the simulation{} stopped: {msg}",
                label.map_or(String::new(), |l| format!(" of {l}"))
            );
        }
        Ok(())
    }
}
