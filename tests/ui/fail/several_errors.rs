struct Robot {
    x: f64,
    ok: bool,
}

tbt::tbt! {
    spec S for Robot {
        prop near = |r| r.x < 1.0;
        prop near = |r| r.ok;
        sequence {
            eventually[5, 1] near;
            condition always[0, 1] near;
            parallel(success = 0, failure = 1) { far; }
            sequense { near; }
            always[0, 2] near;
        }
    }
}

fn main() {}
