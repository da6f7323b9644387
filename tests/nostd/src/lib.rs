//! A `#![no_std]` library with generated kinematics: `f64` with symbolic parameters, and `f32`
//! with the parameters folded in, both computing their trigonometry through `libm`.
#![no_std]

/// The PUMA 560, `f64`.
pub mod puma560 {
    include!(concat!(env!("OUT_DIR"), "/puma560.rs"));
}

/// The seed's SCARA, `f64`.
pub mod rh5ah55 {
    include!(concat!(env!("OUT_DIR"), "/rh5ah55.rs"));
}

/// The seed's SCARA, `f32`, parameters folded.
pub mod rh5ah55_f32 {
    include!(concat!(env!("OUT_DIR"), "/f32/rh5ah55.rs"));
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_std_modules_agree_with_each_other() {
        let q = [0.3, -0.7, -0.1, 1.1];
        let a = super::rh5ah55::fk(&q);
        let b = super::rh5ah55_f32::fk(&[0.3, -0.7, -0.1, 1.1]);
        for i in 0..4 {
            for j in 0..4 {
                assert!((a[i][j] - f64::from(b[i][j])).abs() < 1e-6, "[{i}][{j}]");
            }
        }
        let t = super::puma560::fk(&[0.1; 6]);
        assert!((t[3][3] - 1.0).abs() < 1e-15);
    }
}
