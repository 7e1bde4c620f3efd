//! Embeds the RUNPATH of the Python the crate was built against, so that the
//! binary loads that interpreter's libpython (and can import libsumo) instead of
//! whichever libpython the system linker finds first.
fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
}
