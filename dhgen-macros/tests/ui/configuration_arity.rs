dhgen_macros::dh_robot! {
    name = "arm";
    convention = modified;
    joint revolute {}
    joint revolute { a = 0.3 }
    configuration home = [0, 0, 0];
}

fn main() {}
