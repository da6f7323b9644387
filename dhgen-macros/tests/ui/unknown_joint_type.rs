dhgen_macros::dh_robot! {
    name = "arm";
    convention = modified;
    joint revolute {}
    joint telescopic { a = 0.1 }
}

fn main() {}
