// principal moments no rigid body has (0.01 + 0.01 < 0.05)
linkage_macro::linkage! {
    name: spatial_inertia_triangle,
    gravity: [0.0, 0.0, -9.81],
    parameters { Ixx: 0.01, Iyy: 0.01, Izz: 0.05 }
    segments { rod { mass: 1.0, inertia: [Ixx, Iyy, Izz], com: [0.0, 0.0, -0.5] } }
    joints { hinge: revolute { parent: ground, child: rod, axis: [1.0, 0.0, 0.0], coordinate: q } }
}

fn main() {}
