//! What the numbers were measured on, for the report.

/// CPU model and core count, from /proc/cpuinfo where it exists.
pub fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    format!("{model}, {cores} cores, {}", std::env::consts::OS)
}

/// `release` or `debug`, as the binary was built.
pub fn build_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "debug (numbers are not representative; build with --release)"
    } else {
        "release"
    }
}
