struct Robot {
    a: bool,
    b: bool,
}

tbt::tbt! {
    /// `#[automaton]` asks for the typed network, which this leaf has not:
    /// the inner `always` starts later than its outer window's positions.
    #[automaton]
    spec S for Robot {
        prop a = |r| r.a;
        prop b = |r| r.b;
        root: sequence {
            eventually[0, 5] b;
            eventually[0, 10] always[1, 2] a;
        }
    }
}

fn main() {}
