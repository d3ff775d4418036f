//! Policy export: the actor as ONNX ([`onnx`]) with what it takes to use it ([`metadata`]), written with a minimal protocol-buffer encoder
//! ([`protobuf`]). Safetensors checkpoints stay the native format.

pub mod metadata;
pub mod onnx;
pub mod protobuf;
