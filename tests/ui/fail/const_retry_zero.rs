struct Robot {
    x: f64,
    ok: bool,
}

const N: u64 = 0;

tbt::tbt! {
    spec S for Robot {
        prop near = |r| r.x < 1.0;
        retry(N) eventually[0, 5] near;
    }
}

fn main() {}
