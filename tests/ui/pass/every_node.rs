//! Every node kind, short forms, fallback, decorators with constant arguments.

const B: f64 = 4.0;
const N: u64 = 2;
const M: usize = 1;

pub struct St {
    a: bool,
    b: bool,
    level: f64,
}

tbt::tbt! {
    spec Everything for St {
        prop a = |s| s.a;
        prop b = |s| s.b;
        prop high = |s: &St| s.level > 0.5;

        root: fallback {
            par: parallel(success = M, failure = 2) {
                F[0, 3] a;
                G[0, 2] b;
                a U[0, 5] b;
            }
            inv: invert condition a && !b;
            timeout(B) retry(N) repeat(2) eventually[0, 1] (a -> b) || high;
        }
    }
    spec Second for St {
        prop a = |s| s.a;
        a;
    }
}

fn main() {
    let t = Everything::tree();
    let shown = t.to_string();
    assert!(shown.starts_with("root: selector {"), "{shown}");
    assert!(shown.contains("a until[0, 5] b;"), "{shown}");
    assert!(shown.contains("timeout(4)"), "{shown}");
    assert_eq!(EverythingNode::Inv.id().0, 5);
    let mut m = Second::monitor();
    assert!(m.step(0.0, &St { a: true, b: false, level: 0.0 }).unwrap().is_decided());
}
