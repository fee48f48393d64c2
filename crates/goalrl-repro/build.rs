//! Sets `GOALRL_BUILD_ID`: a hash (FNV-1a, 64 bits) of everything this crate computes results
//! from — the sources and built-in data of `goalrl-sim`, `goalrl` and this crate, and the
//! workspace's `Cargo.lock` (the dependencies' versions). Two builds with the same id compute the
//! same trials. A distributed sweep compares it between the driver and every worker
//! (`goalrl_repro::BUILD_ID`), so that a node with a stale build refuses to run instead of
//! returning other numbers. (The journal's fingerprints hold the version only, so that a
//! journal survives rebuilding the same version.)

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let inputs = [
        "src",
        "experiments",
        "../goalrl/src",
        "../goalrl/catalog",
        "../goalrl/rules",
        "../goalrl-sim/src",
        "../goalrl-sim/arenas",
        "../../Cargo.lock",
    ];
    let mut all = Vec::new();
    for rel in inputs {
        let p = root.join(rel);
        // A packaged crate has only its own folders; what exists is hashed.
        if p.exists() {
            println!("cargo:rerun-if-changed={}", p.display());
            if p.is_dir() {
                files(&p, &mut all);
            } else {
                all.push(p);
            }
        }
    }
    all.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for p in &all {
        let rel = p.strip_prefix(&root).unwrap_or(p);
        eat(rel.to_string_lossy().replace('\\', "/").as_bytes());
        eat(&[0]);
        eat(&std::fs::read(p).unwrap_or_default());
        eat(&[0]);
    }
    println!("cargo:rustc-env=GOALRL_BUILD_ID={h:016x}");
}
