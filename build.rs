//! Build-time set-up:
//! - the RUNPATH of the Python the crate was built against, so that the binary
//!   loads that interpreter's libpython instead of whichever libpython the
//!   system linker finds first;
//! - the C shim over libsumo's C++ library (`src/sumo/cpp/libsumo_shim.cpp`),
//!   compiled against the pinned SUMO in the venv (`DENSEMERGE_VENV`, else
//!   `.venv`) and linked to its `libsumocpp.so` (`cfg(libsumo_cpp)`). Without
//!   that SUMO the crate still builds, and headless episodes say to install it.
use std::path::{Path, PathBuf};

fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
    link_libsumo_cpp();
}

/// The venv's `sumo` package folder (site-packages/sumo), if SUMO is installed there.
fn sumo_package(venv: &Path) -> Option<PathBuf> {
    std::fs::read_dir(venv.join("lib"))
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path().join("site-packages/sumo")))
        .find(|p| p.join("lib64/libsumocpp.so").is_file())
}

fn link_libsumo_cpp() {
    const SHIM: &str = "src/sumo/cpp/libsumo_shim.cpp";
    println!("cargo::rustc-check-cfg=cfg(libsumo_cpp)");
    println!("cargo::rerun-if-env-changed=DENSEMERGE_VENV");
    println!("cargo::rerun-if-changed={SHIM}");
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let venv = std::env::var_os("DENSEMERGE_VENV").map_or_else(|| root.join(".venv"), PathBuf::from);
    let Some(sumo) = sumo_package(&venv) else {
        // Watched so that installing SUMO later makes cargo build this again.
        println!("cargo::rerun-if-changed={}", venv.join("lib").display());
        println!(
            "cargo::warning=no SUMO in {} (lib/python*/site-packages/sumo/lib64/libsumocpp.so): this build cannot run headless episodes; scripts/ensure-sumo.sh installs it, then build again",
            venv.display()
        );
        return;
    };
    let lib64 = sumo.join("lib64");
    println!("cargo::rerun-if-changed={}", lib64.join("libsumocpp.so").display());
    cc::Build::new()
        .cpp(true)
        .std("c++17")
        .include(sumo.join("include"))
        .file(SHIM)
        .warnings(false)
        .compile("densemerge_libsumo_shim");
    println!("cargo::rustc-link-search=native={}", lib64.display());
    println!("cargo::rustc-link-lib=dylib=sumocpp");
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", lib64.display());
    println!("cargo::rustc-cfg=libsumo_cpp");
}
