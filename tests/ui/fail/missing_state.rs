struct Robot {
    x: f64,
    ok: bool,
}

tbt::tbt! {
    spec S {
        prop near = |r: &Robot| r.x < 1.0;
        eventually[0, 5] near;
    }
}

fn main() {}
