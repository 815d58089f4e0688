struct Robot {
    x: f64,
    ok: bool,
}

tbt::tbt! {
    spec S for Robot {
        prop near = |r| r.x < 1.0;
        sequence {
            eventually[0, 5] near;
            selector {}
        }
    }
}

fn main() {}
