//! The few pieces of the protocol-buffer wire format an ONNX file and a TensorBoard event file
//! need: varints, tagged length-delimited fields, floats, doubles, packed floats and int64s.
//! Messages are built inside out, each as its bytes, and nested with [`Message::message`].

/// A message being encoded.
#[derive(Clone, Debug, Default)]
pub struct Message {
    /// The encoded fields so far.
    pub bytes: Vec<u8>,
}

fn varint(out: &mut Vec<u8>, mut v: u64) {
    loop {
        let b = (v & 0x7f) as u8;
        v >>= 7;
        if v == 0 {
            out.push(b);
            return;
        }
        out.push(b | 0x80);
    }
}

impl Message {
    /// An empty message.
    pub fn new() -> Self {
        Message::default()
    }

    fn tag(&mut self, field: u32, wire: u8) {
        varint(&mut self.bytes, ((field as u64) << 3) | wire as u64);
    }

    /// A varint field (int32, int64, enum; negative values as 10-byte two's complement).
    pub fn int(mut self, field: u32, v: i64) -> Self {
        self.tag(field, 0);
        varint(&mut self.bytes, v as u64);
        self
    }

    /// A length-delimited field holding `data`.
    pub fn bytes(mut self, field: u32, data: &[u8]) -> Self {
        self.tag(field, 2);
        varint(&mut self.bytes, data.len() as u64);
        self.bytes.extend_from_slice(data);
        self
    }

    /// A string field.
    pub fn string(self, field: u32, s: &str) -> Self {
        self.bytes(field, s.as_bytes())
    }

    /// A nested message field.
    pub fn message(self, field: u32, m: &Message) -> Self {
        self.bytes(field, &m.bytes)
    }

    /// A 32-bit float field.
    pub fn float(mut self, field: u32, v: f32) -> Self {
        self.tag(field, 5);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A 64-bit float field.
    pub fn double(mut self, field: u32, v: f64) -> Self {
        self.tag(field, 1);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A packed repeated float field.
    pub fn floats(self, field: u32, v: &[f32]) -> Self {
        let data: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.bytes(field, &data)
    }

    /// A packed repeated int64 field.
    pub fn int64s(self, field: u32, v: &[i64]) -> Self {
        let mut data = Vec::new();
        v.iter().for_each(|&x| varint(&mut data, x as u64));
        self.bytes(field, &data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wire_format_by_hand() {
        // Field 1 = 150: tag 0x08, varint 150 = 0x96 0x01 (the protobuf documentation's example).
        assert_eq!(Message::new().int(1, 150).bytes, [0x08, 0x96, 0x01]);
        // Field 2 = "testing": tag 0x12, length 7.
        assert_eq!(Message::new().string(2, "testing").bytes[..2], [0x12, 0x07]);
        // Field 4 = 1.0f32: tag 0x25 (fixed32), then little-endian bytes.
        assert_eq!(Message::new().float(4, 1.0).bytes, [0x25, 0, 0, 0x80, 0x3f]);
        // Field 1 = 1.0f64: tag 0x09 (fixed64).
        assert_eq!(Message::new().double(1, 1.0).bytes, [0x09, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f]);
        // Packed int64s [3, 270]: tag 0x0a, length 3, 0x03 0x8e 0x02.
        assert_eq!(Message::new().int64s(1, &[3, 270]).bytes, [0x0a, 0x03, 0x03, 0x8e, 0x02]);
    }
}
