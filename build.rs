//! Records the git commit and whether the tree was dirty, for the manifest,
//! and which wide kernels the building processor runs (`cpu_avx2`,
//! `cpu_avx512`), so that a test of a kernel this processor lacks is reported
//! as ignored instead of passing without having compared anything.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Sets `cpu_avx2` and `cpu_avx512` where the processor building (and, built
/// for itself, testing) the crate has them with FMA, as the kernels need.
fn cpu_features() {
    println!("cargo:rustc-check-cfg=cfg(cpu_avx2)");
    println!("cargo:rustc-check-cfg=cfg(cpu_avx512)");
    if std::env::var("TARGET").ok() != std::env::var("HOST").ok() {
        return;
    }
    #[cfg(target_arch = "x86_64")]
    {
        let fma = std::is_x86_feature_detected!("fma");
        if fma && std::is_x86_feature_detected!("avx2") {
            println!("cargo:rustc-cfg=cpu_avx2");
        }
        if fma && std::is_x86_feature_detected!("avx512f") {
            println!("cargo:rustc-cfg=cpu_avx512");
        }
    }
}

fn main() {
    cpu_features();
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/index");
    println!("cargo:rerun-if-changed=src");
    if let Some(commit) = git(&["rev-parse", "HEAD"]) {
        println!("cargo:rustc-env=SUSPENSION_LAB_GIT_COMMIT={commit}");
        let dirty = git(&["status", "--porcelain", "--untracked-files=no"]).map(|s| !s.is_empty());
        if let Some(d) = dirty {
            println!("cargo:rustc-env=SUSPENSION_LAB_GIT_DIRTY={d}");
        }
    }
}
