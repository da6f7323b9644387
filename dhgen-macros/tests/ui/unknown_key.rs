dhgen_macros::dh_robot! {
    name = "arm";
    convention = modified;
    joint revolute { alpah = 0 }
    joint prismatic { sigma = 0 }
}

fn main() {}
