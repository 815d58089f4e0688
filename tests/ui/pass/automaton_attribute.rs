//! `#[automaton]` on a spec inside the fragment: the typed monitor is there.
struct Robot {
    a: bool,
}

tbt::tbt! {
    #[automaton]
    spec S for Robot {
        prop a = |r| r.a;
        eventually[0, 10] always[0, 2] a;
    }
}

fn main() {
    let mut m = S::automaton_monitor();
    m.step(0.0, &Robot { a: true }).unwrap();
    m.step(2.0, &Robot { a: true }).unwrap();
    assert!(m.verdict().is_decided());
}
