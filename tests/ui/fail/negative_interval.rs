struct Robot {
    x: f64,
    ok: bool,
}

tbt::tbt! {
    spec S for Robot {
        prop near = |r| r.x < 1.0;
        eventually[-1, 5] near;
    }
}

fn main() {}
