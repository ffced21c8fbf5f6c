// a gimbal sequence that turns twice about the same axis in a row
linkage_macro::linkage! {
    name: gimbal_bad_sequence,
    gravity: [0.0, 0.0, -9.81],
    segments { rod { mass: 1.0, inertia: [0.01, 0.01, 0.001], com: [0.0, 0.0, -0.5] } }
    joints { ball: gimbal { parent: ground, child: rod, sequence: zzx, coordinates: [a, b, c] } }
}

fn main() {}
