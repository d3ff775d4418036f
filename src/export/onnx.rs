//! The actor as an ONNX model (IR 8, opset 13): observation → [normalisation: subtract the
//! running mean, divide by the standard deviation, clip] → Gemm/Tanh layers → `action_mean`,
//! and `action` = `action_mean` clipped to the joint velocity limits (the deterministic action
//! the program applies; hybrid agents add it to the DLS velocity). The batch dimension is
//! symbolic (`batch`). The observation layout, the action's meaning and the units travel in the
//! model's `metadata_props` ([`super::metadata`]).

use super::protobuf::Message;
use crate::policy::{ActorCritic, ObsNorm};

const FLOAT: i64 = 1;
const ATTR_INT: i64 = 2;

/// A float tensor initializer (`raw_data`, little endian).
fn tensor(name: &str, dims: &[i64], data: &[f32]) -> Message {
    let raw: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
    Message::new().int64s(1, dims).int(2, FLOAT).string(8, name).bytes(9, &raw)
}

fn node(op: &str, inputs: &[&str], output: &str, attrs: &[Message]) -> Message {
    let mut m = Message::new();
    for i in inputs {
        m = m.string(1, i);
    }
    m = m.string(2, output).string(3, &format!("{op}_{output}")).string(4, op);
    for a in attrs {
        m = m.message(5, a);
    }
    m
}

fn int_attr(name: &str, v: i64) -> Message {
    Message::new().string(1, name).int(3, v).int(20, ATTR_INT)
}

/// A `[batch, width]` float value.
fn value_info(name: &str, width: usize) -> Message {
    let dim_batch = Message::new().string(2, "batch");
    let dim_width = Message::new().int(1, width as i64);
    let shape = Message::new().message(1, &dim_batch).message(1, &dim_width);
    let tensor_type = Message::new().int(1, FLOAT).message(2, &shape);
    Message::new().string(1, name).message(2, &Message::new().message(1, &tensor_type))
}

/// The ONNX bytes of `ac`'s actor with `norm` built in and outputs clipped to ±`limits`;
/// `metadata` becomes the model's `metadata_props` (key, value).
pub fn actor_onnx(
    ac: &ActorCritic,
    norm: Option<&ObsNorm>,
    limits: &[f32],
    doc: &str,
    metadata: &[(String, String)],
) -> Vec<u8> {
    let mut nodes = Vec::new();
    let mut inits = Vec::new();
    let mut x = "observation".to_owned();
    if let Some(n) = norm {
        let mean: Vec<f32> = n.mean.iter().map(|&m| m as f32).collect();
        let inv_std: Vec<f32> = n.var.iter().map(|&v| (1.0 / (v + 1e-8).sqrt()) as f32).collect();
        let d = [mean.len() as i64];
        inits.push(tensor("obs_mean", &d, &mean));
        inits.push(tensor("obs_inv_std", &d, &inv_std));
        inits.push(tensor("obs_clip_min", &[], &[-n.clip]));
        inits.push(tensor("obs_clip_max", &[], &[n.clip]));
        nodes.push(node("Sub", &["observation", "obs_mean"], "obs_centred", &[]));
        nodes.push(node("Mul", &["obs_centred", "obs_inv_std"], "obs_scaled", &[]));
        nodes.push(node("Clip", &["obs_scaled", "obs_clip_min", "obs_clip_max"], "obs_normalised", &[]));
        x = "obs_normalised".into();
    }
    let shape = &ac.actor;
    let params = &ac.params[ac.actor_range()];
    for l in 0..shape.layers() {
        let (n_in, n_out) = (shape.sizes[l], shape.sizes[l + 1]);
        let off = shape.offset(l);
        let (w, b) = (format!("actor_{l}_weight"), format!("actor_{l}_bias"));
        inits.push(tensor(&w, &[n_out as i64, n_in as i64], &params[off..off + n_out * n_in]));
        inits.push(tensor(&b, &[n_out as i64], &params[off + n_out * n_in..off + n_out * (n_in + 1)]));
        let last = l + 1 == shape.layers();
        let y = if last { "action_mean".to_owned() } else { format!("actor_{l}_linear") };
        nodes.push(node("Gemm", &[&x, &w, &b], &y, &[int_attr("transB", 1)]));
        x = if last {
            y
        } else {
            let t = format!("actor_{l}_tanh");
            nodes.push(node("Tanh", &[&y], &t, &[]));
            t
        };
    }
    let neg: Vec<f32> = limits.iter().map(|v| -v).collect();
    inits.push(tensor("action_max", &[limits.len() as i64], limits));
    inits.push(tensor("action_min", &[limits.len() as i64], &neg));
    nodes.push(node("Min", &["action_mean", "action_max"], "action_upper_clipped", &[]));
    nodes.push(node("Max", &["action_upper_clipped", "action_min"], "action", &[]));

    let mut graph = Message::new();
    for n in &nodes {
        graph = graph.message(1, n);
    }
    graph = graph.string(2, "reachrl_actor");
    for t in &inits {
        graph = graph.message(5, t);
    }
    graph = graph.string(10, doc);
    graph = graph.message(11, &value_info("observation", ac.obs_dim));
    graph = graph.message(12, &value_info("action_mean", ac.act_dim));
    graph = graph.message(12, &value_info("action", ac.act_dim));
    let opset = Message::new().string(1, "").int(2, 13);
    let mut model = Message::new()
        .int(1, 8)
        .string(2, "reachrl")
        .string(3, env!("CARGO_PKG_VERSION"))
        .message(7, &graph)
        .message(8, &opset);
    for (key, value) in metadata {
        model = model.message(14, &Message::new().string(1, key).string(2, value));
    }
    model.bytes
}
