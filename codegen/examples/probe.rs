use symbolica::prelude::*;
use symbolica::atom::AtomView;
fn walk(v: AtomView, depth: usize) {
    let pad = " ".repeat(depth*2);
    match v {
        AtomView::Num(n) => { println!("{pad}num {} coeff {:?}", v, n.get_coeff_view()); }
        AtomView::Var(s) => { let sym = s.get_symbol(); println!("{pad}var {} name {}", v, sym.get_name()); }
        AtomView::Fun(f) => { let sym = f.get_symbol(); println!("{pad}fun {} args {}", sym.get_name(), f.get_nargs()); for a in f.iter() { walk(a, depth+1);} }
        AtomView::Pow(p) => { let (b, e) = p.get_base_exp(); println!("{pad}pow"); walk(b, depth+1); walk(e, depth+1);}
        AtomView::Mul(m) => { println!("{pad}mul"); for a in m.iter() { walk(a, depth+1);} }
        AtomView::Add(m) => { println!("{pad}add"); for a in m.iter() { walk(a, depth+1);} }
    }
}
fn main() {
    let x = symbol!("bmx");
    let name = String::from("bmz");
    let z = symbol!(&name);
    let c = function!(symbol!("cos"), Atom::var(x) + Atom::var(z));
    let c2 = function!(Symbol::COS, Atom::var(x));
    println!("{c} {c2} d={} d2={}", c.derivative(x), c2.derivative(x));
    let e = parse!("-bmx/bmy+3/2*bmy+bmx^2*cos(bmx+bmy)+bmx^(1/2) + 0.25*bmx - bmx^-2");
    walk(e.as_view(), 0);
    let zero = Atom::var(x) - Atom::var(x);
    println!("zero? {} {}", zero.is_zero(), zero);
    let r = Atom::num(3) / Atom::num(20);
    println!("{r}");
    let syms = e.get_all_symbols(false);
    println!("{:?}", syms.iter().map(|s| s.get_name().to_string()).collect::<Vec<_>>());
}
