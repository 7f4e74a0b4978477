//! What the window's actions do: keys, the `:` command line, and the commands they send to
//! the simulation threads.

use super::LiveApp;
use crate::view::command;
use crate::view::keys::Action;
use crate::view::reach;
use crate::view::screenshot;
use crate::view::worker::Command;
use spherode_core::pipeline::{apply_overrides, ColorBy, StageSpec};

impl LiveApp {
    pub(super) fn send_all(&mut self, cmd: Command) {
        let id = self.next_id;
        self.next_id += 1;
        for v in &mut self.views {
            if v.tx.send((id, cmd.clone())).is_ok() {
                v.sent = id;
            }
        }
    }

    /// Does what `action` asks.
    pub(in crate::view) fn act(&mut self, action: Action) {
        match action {
            Action::TogglePause => {
                self.playing = !self.playing;
                if self.opts.steps_per_frame.is_none() {
                    let cmd = if self.playing {
                        Command::Play
                    } else {
                        Command::Pause
                    };
                    self.send_all(cmd);
                }
            }
            Action::Step => {
                if self.playing {
                    self.act(Action::TogglePause);
                }
                self.send_all(Command::Steps(1));
            }
            Action::NextRenderer => {
                let now = self.views[0].render().renderer.kind.clone();
                let names = &self.renderer_names;
                let k = names.iter().position(|n| *n == now).map_or(0, |k| k + 1);
                if let Some(next) = names.get(k % names.len().max(1)).cloned() {
                    for v in &mut self.views {
                        v.render_mut().renderer = StageSpec::named(&next);
                    }
                }
            }
            Action::NextColouring => {
                let now = self.views[0].render().color_by.as_str();
                let names = ColorBy::NAMES;
                let k = names.iter().position(|n| *n == now).map_or(0, |k| k + 1);
                let next: ColorBy = names[k % names.len()].parse().unwrap_or_default();
                for v in &mut self.views {
                    v.render_mut().color_by = next;
                }
            }
            Action::ToggleWalls => {
                let show = !self.views[0].render().show_boundary;
                for v in &mut self.views {
                    v.render_mut().show_boundary = show;
                }
            }
            Action::Screenshot => {
                let path = self
                    .opts
                    .screenshot
                    .clone()
                    .unwrap_or_else(screenshot::next_free_name);
                self.shot_pending = Some((path, self.next_frame));
            }
            Action::ResetCamera => self.orbit = self.home,
            Action::Restart => self.send_all(Command::Restart),
            Action::Quit => self.done = true,
            Action::Command(line) => self.run_command(&line),
            Action::Nothing => {}
        }
    }

    fn run_command(&mut self, line: &str) {
        let sets = match command::parse(line) {
            Ok(command::Command::Set(sets)) => sets,
            Err(e) => {
                self.notice = Some(e.to_string());
                return;
            }
        };
        let key_reach = |s: &String| reach::of_sets(std::slice::from_ref(s));
        let mut view_sets = Vec::new();
        let mut run_sets = Vec::new();
        for s in sets {
            match key_reach(&s) {
                Ok(reach::Reach::View) => view_sets.push(s),
                Ok(_) => run_sets.push(s),
                Err(e) => {
                    self.notice = Some(format!("{s}: {e}"));
                    return;
                }
            }
        }
        if !view_sets.is_empty() {
            let mut updated = Vec::with_capacity(self.views.len());
            for v in &self.views {
                match apply_overrides(&v.pipeline, &view_sets) {
                    Ok(p) => updated.push(p),
                    Err(e) => {
                        self.notice = Some(crate::exit::message(&e.into()));
                        return;
                    }
                }
            }
            for (v, p) in self.views.iter_mut().zip(updated) {
                v.pipeline = p;
                v.render_mut();
            }
            self.notice = Some(format!("{}: applied", view_sets.join(" ")));
        }
        if !run_sets.is_empty() {
            self.notice = None;
            self.send_all(Command::Set(run_sets));
        }
    }
}
