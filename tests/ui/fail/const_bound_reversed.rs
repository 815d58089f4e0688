struct Robot {
    x: f64,
    ok: bool,
}

const T: f64 = 0.5;

tbt::tbt! {
    spec S for Robot {
        prop near = |r| r.x < 1.0;
        eventually[1, T] near;
    }
}

fn main() {}
