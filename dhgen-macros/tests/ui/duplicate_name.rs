dhgen_macros::dh_robot! {
    name = "arm";
    convention = modified;
    parameters { l = 0.3, l = 0.4 }
    joint revolute { a = l }
}

fn main() {}
