//! The four arms shipped with the program, embedded in the binary so that `--robot panda` works
//! from any directory. The files live in `robots/<name>/`.

/// One shipped robot: its config and URDF text.
pub struct ShippedRobot {
    /// The name `--robot` takes.
    pub name: &'static str,
    /// `robots/<name>/robot.toml`.
    pub config: &'static str,
    /// The URDF the config names.
    pub urdf: &'static str,
    /// The collision model the config names (`collision.toml`).
    pub collision: &'static str,
}

/// Every shipped robot, in the order tables list them (P7, J7, J6, U6).
pub const SHIPPED: [ShippedRobot; 4] = [
    ShippedRobot {
        name: "panda",
        config: include_str!("../../robots/panda/robot.toml"),
        urdf: include_str!("../../robots/panda/panda.urdf"),
        collision: include_str!("../../robots/panda/collision.toml"),
    },
    ShippedRobot {
        name: "jaco7",
        config: include_str!("../../robots/jaco7/robot.toml"),
        urdf: include_str!("../../robots/jaco7/jaco7.urdf"),
        collision: include_str!("../../robots/jaco7/collision.toml"),
    },
    ShippedRobot {
        name: "jaco6",
        config: include_str!("../../robots/jaco6/robot.toml"),
        urdf: include_str!("../../robots/jaco6/jaco6.urdf"),
        collision: include_str!("../../robots/jaco6/collision.toml"),
    },
    ShippedRobot {
        name: "ur5",
        config: include_str!("../../robots/ur5/robot.toml"),
        urdf: include_str!("../../robots/ur5/ur5.urdf"),
        collision: include_str!("../../robots/ur5/collision.toml"),
    },
];

/// The shipped robot called `name`, if any.
pub fn find(name: &str) -> Option<&'static ShippedRobot> {
    SHIPPED.iter().find(|r| r.name == name)
}

/// Shipped robot names, comma-separated (for messages).
pub fn names() -> String {
    SHIPPED.iter().map(|r| r.name).collect::<Vec<_>>().join(", ")
}
