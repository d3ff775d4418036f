//! Policy export: the actor as ONNX ([`onnx`]), written with a minimal protocol-buffer encoder
//! ([`protobuf`]). Safetensors checkpoints stay the native format.

pub mod onnx;
pub mod protobuf;
