//! The recursive (articulated-body) accelerations equal the dense `M^-1 f` ones, for
//! every model the recursive form covers: revolute chains with relative (nlink) and
//! absolute (arm) angles, prismatic joints (cart_pole, cyclist), gravity and loads.

mod common;

use biomotion::models;
use common::{random_inputs, random_state, rng};

macro_rules! agree {
    ($($m:ident),*) => {$({
        use models::$m::*;
        let p = Params::default();
        let mut r = rng(41);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let x = random_state(&mut r, NQ);
            let i = random_inputs(&mut r, NI);
            let (mut q, mut u, mut inp) = ([0.0; NQ], [0.0; NQ], [0.0; NI]);
            q.copy_from_slice(&x[..NQ]);
            u.copy_from_slice(&x[NQ..2 * NQ]);
            inp.copy_from_slice(&i);
            let d = accelerations_dense(&p, &q, &u, &inp).unwrap();
            let rec = accelerations_recursive(&p, &q, &u, &inp).unwrap();
            let scale = d.amax().max(1.0);
            worst = worst.max((d - rec).amax() / scale);
        }
        assert!(worst < 1e-9, "{}: recursive vs dense differ by {worst:e}", stringify!($m));
    })*};
}

#[test]
fn recursive_equals_dense() {
    agree!(
        arm,
        arm_vertical,
        nlink1,
        nlink2,
        nlink3,
        nlink5,
        nlink8,
        nlink10,
        nlink20,
        cart_pole,
        cyclist
    );
}

#[test]
fn fifty_links_agree_and_the_choice_is_by_cost() {
    agree!(nlink50);
    // short chains keep the dense form (measured faster up to 8 links), long ones
    // the recursive one
    assert_eq!(models::nlink1::FORMULATION, "dense");
    assert_eq!(models::nlink5::FORMULATION, "dense");
    assert_eq!(models::nlink10::FORMULATION, "recursive");
    assert_eq!(models::nlink50::FORMULATION, "recursive");
}
