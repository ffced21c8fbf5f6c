// a custom joint in a planar model (custom joints are spatial)
linkage_macro::linkage! {
    name: custom_in_planar_model,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2] }
    }
    joints {
        hip: custom { parent: ground, child: thigh, coordinates: [q1], rotations: [axis_angle([0.0, 0.0, 1.0], q1)] }
    }
}

fn main() {}
