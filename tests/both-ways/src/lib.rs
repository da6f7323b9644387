//! The same two robots, once through `build.rs` and once through `dh_robot!`.

/// Modules written by `dhgen::Builder` in `build.rs`.
pub mod via_build {
    /// The seed's SCARA.
    pub mod rh5ah55 {
        include!(concat!(env!("OUT_DIR"), "/rh5ah55.rs"));
    }
    /// The PUMA 560.
    pub mod puma560 {
        include!(concat!(env!("OUT_DIR"), "/puma560.rs"));
    }
    /// With settings: `f32`, the parameters folded in.
    pub mod f32 {
        /// The seed's SCARA.
        pub mod rh5ah55 {
            include!(concat!(env!("OUT_DIR"), "/f32/rh5ah55.rs"));
        }
    }
}

/// Modules expanded by `dh_robot!`.
pub mod via_macro {
    dhgen_macros::dh_robot!("../../robots/rh5ah55.toml");
    dhgen_macros::dh_robot!("../../robots/puma560.toml");
    /// With the same settings as `via_build::f32`.
    pub mod f32 {
        dhgen_macros::dh_robot!("../../robots/rh5ah55.toml", f32, fold_params);
    }
}

/// Where `build.rs` wrote.
pub const OUT_DIR: &str = env!("OUT_DIR");
