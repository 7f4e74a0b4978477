//! `--video OUT` in scripted mode: every drawn frame kept as a PNG in a folder of its own,
//! assembled into OUT (mp4 through ffmpeg, or an animated GIF) when the script ends.

use spherode_core::Image;
use std::path::{Path, PathBuf};

/// Frames per second of the recorded video.
pub const VIDEO_FPS: f64 = 30.0;

/// The frames recorded so far and where the video goes.
#[derive(Debug)]
pub struct Recording {
    frames: PathBuf,
    target: PathBuf,
    count: usize,
}

impl Recording {
    /// A recording into `target`, its frames in a fresh folder beside it (removed when the
    /// video is written).
    pub fn new(target: &Path) -> anyhow::Result<Recording> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "video".into());
        let frames = target.with_file_name(format!(".{name}.frames-{}", std::process::id()));
        std::fs::create_dir_all(&frames)
            .map_err(|e| anyhow::anyhow!("{}: {e}", frames.display()))?;
        Ok(Recording {
            frames,
            target: target.to_path_buf(),
            count: 0,
        })
    }

    /// Keeps `image` as the next frame.
    pub fn add(&mut self, image: &Image) -> anyhow::Result<()> {
        let path = self.frames.join(format!("frame_{:05}.png", self.count));
        spherode_render::write_png(&path, image)?;
        self.count += 1;
        Ok(())
    }

    /// Writes the video and removes the frames; returns the line saying what it wrote.
    pub fn finish(self) -> anyhow::Result<String> {
        let line = spherode_render::encode_video_to(&self.frames, VIDEO_FPS, &self.target);
        let _ = std::fs::remove_dir_all(&self.frames);
        Ok(line?)
    }
}

impl Drop for Recording {
    fn drop(&mut self) {
        // A script that fails leaves no folder of frames behind.
        let _ = std::fs::remove_dir_all(&self.frames);
    }
}
