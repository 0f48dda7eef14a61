//! Tells the tests whether the build host has AVX.
//!
//! The AVX kernels' bit-identity tests (`batch.rs`) can only run on a CPU with AVX. With
//! `bushkit_host_avx` set they must run (and fail loudly if the CPU that runs them lacks AVX after
//! all); without it they are marked ignored with a reason, so a skipped test is visible in
//! `cargo test`'s output instead of passing silently (ADR 0004).

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rustc-check-cfg=cfg(bushkit_host_avx)");
    // The build script runs on the host; its CPU says something about the target's only when
    // the two are the same machine (no cross-compilation).
    let native = std::env::var("HOST").ok() == std::env::var("TARGET").ok();
    if native && host_has_avx() {
        println!("cargo::rustc-cfg=bushkit_host_avx");
    }
}

#[cfg(target_arch = "x86_64")]
fn host_has_avx() -> bool {
    std::arch::is_x86_feature_detected!("avx")
}

#[cfg(not(target_arch = "x86_64"))]
fn host_has_avx() -> bool {
    false
}
