struct Robot {
    x: f64,
    ok: bool,
}

tbt::tbt! {
    spec S for Robot {
        prop near = |r| r.x;
        eventually[0, 5] near;
    }
}

fn main() {}
