// a free joint with six coordinates (it has seven: a position and a quaternion)
linkage_macro::linkage! {
    name: free_wrong_coordinates,
    segments { body { mass: 1.0, inertia: [0.02, 0.05, 0.06], com: [0.0, 0.0, 0.0] } }
    joints { float: free { parent: ground, child: body, coordinates: [x, y, z, a, b, c], speeds: [vx, vy, vz, wx, wy, wz] } }
    gravity: [0.0, 0.0, 0.0],
}

fn main() {}
