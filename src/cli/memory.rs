//! `--memory-limit`: the most memory a render may be estimated to need
//! ([`illum::memory::Estimate`]) before it is refused; by default three quarters of the
//! memory this process may use (the machine's, or its control group's if lower).

use std::fmt;

/// A memory limit as given on the command line: bytes, or none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemoryLimit {
    /// At most this many bytes.
    Bytes(u64),
    /// No limit (`--memory-limit none`).
    None,
}

impl fmt::Display for MemoryLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MemoryLimit::Bytes(b) => f.write_str(&illum::memory::gib(*b)),
            MemoryLimit::None => f.write_str("none"),
        }
    }
}

/// Parses `--memory-limit`: a number of bytes with an optional binary suffix `K`, `M`,
/// `G`, `T` (`KiB`… and `KB`… are read the same), or `none`.
pub fn parse_memory_limit(s: &str) -> Result<MemoryLimit, String> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("none") {
        return Ok(MemoryLimit::None);
    }
    let digits = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (number, unit) = t.split_at(digits);
    let shift = match unit.trim().to_ascii_uppercase().trim_end_matches("IB").trim_end_matches('B')
    {
        "" => 0,
        "K" => 10,
        "M" => 20,
        "G" => 30,
        "T" => 40,
        _ => return Err(format!("expected a size such as 4G, 512M or none, got {s:?}")),
    };
    let value: f64 =
        number.parse().map_err(|_| format!("expected a size such as 4G, got {s:?}"))?;
    let bytes = value * (1u64 << shift) as f64;
    match bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64 {
        true => Ok(MemoryLimit::Bytes(bytes as u64)),
        false => Err(format!("must be at least one byte, got {s:?}")),
    }
}

/// The limit to check against and where it comes from: the flag's, or three quarters of
/// [`available_memory`]; `None` when there is no limit.
pub fn resolve(flag: Option<MemoryLimit>) -> Option<(u64, String)> {
    match flag {
        Some(MemoryLimit::Bytes(b)) => Some((b, "--memory-limit".into())),
        Some(MemoryLimit::None) => None,
        None => available_memory().map(|m| {
            let source = format!(
                "3/4 of the {} this process may use; --memory-limit sets it",
                illum::memory::gib(m)
            );
            (m / 4 * 3, source)
        }),
    }
}

/// The memory this process may use: the machine's (`MemTotal`), or its control group's
/// limit (cgroup v2 `memory.max`, v1 `memory.limit_in_bytes`) if lower; `None` where
/// neither can be read (not Linux).
pub fn available_memory() -> Option<u64> {
    let total = meminfo_kib("MemTotal").map(|k| k * 1024);
    let cgroup = ["/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"]
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok()?.trim().parse::<u64>().ok())
        .min();
    [total, cgroup].into_iter().flatten().min()
}

/// The peak resident memory of this process so far (`VmHWM`), in bytes.
pub fn peak_resident() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    field_kib(&status, "VmHWM").map(|k| k * 1024)
}

/// The page faults this process has taken that did not read a disk (`minflt` in
/// `/proc/self/stat`): each one a fresh page the kernel found and zeroed.
pub fn minor_faults() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // After the command name (in parentheses, which may hold spaces): state is field 3,
    // minflt field 10.
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(7)?.parse().ok()
}

fn meminfo_kib(key: &str) -> Option<u64> {
    field_kib(&std::fs::read_to_string("/proc/meminfo").ok()?, key)
}

/// `key:   123 kB` in a /proc file.
fn field_kib(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.split(':').next() == Some(key))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
