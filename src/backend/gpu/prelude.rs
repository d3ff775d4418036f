//! The WGSL prelude: every constant the kernels share with the Rust side — array sizes, random
//! stream ids, the codes and strides of the uploaded tables, the uniforms' enumerations, the
//! damper's and the distances' limits — and the
//! policy's rational tanh, written out from the Rust definitions and put in front of every
//! kernel source, so each has one definition. The `.wgsl` files use these names and declare none
//! of them.

use std::fmt::Write;

use super::constants::{
    ACTUATOR_KINEMATIC, ACTUATOR_SERVO, BASE_DLS, BASE_NULLSPACE, CONTROL_HYBRID, CONTROL_PINV, CONTROL_PURE,
    JOINT_CONTINUOUS, JOINT_FLOATS, JOINT_KIND, JOINT_LOWER, JOINT_PRISMATIC, JOINT_REVOLUTE, JOINT_UPPER,
    JOINT_VELOCITY, ORIENTATION_ROTATION_VECTOR, ORIENTATION_RPY, TASK_POSE, TASK_REACH,
};
use super::constants::{CHUNK_FLOATS, GROUP_FLOATS, LINK_FLOATS, MAX_LINKS, PAIR_FLOATS, SPHERE_FLOATS};
use super::constants::{MAX_LAYERS, MAX_WIDTH};
use crate::collision::distance::PAIR_DISTANCE_FLOATS;
use crate::env::damper;
use crate::env::proximity::MAX_NEAREST;
use crate::math::{MAX_DOF, PI};
use crate::policy::activation::{TANH_CLAMP, TANH_DENOMINATOR, TANH_NUMERATOR};
use crate::policy::gaussian::HALF_LN_2PI;
use crate::rng::Stream;

/// The prelude followed by `parts`: a kernel's source.
pub fn kernel_source(parts: &[&str]) -> String {
    let mut s = prelude();
    parts.iter().for_each(|p| s.push_str(p));
    s
}

/// The WGSL declarations of the shared constants and of `rational_tanh`.
pub fn prelude() -> String {
    let counts = [
        ("MAX_DOF", MAX_DOF),
        ("MAX_LINKS", MAX_LINKS),
        ("MAX_WIDTH", MAX_WIDTH),
        ("MAX_LAYERS", MAX_LAYERS),
        ("WORKGROUP", super::constants::WORKGROUP as usize),
        ("JOINT_FLOATS", JOINT_FLOATS),
        ("JOINT_KIND", JOINT_KIND),
        ("JOINT_LOWER", JOINT_LOWER),
        ("JOINT_UPPER", JOINT_UPPER),
        ("JOINT_VELOCITY", JOINT_VELOCITY),
        ("LINK_FLOATS", LINK_FLOATS),
        ("SPHERE_FLOATS", SPHERE_FLOATS),
        ("CHUNK_FLOATS", CHUNK_FLOATS),
        ("GROUP_FLOATS", GROUP_FLOATS),
        ("PAIR_FLOATS", PAIR_FLOATS),
        ("PAIR_DISTANCE_FLOATS", PAIR_DISTANCE_FLOATS),
        ("DAMPER_SWEEPS", damper::SWEEPS),
        ("DAMPER_MAX_CONSTRAINED", damper::MAX_CONSTRAINED),
        ("PROX_MAX_NEAREST", MAX_NEAREST),
    ];
    let codes = [
        ("STREAM_RESET", Stream::Reset as u32),
        ("STREAM_ACTION", Stream::Action as u32),
        ("JOINT_REVOLUTE", JOINT_REVOLUTE),
        ("JOINT_CONTINUOUS", JOINT_CONTINUOUS),
        ("JOINT_PRISMATIC", JOINT_PRISMATIC),
        ("TASK_REACH", TASK_REACH),
        ("TASK_POSE", TASK_POSE),
        ("CONTROL_PURE", CONTROL_PURE),
        ("CONTROL_HYBRID", CONTROL_HYBRID),
        ("CONTROL_PINV", CONTROL_PINV),
        ("BASE_DLS", BASE_DLS),
        ("BASE_NULLSPACE", BASE_NULLSPACE),
        ("ACTUATOR_KINEMATIC", ACTUATOR_KINEMATIC),
        ("ACTUATOR_SERVO", ACTUATOR_SERVO),
        ("ORIENTATION_ROTATION_VECTOR", ORIENTATION_ROTATION_VECTOR),
        ("ORIENTATION_RPY", ORIENTATION_RPY),
    ];
    let mut s = String::from("// The prelude, written from the Rust constants (src/backend/gpu/prelude.rs).\n");
    for (name, v) in counts {
        writeln!(s, "const {name}: u32 = {v}u;").unwrap();
    }
    for (name, v) in codes {
        writeln!(s, "const {name}: u32 = {v}u;").unwrap();
    }
    for (name, v) in reals() {
        writeln!(s, "const {name}: f32 = {};", literal(v)).unwrap();
    }
    s.push_str(&rational_tanh());
    s
}

/// The real constants.
fn reals() -> [(&'static str, f32); 5] {
    [
        ("PI", PI),
        ("MIN_POSITIVE", f32::MIN_POSITIVE),
        ("HALF_LN_2PI", HALF_LN_2PI),
        ("TANH_CLAMP", TANH_CLAMP),
        ("DAMPER_MIN_GRADIENT2", damper::MIN_GRADIENT2),
    ]
}

/// A WGSL literal of exactly `x`: the shortest decimal of `x` widened to f64, which the
/// abstract-float literal holds exactly and converts back to `x` without rounding.
fn literal(x: f32) -> String {
    format!("{:?}", f64::from(x))
}

/// `rational_tanh`, the WGSL twin of `crate::policy::activation::tanh`: the same clamp, the
/// same coefficients, evaluated in the same (Horner) order.
fn rational_tanh() -> String {
    let horner = |name: &str, c: &[f32]| {
        let mut s = format!("    var {name} = {};\n", literal(c[0]));
        for &k in &c[1..] {
            writeln!(s, "    {name} = {name} * x2 + {};", literal(k)).unwrap();
        }
        s
    };
    format!(
        "fn rational_tanh(v: f32) -> f32 {{\n    let x = clamp(v, -TANH_CLAMP, TANH_CLAMP);\n    let x2 = x * x;\n{}{}    return x * p / q;\n}}\n",
        horner("p", &TANH_NUMERATOR),
        horner("q", &TANH_DENOMINATOR)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// naga reads every real constant back as exactly the Rust value.
    #[test]
    fn real_constants_are_exact() {
        let module = naga::front::wgsl::parse_str(&prelude()).expect("the prelude parses");
        for (name, v) in reals() {
            let (_, c) = module.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name)).expect(name);
            match module.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::F32(got)) => assert_eq!(got.to_bits(), v.to_bits(), "{name}"),
                ref e => panic!("{name}: {e:?}"),
            }
        }
    }
}
