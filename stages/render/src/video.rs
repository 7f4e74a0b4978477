//! Frames into a video: `out.mp4` with ffmpeg when it is installed, else an animated GIF.

use crate::output::read_png;
use spherode_core::atomic_file::write_atomic;
use spherode_core::{Error, Result};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Assembles `frames_dir/frame_NNNNN.png` (in name order) at `fps` into `out_dir/out.mp4`
/// through ffmpeg (H.264, yuv420p, so every player opens it), or into `out_dir/out.gif` when
/// ffmpeg is not installed or fails. Returns one line saying what it did.
pub fn encode_video(frames_dir: &Path, fps: f64, out_dir: &Path) -> Result<String> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    encode_video_to(frames_dir, fps, &out_dir.join("out.mp4"))
}

/// Assembles `frames_dir/frame_NNNNN.png` at `fps` into `target`: an animated GIF when it
/// ends in `.gif`, else through ffmpeg, falling back to a GIF beside it (`target` with
/// `.gif`) when ffmpeg is not installed or fails. Returns one line saying what it did.
pub fn encode_video_to(frames_dir: &Path, fps: f64, target: &Path) -> Result<String> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(Error::Input(format!(
            "video frame rate {fps} must be positive"
        )));
    }
    let frames = list_frames(frames_dir)?;
    if frames.is_empty() {
        return Err(Error::Input(format!(
            "{}: no frame_*.png to assemble",
            frames_dir.display()
        )));
    }
    let wants_gif = target
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    let why_gif = if wants_gif {
        "asked for".to_string()
    } else if ffmpeg_available() {
        match run_ffmpeg(frames_dir, fps, target) {
            Ok(()) => {
                return Ok(format!(
                    "video: {} ({} frames, ffmpeg)",
                    target.display(),
                    frames.len()
                ))
            }
            Err(e) => format!("ffmpeg failed ({e})"),
        }
    } else {
        "ffmpeg not installed".to_string()
    };
    let path = target.with_extension("gif");
    write_gif(&frames, fps, &path)?;
    Ok(format!(
        "video: {} ({} frames, animated GIF; {why_gif})",
        path.display(),
        frames.len()
    ))
}

fn list_frames(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut frames: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            name.starts_with("frame_") && name.ends_with(".png")
        })
        .collect();
    frames.sort();
    Ok(frames)
}

fn ffmpeg_available() -> bool {
    Command::new("ffmpeg")
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn run_ffmpeg(frames_dir: &Path, fps: f64, out: &Path) -> std::result::Result<(), String> {
    let status = Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate", &format!("{fps}")])
        .arg("-i")
        .arg(frames_dir.join("frame_%05d.png"))
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
        ])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| e.to_string())?;
    if status.status.success() {
        Ok(())
    } else {
        let err = String::from_utf8_lossy(&status.stderr);
        Err(err.lines().next().unwrap_or("unknown error").to_string())
    }
}

fn write_gif(frames: &[PathBuf], fps: f64, path: &Path) -> Result<()> {
    let first = read_png(&frames[0])?;
    let (w, h) = (first.width, first.height);
    if w > u16::MAX as u32 || h > u16::MAX as u32 {
        return Err(Error::Input(format!(
            "{}: {w}x{h} is too large for a GIF",
            frames[0].display()
        )));
    }
    // GIF delays are in hundredths of a second.
    let delay = (100.0 / fps).round().clamp(1.0, u16::MAX as f64) as u16;
    write_atomic(path, |out| {
        let mut enc =
            gif::Encoder::new(out, w as u16, h as u16, &[]).map_err(std::io::Error::other)?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(std::io::Error::other)?;
        for (k, file) in frames.iter().enumerate() {
            let mut img = if k == 0 {
                first.clone()
            } else {
                read_png(file).map_err(std::io::Error::other)?
            };
            if (img.width, img.height) != (w, h) {
                return Err(std::io::Error::other(format!(
                    "{}: size {}x{} differs from the first frame's {w}x{h}",
                    file.display(),
                    img.width,
                    img.height
                )));
            }
            let mut frame = gif::Frame::from_rgba_speed(w as u16, h as u16, &mut img.rgba, 10);
            frame.delay = delay;
            enc.write_frame(&frame).map_err(std::io::Error::other)?;
        }
        Ok(())
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::write_png;
    use spherode_core::Image;

    #[test]
    fn frames_become_a_video_or_gif() {
        let dir = std::env::temp_dir().join(format!("spherode-video-{}", std::process::id()));
        let frames = dir.join("frames");
        for k in 0..3u8 {
            let img = Image::filled(8, 6, [k * 80, 10, 200, 255]).unwrap();
            write_png(&frames.join(format!("frame_{k:05}.png")), &img).unwrap();
        }
        let msg = encode_video(&frames, 10.0, &dir).unwrap();
        assert!(msg.contains("3 frames"), "{msg}");
        let made = if msg.contains("ffmpeg)") {
            dir.join("out.mp4")
        } else {
            dir.join("out.gif")
        };
        assert!(std::fs::metadata(&made).unwrap().len() > 0);
        assert!(encode_video(&dir.join("nothing"), 10.0, &dir).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
